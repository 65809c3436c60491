// The explorer page (docs/explorer.md): the state from the URL, the views' controls, and one
// redraw per change — the module computes, this file shows every number of its reports with a
// data-testid (the JSON path, full precision) and draws the plots.
import {headerNames} from './csv.js';
import {drawPlots} from './plots.js';
import {loadPosicast, PosicastError} from './posicast.js';
import {commandLine, optionOf, queryOf, readState} from './state.js';
import {views} from './views.js';

const $ = (id) => document.getElementById(id);
// The last change's times (ms, from the change): firstMs to its first frame drawn (the preview, or
// the final one when the view has none), redrawMs to the final numbers drawn, firstPaintedMs and
// paintedMs to the frame after each (what is drawn is on the screen then); stages: each drawn
// stage's {final, at (ms from the change), and the ms spent in each part: module, parse (of its
// JSON), compute (the view's, both of those included), numbers, plots};
// preview: the numbers the preview showed.
// redraws counts the changes whose final numbers are drawn, previews the previews drawn; final is
// whether the page shows the final numbers of the current state.
const page = {posicast: null, state: {}, logName: '', logId: 0, logHeader: [], redraws: 0, previews: 0, final: false,
              generation: 0, last: {firstMs: 0, redrawMs: 0, stages: []}};
window.posicastExplorer = page;

function element(tag, attributes = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === 'testid') e.dataset.testid = v;
    else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

// The kind of control for a key: the option of the view's subcommands of that name (a choice, a
// flag, a value) or the page's own key (pageKeys).
function controlKind(view, key) {
  for (const command of view.commands) {
    const option = page.posicast.options(command).find((o) => o.name === optionOf(key));
    if (option) {
      const choices = /\{([^}]*)\}/.exec(option.type);
      return choices ? {choices: choices[1].split(',')} : {flag: option.type === '', type: option.type};
    }
  }
  if (view.pageKeys?.[key] === 'COLUMN') return {choices: page.logHeader};
  return {type: view.pageKeys?.[key] ?? 'TEXT'};
}

function control(view, key) {
  const kind = controlKind(view, key);
  const value = page.state[key] ?? '';
  let input;
  if (kind.choices) {
    input = element('select', {testid: `control-${key}`});
    for (const c of ['', ...kind.choices]) input.append(element('option', {value: c}, c === '' ? '(default)' : c));
    input.value = value;
  } else if (kind.flag) {
    input = element('input', {type: 'checkbox', testid: `control-${key}`});
    input.checked = value === '1';
  } else {
    input = element('input', {type: 'text', testid: `control-${key}`, size: '10', spellcheck: 'false'});
    input.value = value;
  }
  const changed = () => {
    page.state[key] = kind.flag ? (input.checked ? '1' : '') : input.value.trim();
    redraw();
  };
  input.addEventListener(kind.choices || kind.flag ? 'change' : 'input', changed);
  return element('label', {}, element('span', {}, optionOf(key)), input);
}

function buildControls() {
  const view = views[page.state.view];
  $('controls').replaceChildren(...view.keys.map((key) => control(view, key)));
  $('drop').hidden = page.state.view !== 'log';
  for (const tab of $('tabs').children) tab.classList.toggle('active', tab.dataset.view === page.state.view);
}

function openView(name, state) {
  const view = views[name];
  const given = view.keys.some((k) => state[k] !== undefined);
  page.state = {view: name, ...(given ? {} : view.defaults), ...state};
  buildControls();
  return redraw();
}

// Every number, text and flag of a report as rows path -> value; curves (arrays of more than 12
// numbers) are plotted, not listed.
function flatten(value, path, rows) {
  if (Array.isArray(value)) {
    if (value.length > 12 && value.every((v) => typeof v === 'number')) return rows;
    value.forEach((v, i) => flatten(v, `${path}.${i}`, rows));
  } else if (value !== null && typeof value === 'object') {
    for (const [k, v] of Object.entries(value)) flatten(v, path ? `${path}.${k}` : k, rows);
  } else {
    rows.push([path, value]);
  }
  return rows;
}

function showNumbers(numbers) {
  const rows = flatten(numbers, '', []);
  const bad = rows.find(([, v]) => typeof v === 'number' && !Number.isFinite(v));
  if (bad) throw new PosicastError(`${bad[0]} is not a finite number`);
  const text = (v) => (v === null ? 'null' : String(v));
  // The same paths as shown (a control moved): only the values change.
  const cells = $('numbers').querySelectorAll('td');
  if (cells.length === rows.length && rows.every(([path], i) => cells[i].dataset.testid === path)) {
    rows.forEach(([, v], i) => { cells[i].textContent = text(v); });
    return;
  }
  $('numbers').replaceChildren(...rows.map(([path, v]) =>
    element('tr', {}, element('th', {}, path), element('td', {testid: path}, text(v)))));
}

