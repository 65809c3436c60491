// The explorer's redraw latency (docs/explorer.md): for each view, a control changed N times in
// headless chromium, each to a value not seen before (no answer cached). The page's own measure
// (posicastExplorer.last), from the change: the first frame drawn (a preview where the view has
// one, else the final numbers) and the final numbers drawn, each also to the frame after it (on
// the screen); the main thread's CPU time over the change; and where each stage's time went (the
// module's runs, reading their JSON, the numbers table, the plots). A measurement, not a test.
// Usage: node web/tests/explorer_bench.mjs BUILD_WASM PAGE.html POSICAST [N]
import {execFileSync} from 'node:child_process';
import {mkdtempSync, readFileSync, rmSync} from 'node:fs';
import {loadavg, tmpdir} from 'node:os';
import {join} from 'node:path';

import {dropFile, launch, openPage, setControl} from './browser.mjs';

const [build, pageFile, posicast, n = '30'] = process.argv.slice(2);
const warmup = 3;  // changes first, not counted: the module's code is compiled again, optimized, on first use

// The log view's input: the virtual crane's logs (as the test drops one, in the CLI's own
// dialect), one per seed, so that every drop identifies and designs anew (nothing cached).
const work = mkdtempSync(join(tmpdir(), 'posicast-bench-'));
const logs = Array.from({length: warmup + Number(n) + 1}, (_, seed) => {
  const file = join(work, `log${seed}.csv`);
  execFileSync(posicast, ['crane', '--experiment', 'log', '--cable-length', '6.4', '--zeta', '0.012', '--d-over-H', '0.15',
                          '--seed', String(seed), '--out', file]);
  return readFileSync(file, 'utf8');
});
rmSync(work, {recursive: true, force: true});
const logState = {view: 'log', column: 'sway', command_column: 'command', velocity_column: 'velocity', step: '0.3', format: 'rrf'};

// [name, the state opened, what changes, the change (page, i), what is done before the changes]
const typed = (key, value) => [key, (page, i) => setControl(page, key, value(i))];
const cases = [
  ['shaper', {view: 'shaper', type: 'zvd', freq: '0.5', zeta: '0.02'}, ...typed('zeta', (i) => String(0.01 + 0.0001 * i))],
  ['predict', {view: 'predict', type: 'zv', freq: '0.5', step: '1', deadzone: '0.3', rate_limit: '1.5'},
   ...typed('deadzone', (i) => String(0.001 * i))],
  ['map (13 x 41)', {view: 'map'}, ...typed('freq', (i) => String(0.5 + 0.001 * i))],
  ['design', {view: 'design'}, ...typed('step', (i) => String(1 + 0.001 * i))],
  // A dropped log: identify, identify-drive, design over its box and export, every drop anew.
  ['log (dropped)', logState, 'drop', (page, i) => dropFile(page, 'crane-log.csv', logs[i])],
  // The same log's design changed: identify's answers are kept, design and export run.
  ['log', logState, ...typed('step', (i) => String(0.3 + 0.001 * i)), (page) => dropFile(page, 'crane-log.csv', logs[0])],
];
const q = (times, f) => [...times].sort((a, b) => a - b)[Math.min(times.length - 1, Math.floor(f * times.length))];
const ms = (x) => x.toFixed(1).padStart(6);
const median = (list, key) => q(list.map((s) => s?.[key] ?? 0), 0.5);

console.log(`load average ${loadavg().map((l) => l.toFixed(2)).join(' ')}; ${n} changes per view after ${warmup}`);
const {browser, close} = await launch(build);
try {
  for (const [name, state, key, change, setup] of cases) {
    const page = await openPage(browser, pageFile, state);
    if (setup) await setup(page);
    // The page's main thread's CPU time over each change (chromium's ThreadTime): what the latency
    // would be with a core to itself, as the wall time is stretched by the machine's load.
    const cdp = await page.createCDPSession();
    await cdp.send('Performance.enable', {timeDomain: 'threadTicks'});
    const thread = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'ThreadTime').value * 1000;
    const runs = [];
    for (let i = 0; i < warmup + Number(n); ++i) {
      const before = await thread();
      await change(page, i + 1);
      await page.waitForFunction(() => window.posicastExplorer.last.paintedMs > 0);
      const cpu = (await thread()) - before;
      if (i >= warmup) runs.push({...(await page.evaluate(() => window.posicastExplorer.last)), cpu});
    }
    const first = runs.map((r) => r.firstMs), final = runs.map((r) => r.redrawMs), cpu = runs.map((r) => r.cpu);
    const painted = runs.map((r) => r.firstPaintedMs ?? r.paintedMs), finalPainted = runs.map((r) => r.paintedMs);
    const last = runs.map((r) => r.stages.find((s) => s.final)), preview = runs.map((r) => r.stages.find((s) => !s.final));
    const parts = (list) => `module ${ms(median(list, 'module'))}, parse ${ms(median(list, 'parse'))}, ` +
                            `numbers ${ms(median(list, 'numbers'))}, plots ${ms(median(list, 'plots'))}`;
    console.log(`${name.padEnd(14)} ${key.padEnd(5)} first frame: median ${ms(q(first, 0.5))}, p90 ${ms(q(first, 0.9))}; ` +
                `final: median ${ms(q(final, 0.5))}, p90 ${ms(q(final, 0.9))}, max ${ms(q(final, 1))} ms; ` +
                `main-thread CPU: median ${ms(q(cpu, 0.5))}, p90 ${ms(q(cpu, 0.9))} ms`);
    console.log(`${''.padEnd(20)} on the screen (the frame after): first median ${ms(q(painted, 0.5))}, p90 ${ms(q(painted, 0.9))}; ` +
                `final median ${ms(q(finalPainted, 0.5))}, p90 ${ms(q(finalPainted, 0.9))} ms`);
    if (preview.some(Boolean)) console.log(`${''.padEnd(20)} the preview's median: ${parts(preview)}`);
    console.log(`${''.padEnd(20)} the final stage's median: ${parts(last)}`);
    await page.close();
  }
} finally {
  await close();
}
console.log(`load average ${loadavg().map((l) => l.toFixed(2)).join(' ')}`);
