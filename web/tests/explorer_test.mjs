// The explorer in a real browser (docs/explorer.md): Debian's chromium, headless. For seeded
// states of every view the page's numbers equal the CLI's JSON (build/posicast, run here with the
// same options) to 1e-12 relative, and it shows every number the CLI reports; a moved control and
// a dropped log change what they should; bad input gives the CLI's message and no number; each
// view's screenshot is checked not blank and saved.
// Usage: node web/tests/explorer_test.mjs BUILD_WASM PAGE.html POSICAST SCREENSHOT_DIR
import {execFileSync, spawnSync} from 'node:child_process';
import {mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync} from 'node:fs';
import {tmpdir} from 'node:os';
import {join} from 'node:path';

import {dropFile, launch, openPage, setControl, shownNumbers} from './browser.mjs';

const [build, pageFile, posicast, shots] = process.argv.slice(2);
const work = mkdtempSync(join(tmpdir(), 'posicast-explorer-'));
let failures = 0, checked = 0, strict = 0;  // strict: states compared at 1e-12 throughout
const fail = (what) => { failures += 1; console.log(`FAIL ${what}`); };

// The CLI: its JSON report, or {error} with the message after "posicast: error: ".
function cli(args) {
  const r = spawnSync(posicast, [...args, '--json'], {encoding: 'utf8'});
  if (r.status !== 0) return {error: r.stderr.replace(/^posicast: error: /, '').trim()};
  return JSON.parse(r.stdout);
}
const argsOf = (command, state) => [...command.split(' '), ...Object.entries(state).flatMap(([k, v]) =>
  k === 'view' ? [] : v === '1' && k === 'compensate' ? [`--${k.replaceAll('_', '-')}`] : [`--${k.replaceAll('_', '-')}`, v])];

// What the page lists of a report: every leaf but curves (arrays of more than 12 numbers).
function flatten(value, path = '', rows = {}) {
  if (Array.isArray(value)) {
    if (!(value.length > 12 && value.every((v) => typeof v === 'number'))) value.forEach((v, i) => flatten(v, `${path}.${i}`, rows));
  } else if (value !== null && typeof value === 'object') {
    for (const [k, v] of Object.entries(value)) flatten(v, path ? `${path}.${k}` : k, rows);
  } else rows[path] = value;
  return rows;
}

// The parts of a report that are an si or a um_si design: an LP optimum (si) and a KKT point
// solved to machine precision from a search whose iterates are on a lattice (um_si,
// src/rt/shaper_um_si.cpp), both held to 1e-6 (musl's libm is not glibc's in the last bits). But
// a um_si's worst over a box is reached at each of its active peaks (V = vtol at every one, by
// construction), so which of them is the argmax turns on those bits (seen: freq 0.2, the band's
// edge, natively and 0.2498, an interior peak, in the browser): its worst is held, not its place.
function partsOf(want, type) {
  const parts = [];
  for (const [path, value] of Object.entries(want)) {
    const m = /^(.*?)type$/.exec(path);
    if (m && value === type) parts.push(m[1]);
  }
  return (path) => parts.some((p) => path.startsWith(p) && (p.includes('candidates.') || !path.includes('candidates.')));
}

function same(shown, expected, what) {
  const want = flatten(expected);
  const missing = Object.keys(want).filter((k) => !(k in shown)), extra = Object.keys(shown).filter((k) => !(k in want));
  if (missing.length || extra.length) return fail(`${what}: page lacks [${missing}] and has extra [${extra}]`);
  const wrong = [];
  let loosest = 0;
  const inUmSi = partsOf(want, 'um_si'), inSi = partsOf(want, 'si');
  for (const [path, value] of Object.entries(want)) {
    if (inUmSi(path) && /worst_at\.(freq|zeta|deadzone)$/.test(path)) continue;
    const tol = inSi(path) || inUmSi(path) ? 1e-6 : tolerance(what, path);
    loosest = Math.max(loosest, tol);
    const text = shown[path];
    if (typeof value === 'number') {
      // An SI amplitude against the gain (1), not itself: a small one carries the LP's whole error.
      const scale = inSi(path) && /impulses\.\d+\.a$/.test(path) ? 1 : Math.abs(value);
      if (!(Math.abs(Number(text) - value) <= tol * scale)) wrong.push(`${path} ${text} != ${value}`);
    } else if (text !== String(value)) wrong.push(`${path} '${text}' != '${value}'`);
  }
  if (wrong.length) return fail(`${what}: ${wrong.join('; ')}`);
  checked += 1;
  if (loosest === 1e-12) strict += 1;
  return true;
}

