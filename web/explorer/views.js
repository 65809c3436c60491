// The explorer's views: what each runs (subcommands of posicast, with the state's options), which
// controls it shows and what it plots. Every number comes from a report of the module; the views
// only choose arguments and pick columns to draw.
import {parseTable} from './csv.js';
import {argsOf} from './state.js';

const shaperKeys = ['type', 'freq', 'zeta', 'order', 'vtol', 'band'];
const driveKeys = ['deadzone', 'inverse', 'rate_limit', 'K', 'saturation', 'backlash'];

// A run of one subcommand with the state's options; `extra` are arguments the view adds, `files`
// its input files and the one it writes (posicast.run's).
function run(ctx, command, state, extra = [], files = {}) {
  const args = [...argsOf(command, state, ctx.posicast.options(command.split(' ')[0])), ...extra];
  ctx.commands.push(args);
  return ctx.posicast.run(args, files);
}

const shaper = {
  title: 'shaper',
  commands: ['sensitivity'],
  keys: shaperKeys,
  defaults: {type: 'zvd', freq: '0.5', zeta: '0.02'},
  compute(ctx, state) {
    const report = run(ctx, 'sensitivity', state);
    const band = report.insensitivity;
    // A label without the numbers (they are listed): the chart is redrawn in place while it is the same.
    const bandLine = band ? [{label: 'insensitivity band (V <= vtol)', x: [band.low, band.high], y: [band.vtol, band.vtol]}] : [];
    return {
      numbers: report,
      plots: [
        {title: 'sensitivity V(r), r = w / w_design', x: 'r', y: 'V',
         series: [{label: 'V(r)', x: report.ratio, y: report.vibration}, ...bandLine]},
        {title: 'impulses', x: 't (s)', y: 'amplitude', stems: true,
         series: [{label: 'a', x: report.impulses.map((p) => p.t), y: report.impulses.map((p) => p.a)}]},
      ],
    };
  },
};

// The predicted residual (predict) and the move through the drive over time (simulate, on a step
// of the same height sampled at 1/50 of the plant's period).
const predict = {
  title: 'predict',
  commands: ['predict'],
  keys: [...shaperKeys, 'design_freq', 'step', ...driveKeys, 'plant'],
  defaults: {type: 'zv', freq: '0.5', step: '1', deadzone: '0.3', rate_limit: '1.5'},
  compute(ctx, state) {
    const report = run(ctx, 'predict', state);
    const dt = String(Math.min(0.05, 1 / (50 * report.mode.freq_hz)));
    const {report: trace, out} = run(ctx, 'simulate', state, ['--in', '/step.csv', '--dt', dt, '--out', '/trace.csv'],
                                     {inputs: {'/step.csv': `t,u\n0,${state.step}\n`}, out: '/trace.csv'});
    const table = parseTable(out);
    const lines = Object.keys(table).filter((k) => k !== 't' && k !== 'plant');
    return {
      numbers: {...report, trace},
      plots: [
        {title: 'command and drive output', x: 't (s)', y: 'command units',
         series: lines.map((k) => ({label: k, x: table.t, y: table[k]}))},
        {title: report.plant === 'crane' ? 'payload velocity (plant output)' : 'plant output', x: 't (s)', y: 'output',
         series: [{label: 'plant', x: table.t, y: table.plant}]},
      ],
    };
  },
};

// The residual over (w / w_design, d): one `sweep frequency` per dead-zone width d, the rows of
// the report's error map. deadzone_from, deadzone_to, deadzone_points are the page's own keys.
// Its preview, drawn first while the full grid is computed: every few widths, the ends kept.
const map = {
  title: 'map',
  commands: ['sweep'],
  keys: [...shaperKeys, 'step', 'inverse', 'rate_limit', 'K', 'saturation', 'backlash', 'from', 'to', 'points',
         'deadzone_from', 'deadzone_to', 'deadzone_points'],
  defaults: {type: 'zv', freq: '0.5', step: '1', points: '41', deadzone_from: '0', deadzone_to: '0.6', deadzone_points: '13'},
  pageKeys: {deadzone_from: 'FLOAT', deadzone_to: 'FLOAT', deadzone_points: 'INT'},
  compute(ctx, state) { return mapOf(ctx, state, mapWidths(state)); },
  preview(ctx, state) {
    const widths = mapWidths(state);
    if (widths.length <= mapPreviewRows) return null;  // already about as cheap
    const every = Math.ceil((widths.length - 1) / (mapPreviewRows - 1));
    return mapOf(ctx, state, widths.filter((_, i) => i % every === 0 || i === widths.length - 1));
  },
};
// Each row is one module call (about 1 ms in the browser, most of it the call's own cost, not
// its points), so the preview computes fewer rows, not fewer points.
const mapPreviewRows = 5;