function showPlots(plots) {
  drawPlots($('plots'), plots, Math.max(320, Math.min(720, $('plots').clientWidth - 10)));
}

function clearResults(message) {
  $('error').textContent = message;
  $('numbers').replaceChildren();
  drawPlots($('plots'), [], 0);
  $('text').textContent = '';
}

// One stage of a redraw: compute (a view's compute or preview) run and drawn. Returns whether it
// drew something: a preview that is not worth it (null) or fails draws nothing (the final stage
// then shows the numbers or the error).
function drawStage(view, compute, final, started) {
  const ctx = {posicast: page.posicast, commands: [], logName: page.logName, logId: page.logId};
  page.posicast.resetStats();
  const t0 = performance.now();
  let result;
  try {
    result = compute.call(view, ctx, page.state);
    if (!final && !result) return false;
    const t1 = performance.now();
    showNumbers(result.numbers);
    const t2 = performance.now();
    showPlots(result.plots);
    const t3 = performance.now();
    $('text').textContent = result.text ?? '';
    $('error').textContent = '';
    if (!final) page.last.preview = result.numbers;
    const {callMs, parseMs} = page.posicast.stats;
    page.last.stages.push({final, module: callMs, parse: parseMs, compute: t1 - t0, numbers: t2 - t1, plots: t3 - t2});
  } catch (e) {
    if (!final) return false;
    if (!(e instanceof PosicastError || e instanceof RangeError)) console.error(e);
    clearResults(e instanceof PosicastError || e instanceof RangeError ? e.message : `internal error: ${e}`);
    page.last.stages.push({final, error: true});
  }
  page.final = final;
  document.body.dataset.final = final ? '1' : '0';
  $('commands').textContent = ctx.commands.map(commandLine).join('\n');
  const at = performance.now() - started;
  page.last.stages.at(-1).at = at;
  $('latency').textContent = final ? `drawn in ${at.toFixed(1)} ms` : `a preview, drawn in ${at.toFixed(1)} ms: refining`;
  return true;
}

// After the frame that shows what is drawn now (the timeout: a hidden page has no frames).
const afterPaint = () => new Promise((done) => {
  requestAnimationFrame(() => setTimeout(done, 0));
  setTimeout(done, 100);
});

// One redraw per change, in up to two stages: the view's preview (a coarser map; see views.js),
// drawn at once, then after that frame its full computation, the numbers
// the CLI gives. A newer change drops the pending stage. Resolves when the final numbers are
// drawn (or superseded).
async function redraw() {
  const view = views[page.state.view];
  const generation = ++page.generation;
  const started = performance.now();
  const last = page.last = {firstMs: 0, redrawMs: 0, stages: []};
  history.replaceState(null, '', queryOf(page.state));
  if (view.preview && drawStage(view, view.preview, false, started)) {
    page.previews += 1;
    last.firstMs = performance.now() - started;
    await afterPaint();
    last.firstPaintedMs = performance.now() - started;
    if (generation !== page.generation) return;
  }
  drawStage(view, view.compute, true, started);
  last.redrawMs = performance.now() - started;
  if (!last.firstMs) last.firstMs = last.redrawMs;
  page.redraws += 1;
  afterPaint().then(() => { last.paintedMs = performance.now() - started; });
}

// A dropped or chosen log goes into the module's file system as /log.csv; its header gives the
// column choices.
async function takeLog(file) {
  const text = await file.text();
  page.posicast.writeFile('/log.csv', text);
  page.logName = file.name;
  page.logId += 1;
  page.logHeader = headerNames(text);
  $('drop-name').textContent = `${file.name}: columns ${page.logHeader.join(', ')}`;
  buildControls();
  redraw();
}

function setupLogInput() {
  const drop = $('drop');
  drop.addEventListener('dragover', (e) => e.preventDefault());
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    if (e.dataTransfer.files.length) takeLog(e.dataTransfer.files[0]);
  });
  $('log-file').addEventListener('change', (e) => e.target.files.length && takeLog(e.target.files[0]));
}

async function main() {
  page.posicast = await loadPosicast();
  const state = readState(location.search);
  const name = views[state.view] ? state.view : 'shaper';
  delete state.view;
  for (const [key, view] of Object.entries(views)) {
    const tab = element('button', {'data-view': key, testid: `tab-${key}`}, view.title);
    tab.addEventListener('click', () => openView(key, {}));
    $('tabs').append(tab);
  }
  setupLogInput();
  await openView(name, state);
  document.body.dataset.ready = '1';
}

main().catch((e) => {
  $('error').textContent = `the module did not load: ${e}`;
});