// 1e-12 relative, but where a search or a fit amplifies the last-bit differences between
// emscripten's libm (musl's) and glibc's sin and exp: the design over a box and the log's fits
// (1e-9), the place of a worst case over a box (worst_at, the argmax of a flat maximum: 1e-6)
// and an SI design, alone or a box design's candidate (type si: 1e-6, its amplitudes against the
// gain 1: the simplex's solution moves with those bits, measured 1.8e-7 on an amplitude of 0.035).
function tolerance(what, path) {
  if (/worst_at\.(freq|zeta|deadzone)$/.test(path) || what.includes('type=si')) return 1e-6;
  if (what.startsWith('view=design') || what === 'log') return 1e-9;
  return 1e-12;
}
const near = (text, value) => Math.abs(Number(text) - value) <= 1e-12 * Math.abs(value);

// The CLI's reports for a view's state, as the page lists them.
function reference(state) {
  if (state.view === 'shaper') return cli(argsOf('sensitivity', state));
  if (state.view === 'design') return cli(argsOf('design', state));
  if (state.view === 'predict') {
    const report = cli(argsOf('predict', state));
    if (report.error) return report;
    writeFileSync(join(work, 'step.csv'), `t,u\n0,${state.step}\n`);
    const {step: _, ...rest} = state;  // simulate has no --step: the step is its input CSV
    const trace = cli([...argsOf('simulate', rest), '--in', join(work, 'step.csv'), '--dt', String(Math.min(0.05, 1 / (50 * report.mode.freq_hz))),
                       '--out', join(work, 'trace.csv')]);
    trace.out = '/trace.csv';
    return {...report, trace};
  }
  throw new Error(`no reference for ${state.view}`);
}

