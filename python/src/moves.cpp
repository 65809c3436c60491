// The analyses of a move from Python, called directly: predict (a step or arrays (t, u)), move
// (rest to rest) and sweep (a figure's table, or the move with its dead-zone or frequency swept).
// No argument list, no file, no JSON in between; the fields are the CLI JSON's.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "commands/modal.hpp"
#include "commands/move.hpp"
#include "commands/predict.hpp"
#include "commands/report.hpp"
#include "commands/shaper.hpp"
#include "commands/sweep.hpp"
#include "fields.hpp"
#include "modal.hpp"
#include "posicast/io/table_csv.hpp"

namespace posicast::python {

namespace {
using namespace pybind11::literals;

// The command of predict: step=H, or the samples (t, u) joined as interp says.
PiecewiseLinear command_from(py::handle step, py::handle t, py::handle u, py::handle interp) {
  if (!step.is_none()) {
    if (!t.is_none()) throw py::value_error("step and command: give one of them, not both");
    const double H = number(step, "step", [](double) { return std::string(); });
    if (!std::isfinite(H)) throw py::value_error(fmt::format("step: expected a finite number, got '{}'", H));
    return PiecewiseLinear::step(H);
  }
  if (t.is_none()) throw py::value_error("one of step H or command FILE is required");
  const Vector tv = real_vector(t, "command's t");
  const Vector uv = real_vector(u, "command's u");
  if (tv.size() != uv.size())
    throw py::value_error(
        fmt::format("command's t, command's u: the arrays differ in length ({} and {})", tv.size(), uv.size()));
  require_increasing(tv, "command's t");
  const Interp how = choice(interp, "interp", cli::interps(), cli::interp_name, ChoiceWording::cli);
  return about("command", [&] { return PiecewiseLinear::from_samples(span_of(tv), span_of(uv), how); });
}

// A dict value, None when absent.
py::handle entry(const py::dict& d, const char* key) {
  return d.contains(key) ? py::handle(d[key]) : py::handle(py::none());
}

// modes=[(freq, weight), ...]: frequencies in Hz and finite weights != 0.
std::optional<std::vector<std::pair<double, double>>> weighted_modes(py::handle modes) {
  if (modes.is_none()) return std::nullopt;
  if (!py::isinstance<py::sequence>(modes) || py::isinstance<py::str>(modes) || py::len(modes) == 0)
    throw py::type_error("modes: expected a sequence of pairs (freq, weight)");
  std::vector<std::pair<double, double>> out;
  for (py::handle m : modes) {
    if (!py::isinstance<py::sequence>(m) || py::len(m) != 2)
      throw py::type_error("modes: expected a sequence of pairs (freq, weight)");
    const auto pair = py::reinterpret_borrow<py::sequence>(m);
    const double weight = number(pair[1], "modes");
    if (weight == 0.0) throw py::value_error("modes: a weight must be != 0");
    out.emplace_back(number(pair[0], "modes", check::frequency_hz), weight);
  }
  return out;
}
}  // namespace

cli::PlantModes plant_modes_from(const py::dict& plant, py::handle zeta) {
  cli::PlantModesRequest r;
  r.rigging = optional_number(entry(plant, "rigging"), "rigging", check::positive);
  r.mass_ratio = optional_number(entry(plant, "mass_ratio"), "mass_ratio", check::positive);
  r.modes = weighted_modes(entry(plant, "modes"));
  if (!entry(plant, "modes_from").is_none()) r.modes_from = py::str(entry(plant, "modes_from")).cast<std::string>();
  if ((r.rigging ? 1 : 0) + (r.modes ? 1 : 0) + (r.modes_from ? 1 : 0) > 1)
    throw py::value_error("rigging, modes, modes_from: give one of them");
  const std::optional<double> length = optional_number(entry(plant, "length"), "length", check::positive);
  const double g = optional_number(entry(plant, "gravity"), "gravity", check::positive).value_or(standard_gravity);
  const double z = zeta.is_none() ? 0.0 : number(zeta, "zeta", check::damping_ratio);
  if (r.modes_from && z != 0.0)
    throw py::value_error("zeta: not used with modes_from (the file's modes have their own)");
  return naming_keywords([&] { return cli::plant_modes(r, length, g, z); });
}

Mode plant_mode_from(const cli::PlantModes& modes, const py::dict& plant, py::handle freq, py::handle wn,
                     py::handle zeta) {
  if (!modes.any() && !entry(plant, "length").is_none()) {
    if (!freq.is_none() || !wn.is_none()) throw py::value_error("length excludes freq and wn: give one of them");
    const double g = optional_number(entry(plant, "gravity"), "gravity", check::positive).value_or(standard_gravity);
    return Mode(pendulum_wn(number(entry(plant, "length"), "length", check::positive), g),
                zeta.is_none() ? 0.0 : number(zeta, "zeta", check::damping_ratio));
  }
  if (!modes.any()) return mode_from(freq, wn, zeta);
  if (!freq.is_none() || !wn.is_none())
    throw py::value_error(std::string(modes.from.is_string()        ? "modes"
                                      : modes.from.contains("file") ? "modes_from"
                                                                    : "rigging") +
                          ": the plant's modes; freq and wn are not used with them");
  return modes.modes.front().mode;
}

namespace {
// The move of predict and sweep: the plant's mode, the command (step=H or the samples (t, u)),
// the shaper designed once, the drive with K resolved (eq. 19).
Move move_from(py::handle freq, py::handle wn, py::handle zeta, py::handle shaper, py::handle step, py::handle t,
               py::handle u, py::handle interp, py::handle K, py::handle plant, const py::dict& shaper_options,
               const py::kwargs& blocks, const cli::PlantModes& modes = {}, const py::dict& modal = {}) {
  Move move;
  move.mode = plant_mode_from(modes, modal, freq, wn, zeta);
  const DriveRequest d = drive_request_from(blocks, K);
  move.plant = choice(plant, "plant", cli::plant_kinds(), cli::plant_name, ChoiceWording::cli);
  move.command = command_from(step, t, u, interp);
  move.shaper = spec_from(shaper, shaper_options, move.mode);
  move.designed = about("", [&] { return cli::shaper_for(move.shaper, move.mode); });  // designed once
  move.drive = resolve_drive_or_raise(d, move.command.final_value(), move.mode);
  return move;
}

py::dict predict_py(py::handle freq, py::handle wn, py::handle zeta, py::handle shaper, py::handle step, py::handle t,
                    py::handle u, py::handle interp, py::handle K, py::handle plant, const py::dict& shaper_options,
                    const py::dict& ranges, const py::dict& modal, const py::kwargs& blocks) {
  const cli::PlantModes modes = plant_modes_from(modal, zeta);
  const Move move =
      move_from(freq, wn, zeta, shaper, step, t, u, interp, K, plant, shaper_options, blocks, modes, modal);
  const cli::RangeBox box = ranges_from(ranges);
  naming_keywords([&] { cli::require_box_for_limits(box, box.any()); });
  const Prediction p = about("", [&] { return predict(move); });
  cli::Report out{cli::prediction_json(move, p), {}};
  if (modes.any())
    cli::add_modal_residuals(out, modes, modal_residuals(p.signal, modes.modes, move.plant), move.plant, p.H);
  if (box.any()) naming_keywords([&] { cli::add_worst_over_box(out, *move.designed, move, box); });
  return to_python(out.json).cast<py::dict>();
}

// The move's profile: distance, speed, accel, jerk and the smoother (by name, at smoother_freq Hz
// or the mode's, in smoother_cells cells).
PointToPoint p2p_from(py::handle distance, py::handle speed, py::handle accel, py::handle jerk, py::handle smoother,
                      py::handle smoother_freq, py::handle smoother_cells, const Mode& mode) {
  PointToPoint p2p{number(distance, "distance"), number(speed, "speed", check::positive),
                   optional_number(accel, "accel", check::positive), optional_number(jerk, "jerk", check::positive)};
  if (smoother.is_none()) {
    if (!smoother_freq.is_none() || !smoother_cells.is_none())
      throw py::value_error(std::string(smoother_freq.is_none() ? "smoother_cells" : "smoother_freq") +
                            ": needs a smoother");
    return p2p;
  }
  const SmootherType type = choice(smoother, "smoother", smoother_types(), smoother_name);
  const double f = optional_number(smoother_freq, "smoother_freq", check::positive).value_or(mode.freq_hz());
  if (!smoother_cells.is_none()) {
    require_int(smoother_cells, "smoother_cells");
    const long long cells = smoother_cells.cast<long long>();
    if (cells < 1) throw py::value_error("smoother_cells: must be an int >= 1");
    p2p.smoother_cells = static_cast<std::size_t>(cells);
  }
  p2p.smoother = about("", [&] { return Smoother(type, f); });
  return p2p;
}

// move: a rest-to-rest move (rest_to_rest) through the drive; K relative to the cruise speed (as --K).
py::dict move_py(py::handle freq, py::handle wn, py::handle zeta, py::handle shaper, py::handle distance,
                 py::handle speed, py::handle accel, py::handle jerk, py::handle smoother, py::handle smoother_freq,
                 py::handle smoother_cells, py::handle K, py::handle plant, const py::dict& shaper_options,
                 const py::dict& ranges, const py::dict& modal, const py::kwargs& blocks) {
  const cli::PlantModes modes = plant_modes_from(modal, zeta);
  const cli::RangeBox box = ranges_from(ranges);
  naming_keywords([&] { cli::require_box_for_limits(box, box.any()); });
  Move move;
  move.mode = plant_mode_from(modes, modal, freq, wn, zeta);
  const PointToPoint p2p = p2p_from(distance, speed, accel, jerk, smoother, smoother_freq, smoother_cells, move.mode);
  const DriveRequest d = drive_request_from(blocks, K);
  move.plant = choice(plant, "plant", cli::plant_kinds(), cli::plant_name, ChoiceWording::cli);
  move.shaper = spec_from(shaper, shaper_options, move.mode);
  move.designed = about("", [&] { return cli::shaper_for(move.shaper, move.mode); });  // designed once
  move.drive = resolve_drive_or_raise(d, p2p.speed, move.mode);
  const MoveOutcome m = about("", [&] { return rest_to_rest(move, p2p); });  // its ArgumentError names the keyword
  cli::Report out{cli::move_json(move, p2p, m), {}};
  if (modes.any())
    cli::add_modal_residuals(out, modes, modal_residuals(m.whole.signal, modes.modes, move.plant), move.plant,
                             p2p.speed);
  if (box.any()) naming_keywords([&] { cli::add_move_over_box(out, move, m, box); });
  return to_python(out.json).cast<py::dict>();
}

// A table's columns as numpy arrays: float64 where every cell is a number or empty (NaN), else
// str (an empty cell "").
py::dict columns_of(const Table& t) {
  py::dict out;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    bool numeric = true;
    for (const auto& row : t.rows) numeric = numeric && !std::holds_alternative<std::string>(row[c]);
    py::list cells;
    for (const auto& row : t.rows) {
      if (const double* x = std::get_if<double>(&row[c])) cells.append(*x);
      else if (const std::string* s = std::get_if<std::string>(&row[c])) cells.append(*s);
      else if (numeric) cells.append(std::nan(""));
      else cells.append("");
    }
    out[py::str(t.columns[c])] =
        numeric ? py::object(py::array_t<double>(cells)) : py::module_::import("numpy").attr("array")(cells);
  }
  return out;
}

// The table written to out (a path, atomically, or None), its columns as `data`.
void with_data(py::dict& fields, const Table& t, py::handle out) {
  const std::optional<std::string> path = out.is_none() ? std::nullopt : std::optional(out.cast<std::string>());
  if (path)
    about("out", [&] {
      write_csv(t, *path);
      return 0;
    });
  fields["out"] = path ? py::object(py::str(*path)) : py::none();
  fields["rows"] = t.rows.size();
  fields["data"] = columns_of(t);
}

// sweep(figure): the figure's table with `points` (None: its default), and how well its closed
// form and numeric columns agree.
py::dict sweep_figure_py(py::handle figure, py::handle points, py::handle out) {
  const Figure f = choice(figure, "figure", figures(), figure_name, ChoiceWording::cli);
  std::optional<int> n;
  if (!points.is_none()) {
    require_int(points, "points");
    n = points.cast<int>();
  }
  const Table t = about("", [&] { return sweep(f, n); });
  py::dict fields("figure"_a = std::string(figure_name(f)), "max_closed_minus_numeric"_a = max_closed_minus_numeric(t));
  with_data(fields, t, out);
  return fields;
}

// sweep("deadzone" | "frequency"): the move of predict swept (sweep_move), its summary's fields.
py::dict sweep_move_py(py::handle axis, py::handle from, py::handle to, py::handle points, py::handle out,
                       py::handle freq, py::handle wn, py::handle zeta, py::handle shaper, py::handle step,
                       py::handle t, py::handle u, py::handle interp, py::handle K, py::handle plant,
                       const py::dict& shaper_options, const py::dict& ranges, const py::dict& modal,
                       const py::kwargs& blocks) {
  MoveSweep s;
  s.axis = choice(axis, "figure", sweep_axes(), sweep_axis_name, ChoiceWording::cli);
  s.from = optional_number(from, "from_");
  s.to = optional_number(to, "to");
  if (!points.is_none()) {
    require_int(points, "points");
    s.points = points.cast<int>();
  }
  const py::object H = step.is_none() && t.is_none() ? py::float_(1.0) : py::reinterpret_borrow<py::object>(step);
  s.move = move_from(freq, wn, zeta, shaper, H, t, u, interp, K, plant, shaper_options, blocks, {},
                     modal);  // step 1 by default; modal: a pendulum's length (and gravity) for the mode
  const cli::RangeBox box = ranges_from(ranges);
  naming_keywords([&] { cli::require_box_for_limits(box, box.any(), true); });  // threads: the rows
  s.over = cli::sweep_box(s.move, box);
  s.max_evaluations = box.evaluation_limit();
  s.threads = box.threads;
  const Table table = naming_keywords([&] { return sweep_move(s); });
  py::dict fields = to_python(cli::move_sweep_json(s.axis, summarize_move_sweep(table), s.over, box));
  with_data(fields, table, out);
  return fields;
}
}  // namespace