function mapOf(ctx, state, widths) {
  const rows = widths.map((d) => {
    const {report, out} = run(ctx, 'sweep frequency', {...state, deadzone: String(d)}, ['--out', '/map.csv'], {out: '/map.csv'});
    return {d, report, table: parseTable(out)};
  });
  const worst = rows.reduce((w, r) => (r.report.worst > w.report.worst ? r : w), rows[0]);
  return {
    numbers: {worst: worst.report.worst, worst_at: worst.report.worst_at, worst_deadzone: worst.d, rows: rows.length,
              points: rows[0].report.rows},
    plots: [{title: '|R| / H over w / w_design (x) and the dead-zone d (y)', heatmap: true,
             x: rows[0].table.ratio, y: widths, z: rows.map((r) => r.table.numeric)}],
  };
}

export function mapWidths(state) {
  const from = Number(state.deadzone_from), to = Number(state.deadzone_to), n = Number(state.deadzone_points);
  if (![from, to, n].every(Number.isFinite) || !Number.isInteger(n) || n < 2 || n > 200 || !(to > from) || from < 0)
    throw new RangeError('deadzone_from, deadzone_to, deadzone_points: need 0 <= from < to and an integer 2 to 200 points');
  return Array.from({length: n}, (_, i) => from + (i * (to - from)) / (n - 1));
}

// The box design, in one stage: every family together takes about 10 ms natively for
// --freq-range 0.2:0.3 --step 1 since um_si's KKT polish (it took 0.1 s before, and the view drew
// a preview without it then; docs/explorer.md), so a preview would only delay the final numbers.
const design = {
  title: 'design',
  commands: ['design'],
  keys: ['freq_range', 'length_range', 'zeta', 'zeta_range', 'deadzone', 'deadzone_range', 'rate_limit', 'K',
         'saturation', 'step', 'vtol', 'compensate', 'max_duration', 'objective'],
  defaults: {freq_range: '0.2:0.3', step: '1'},
  compute(ctx, state) { return designOf(run(ctx, 'design', state)); },
};

function designOf(report) {
  const point = (feasible) => report.candidates.filter((c) => c.feasible === feasible);
  return {
    numbers: report,
    plots: [{title: 'candidates: worst |R|/H over the box against duration', x: 'duration (s)', y: 'worst |R| / H', points: true,
             series: [{label: 'feasible', x: point(true).map((c) => c.duration), y: point(true).map((c) => c.worst_residual)},
                      {label: 'not feasible', x: point(false).map((c) => c.duration), y: point(false).map((c) => c.worst_residual)}]}],
  };
}

// A dropped log: identify the mode, identify-drive the dead-zone and rate limit, design over
// freq_range (default: the identified frequency +-10 %) through that drive, export the result.
// Its preview designs only a few fast families (previewFamilies: zv, zvd and ei, about 4 of the
// 80 ms of CPU a compensated design of all 15 takes natively for the virtual crane's log; si and
// um_si about 26 each, the other ten 1 to 5; docs/explorer.md) and exports the shortest of them;
// the families are designed independently, so the preview's candidates are the final's.
const previewFamilies = ['zv', 'zvd', 'ei'];
const log = {
  title: 'your log',
  keys: ['column', 'command_column', 'velocity_column', 'step', 'freq_range', 'format', 'dt'],
  defaults: {column: 'sway', command_column: 'command', velocity_column: 'velocity', step: '0.3', format: 'rrf'},
  commands: ['identify', 'identify-drive', 'design', 'export'],
  pageKeys: {column: 'COLUMN', command_column: 'COLUMN', velocity_column: 'COLUMN'},
  compute(ctx, state) { return logReport(ctx, state, []); },
  preview(ctx, state) {
    if (!ctx.logName) return null;
    const option = ctx.posicast.options('design').find((o) => o.name === '--shapers');
    const known = /\{([^}]*)\}/.exec(option?.type ?? '')?.[1].split(',') ?? [];
    const families = previewFamilies.filter((f) => known.includes(f));
    return families.length ? logReport(ctx, state, ['--shapers', families.join(',')]) : null;
  },
};

// The log's four runs; `families` the design's extra arguments (the preview's --shapers).
function logReport(ctx, state, families) {
  if (!ctx.logName) throw new RangeError('drop a CSV log here (or choose one): time, command, velocity and sway columns');
  // The log is in the module's files already; its drop's number keys the cached answers.
  const input = ['--in', '/log.csv'], log = {source: ctx.logId};
  const mode = run(ctx, 'identify', {column: state.column, command_column: state.command_column}, input, log);
  const drive = run(ctx, 'identify-drive', {command_column: state.command_column, velocity_column: state.velocity_column}, input, log);
  const box = state.freq_range || `${0.9 * mode.freq}:${1.1 * mode.freq}`;
  const chosen = run(ctx, 'design', {freq_range: box, zeta: String(mode.zeta), deadzone: String(drive.deadzone),
                                     rate_limit: String(drive.rate_limit), step: state.step, compensate: '1'}, families);
  const impulses = chosen.impulses.map((p) => `${p.t}:${p.a}`).join(',');
  const exported = run(ctx, 'export', {format: state.format, dt: state.dt, freq: String(chosen.design_freq)}, ['--impulses', impulses]);
  return {numbers: {identify: mode, drive, design: chosen}, text: exported.text, plots: []};
}

export const views = {shaper, predict, map, design, log};