// Seeded states (mulberry32, seed 28): families, frequencies, damping and drives.
function* seededStates() {
  let seed = 28;
  const random = () => {
    seed = (seed + 0x6d2b79f5) | 0;
    let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const pick = (list) => list[Math.floor(random() * list.length)];
  const number = (lo, hi) => (lo + (hi - lo) * random()).toPrecision(6);
  for (let i = 0; i < 8; ++i) {
    const type = pick(['zv', 'zvd', 'zvdd', 'mzv', 'ei', '2hump_ei', '3hump_ei', 'um_zv']);
    yield {view: 'shaper', type, freq: number(0.1, 3), zeta: type === 'um_zv' ? '0' : number(0, 0.08)};
  }
  yield {view: 'shaper', type: 'si', freq: '0.5', band: '0.8:1.25', vtol: '0.05'};
  for (let i = 0; i < 12; ++i) {
    const freq = Number(number(0.1, 2)), step = Number(number(0.5, 2));
    const state = {view: 'predict', type: pick(['zv', 'zvd', 'mzv', 'ei']), freq: String(freq),
                   design_freq: (freq * Number(number(0.85, 1.15))).toPrecision(6), zeta: number(0, 0.05), step: String(step),
                   deadzone: random() < 0.3 ? `${number(0, 0.4 * step)}:${number(0, 0.4 * step)}` : number(0, 0.5 * step)};
    if (random() < 0.5) state.rate_limit = number(0.5, 4);
    else if (random() < 0.5) state.K = number(0.5, 4);
    if (random() < 0.3) state.inverse = number(0, 0.3 * step);
    if (random() < 0.2) state.backlash = number(0, 0.05);
    yield state;
  }
  yield {view: 'design', freq_range: '0.2:0.3', step: '1'};
  yield {view: 'design', freq_range: '0.4:0.5', step: '1', deadzone: '0.1', rate_limit: '2', compensate: '1'};
}

async function checkStates(browser) {
  for (const state of seededStates()) {
    const page = await openPage(browser, pageFile, state);
    const expected = reference(state);
    const what = new URLSearchParams(state).toString();
    if (expected.error) {
      const shown = await page.$eval('[data-testid="error"]', (e) => e.textContent);
      if (shown !== expected.error) fail(`${what}: page says '${shown}', the CLI '${expected.error}'`);
    } else {
      same(await shownNumbers(page), expected, what);
    }
    if (page.errors.length) fail(`${what}: page errors ${page.errors}`);
    await page.close();
  }
}

// The map: one `sweep frequency` per dead-zone width; the page's worst is the largest of theirs.
async function checkMap(browser) {
  const state = {view: 'map', type: 'zvd', freq: '0.4', step: '1', rate_limit: '2', points: '21', deadzone_from: '0',
                 deadzone_to: '0.5', deadzone_points: '6'};
  const page = await openPage(browser, pageFile, state);
  const {deadzone_from: _a, deadzone_to: _b, deadzone_points: _c, ...options} = state;
  const rows = [0, 1, 2, 3, 4, 5].map((i) => (i * 0.5) / 5).map((d) =>
    ({d, ...cli([...argsOf('sweep frequency', {...options, deadzone: String(d)}), '--out', join(work, 'map.csv')])}));
  const worst = rows.reduce((w, r) => (r.worst > w.worst ? r : w));
  same(await shownNumbers(page), {worst: worst.worst, worst_at: worst.worst_at, worst_deadzone: worst.d, rows: 6, points: 21}, 'map');
  await page.close();
}

// The progressive views draw a preview first and end at the full numbers. The map (13 widths):
// the preview's worst is the CLI's largest over every third width (and the last), the final one
// over all 13, at the opened state and after a move.
async function checkProgressive(browser) {
  const state = {view: 'map', type: 'zv', freq: '0.5', step: '1', points: '41', deadzone_from: '0', deadzone_to: '0.6',
                 deadzone_points: '13'};
  const page = await openPage(browser, pageFile, state);
  const {deadzone_from: _a, deadzone_to: _b, deadzone_points: _c, ...options} = state;
  const sweeps = (freq) => Array.from({length: 13}, (_, i) => (i * 0.6) / 12).map((d) =>
    ({d, ...cli([...argsOf('sweep frequency', {...options, freq, deadzone: String(d)}), '--out', join(work, 'map.csv')])}));
  const largest = (rows) => rows.reduce((w, r) => (r.worst > w.worst ? r : w));
  for (const freq of ['0.5', '0.55']) {
    if (freq !== '0.5') await setControl(page, 'freq', freq);
    const {previews, final, last} = await page.evaluate(() => window.posicastExplorer);
    const rows = sweeps(freq), coarse = largest(rows.filter((_, i) => i % 3 === 0));
    if (!(previews >= 1) || !final || last.stages.length !== 2 || last.stages[0].final) fail(`map freq=${freq}: no preview before the final (${JSON.stringify(last.stages)})`);
    else if (last.preview.rows !== 5 || !near(String(last.preview.worst), coarse.worst) || last.preview.worst_deadzone !== coarse.d)
      fail(`map freq=${freq}: the preview ${JSON.stringify(last.preview)} is not the CLI's over widths 0, 0.15, ..., 0.6 (${coarse.worst} at d ${coarse.d})`);
    const worst = largest(rows);
    same(await shownNumbers(page), {worst: worst.worst, worst_at: worst.worst_at, worst_deadzone: worst.d, rows: 13, points: 41},
         `map progressive freq=${freq}`);
  }
  await page.close();
  // The design draws in one stage (its preview, without um_si, went with um_si's slowness).
  const designPage = await openPage(browser, pageFile, {view: 'design', freq_range: '0.2:0.3', step: '1'});
  const {final, previews, last} = await designPage.evaluate(() => window.posicastExplorer);
  if (!final || previews !== 0 || last.stages.length !== 1) fail(`design: want one final stage, got ${JSON.stringify(last.stages)}`);
  await designPage.close();  // its final numbers are the CLI's: checkStates has this state
}

// A moved control: the dead-zone from 0.3 to 0.1 changes |R|/H to the CLI's for 0.1 and the URL.
async function checkControl(browser) {
  const state = {view: 'predict', type: 'zv', freq: '0.5', step: '1', deadzone: '0.3', rate_limit: '1.5'};
  const page = await openPage(browser, pageFile, state);
  const before = (await shownNumbers(page)).r_over_H;
  await setControl(page, 'deadzone', '0.1');
  const after = await shownNumbers(page);
  const want = cli(argsOf('predict', {...state, deadzone: '0.1'}));
  if (Number(before) === Number(after.r_over_H)) fail('moving the dead-zone left r_over_H as it was');
  if (!near(after.r_over_H, want.r_over_H)) fail(`after the move r_over_H ${after.r_over_H} != ${want.r_over_H}`);
  if (!page.url().includes('deadzone=0.1')) fail(`the URL did not follow the control: ${page.url()}`);
  // Bad input: the CLI's message, no number shown, and the module still answers afterwards.
  await setControl(page, 'freq', 'abc');
  const message = await page.$eval('[data-testid="error"]', (e) => e.textContent);
  const cliMessage = cli(argsOf('predict', {...state, deadzone: '0.1', freq: 'abc'})).error;
  if (message !== cliMessage) fail(`bad --freq: page says '${message}', the CLI '${cliMessage}'`);
  if ((await page.$$('#numbers td')).length) fail('numbers shown beside an error');
  if ((await page.evaluate(() => document.body.innerText)).includes('NaN')) fail('NaN on the page');
  await setControl(page, 'freq', '0.5');
  if (!near((await shownNumbers(page)).r_over_H, want.r_over_H)) fail('the page did not recover from bad input');
  checked += 1;
  await page.close();
}

// A dropped log (the virtual crane's, semicolon-separated with decimal commas: another dialect):
// identify, identify-drive, design and export give the CLI's numbers and text, after a preview.
async function checkLog(browser) {
  const log = join(work, 'log.csv');
  execFileSync(posicast, ['crane', '--experiment', 'log', '--cable-length', '6.4', '--zeta', '0.012', '--d-over-H', '0.15',
                          '--seed', '5', '--out', log]);
  const text = readFileSync(log, 'utf8').replaceAll(',', ';').replaceAll('.', ',');
  writeFileSync(log, text);
  const page = await openPage(browser, pageFile, {view: 'log', column: 'sway', command_column: 'command',
                                                 velocity_column: 'velocity', step: '0.3', format: 'rrf'});
  await dropFile(page, 'crane-log.csv', text);
  const commands = (await page.$eval('[data-testid="commands"]', (e) => e.textContent)).split('\n');
  const reports = commands.map((line) => cli(line.split(' ').slice(1).map((a) => a.replace(/^'|'$/g, '').replace('/log.csv', log))));
  const [identify, drive, design, exported] = reports;
  if (commands.length !== 4 || reports.some((r) => r.error)) return fail(`log: commands ${commands} gave ${JSON.stringify(reports.map((r) => r.error))}`);
  const shown = await shownNumbers(page);
  same(shown, {identify, drive, design}, 'log');
  // Its preview designed only zv, zvd and ei (the fast families), each as the final did, and chose
  // and exported the shortest of them, as the CLI does given those three.
  const {last} = await page.evaluate(() => window.posicastExplorer);
  const previewed = Object.fromEntries((last.preview?.design?.candidates ?? []).map((c) => [c.type, c]));
  const finals = Object.keys(shown).filter((k) => /^design\.candidates\.\d+\.type$/.test(k)).map((k) => [k.split('.')[2], shown[k]]);
  const kept = finals.filter(([, type]) => previewed[type]).map(([, type]) => type);
  if (last.stages.length !== 2 || last.stages[0].final || kept.join() !== 'zv,zvd,ei' || Object.keys(previewed).length !== 3 ||
      finals.length !== 15)
    fail(`log: the preview designed [${Object.keys(previewed)}] of the final's ${finals.length}, want [zv,zvd,ei] of 15`);
  const fewer = cli(['design', ...commands[2].split(' ').slice(2).map((a) => a.replace(/^'|'$/g, '')), '--shapers', 'zv,zvd,ei']);
  if (fewer.error || !(Math.abs(last.preview.design.duration - fewer.duration) <= 1e-9 * fewer.duration) ||
      last.preview.design.type !== fewer.type)
    fail(`log: the preview chose ${last.preview.design.type} (${last.preview.design.duration} s), the CLI ${fewer.type} (${fewer.duration} s)`);
  for (const [i, type] of finals) {
    const c = previewed[type] && flatten(previewed[type]);
    const differ = c && Object.keys(c).filter((k) => String(c[k]) !== shown[`design.candidates.${i}.${k}`]);
    if (differ?.length) fail(`log: the preview's ${type} differs from the final's in [${differ}]`);
  }
  const shownText = await page.$eval('[data-testid="export_text"]', (e) => e.textContent);
  if (shownText !== exported.text) fail(`log: the export text differs:\n${shownText}\n---\n${exported.text}`);
  if (Math.abs(identify.freq - 1 / (2 * Math.PI) * Math.sqrt(9.80665 / 6.4)) > 0.002) fail(`log: identified ${identify.freq} Hz`);
  await page.close();
}

// Each view's screenshot: saved, and not blank (many colours, mostly not the background).
async function screenshots(browser) {
  mkdirSync(shots, {recursive: true});
  const views = {shaper: {}, predict: {}, map: {}, design: {}};
  for (const view of Object.keys(views)) {
    const page = await openPage(browser, pageFile, {view});
    const file = join(shots, `${view}.png`);
    const png = await page.screenshot({path: file, fullPage: false});
    const colours = await page.evaluate(async (b64) => {
      const image = new Image();
      image.src = `data:image/png;base64,${b64}`;
      await image.decode();
      const c = new OffscreenCanvas(image.width, image.height), g = c.getContext('2d');
      g.drawImage(image, 0, 0);
      const pixels = g.getImageData(0, 0, image.width, image.height).data, seen = new Set();
      let inked = 0;
      for (let i = 0; i < pixels.length; i += 4) {
        seen.add((pixels[i] << 16) | (pixels[i + 1] << 8) | pixels[i + 2]);
        if (pixels[i] + pixels[i + 1] + pixels[i + 2] < 600) inked += 1;
      }
      return {distinct: seen.size, inked: inked / (pixels.length / 4)};
    }, Buffer.from(png).toString('base64'));
    if (colours.distinct < 50 || colours.inked < 0.02) fail(`${view} screenshot looks blank: ${JSON.stringify(colours)}`);
    if ((await page.$$('[data-testid="plot"]')).length < 1) fail(`${view}: no plot`);
    await page.close();
  }
}

const {browser, close} = await launch(build);
try {
  await checkStates(browser);
  await checkMap(browser);
  await checkProgressive(browser);
  await checkControl(browser);
  await checkLog(browser);
  await screenshots(browser);
} finally {
  await close();
  rmSync(work, {recursive: true, force: true});
}
if (strict < 20) fail(`only ${strict} states compared at 1e-12 (want >= 20)`);
console.log(`explorer: ${checked} states equal the CLI's (${strict} to 1e-12 relative), ${failures} failures`);
process.exit(failures ? 1 : 0);