void bind_moves(py::module_& m) {
  m.def(
      "_plant_modes",
      [](const py::dict& modal, py::handle zeta) {
        py::list out;
        for (const WeightedMode& w : plant_modes_from(modal, zeta).modes)
          out.append(py::dict("freq"_a = w.mode.freq_hz(), "zeta"_a = w.mode.zeta(), "weight"_a = w.weight));
        return out;
      },
      "modal"_a, "zeta"_a, "the plant's modes of predict's, move's and simulate's keywords (lowest first)");
  m.def(
      "_plant_mode",
      [](const py::dict& modal, py::handle freq, py::handle wn, py::handle zeta) {
        const Mode plant = plant_mode_from(plant_modes_from(modal, zeta), modal, freq, wn, zeta);
        return py::dict("wn"_a = plant.wn(), "zeta"_a = plant.zeta());
      },
      "modal"_a, "freq"_a, "wn"_a, "zeta"_a, "the plant's mode (with modes, the lowest) of simulate's keywords");
  m.def("_predict", &predict_py, "freq"_a, "wn"_a, "zeta"_a, "shaper"_a, "step"_a, "t"_a, "u"_a, "interp"_a, "K"_a,
        "plant"_a, "shaper_options"_a, "ranges"_a, "modal"_a,
        "predict(move): the fields of posicast predict --json, computed directly");
  m.def("_move", &move_py, "freq"_a, "wn"_a, "zeta"_a, "shaper"_a, "distance"_a, "speed"_a, "accel"_a, "jerk"_a,
        "smoother"_a, "smoother_freq"_a, "smoother_cells"_a, "K"_a, "plant"_a, "shaper_options"_a, "ranges"_a,
        "modal"_a, "rest_to_rest: the fields of posicast move --json, computed directly");
  m.def("_sweep_figure", &sweep_figure_py, "figure"_a, "points"_a, "out"_a,
        "sweep(figure): the fields of posicast sweep FIGURE --json, with the table's columns as data");
  m.def("_sweep_move", &sweep_move_py, "axis"_a, "from_"_a, "to"_a, "points"_a, "out"_a, "freq"_a, "wn"_a, "zeta"_a,
        "shaper"_a, "step"_a, "t"_a, "u"_a, "interp"_a, "K"_a, "plant"_a, "shaper_options"_a, "ranges"_a,
        "modal"_a = py::dict(),
        "sweep_move: the fields of posicast sweep deadzone|frequency --json, with the table's columns as data");
}

}  // namespace posicast::python
