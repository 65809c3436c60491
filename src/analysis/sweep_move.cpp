// A user's own move with its dead-zone or its plant frequency swept (analysis/sweep.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "box_signal.hpp"
#include "grid.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/parallel.hpp"
#include "posicast/analysis/sweep.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
constexpr std::array kAxes{SweepAxis::deadzone, SweepAxis::frequency};

// The sweep's ends: the axis's defaults where not given, checked (ArgumentError naming each).
std::pair<double, double> range_of(const MoveSweep& s) {
  const bool dz = s.axis == SweepAxis::deadzone;
  if (dz && (s.move.drive.deadzone || s.move.drive.deadzone_negative))
    throw ArgumentError("deadzone", ": a dead-zone sweep sets the dead-zone itself (from, to); give the drive none");
  const double H = s.move.command.final_value();
  if (dz && !s.to && H == 0.0)
    throw ArgumentError("to", ": give the largest dead-zone width: the command ends at 0, so 1.2 |H| is no default");
  const double from = s.from.value_or(dz ? 0.0 : 0.7), to = s.to.value_or(dz ? 1.2 * std::abs(H) : 1.3);
  const auto check = [dz](const char* name, double v) {
    if (dz ? !valid::width(v) : !valid::positive(v))
      throw ArgumentError(name, fmt::format(": expected {}, got {}",
                                            dz ? "a dead-zone width in [0, 1e150]" : "a frequency ratio > 0", v));
  };
  check("from", from);
  check("to", to);
  if (from > to) throw ArgumentError("from", fmt::format(" {} is above the sweep's end, to = {}", from, to));
  if (s.points < 2) throw ArgumentError("points", fmt::format(": expected at least 2, got {}", s.points));
  return {from, to};
}

// The box of s.over with the move's drive and command (`move`: s.move with its shaper designed and
// its design modes set), its swept axis checked to be a known value (the row sets it), and the
// whole sweep's cost checked against max_evaluations before any work.
std::optional<UncertainBox> box_of(const MoveSweep& s, const Move& move, double to) {
  if (!s.over) return std::nullopt;
  UncertainBox b = *s.over;
  b.drive = move.drive;
  b.command = move.command;
  if (s.axis == SweepAxis::deadzone && (!b.deadzone.known() || b.deadzone_negative))
    throw ArgumentError(b.deadzone.known() ? "deadzone_negative_range" : "deadzone_range",
                        ": a dead-zone sweep sets the width itself; range the others");
  if (s.axis == SweepAxis::frequency && !b.wn.known())
    throw ArgumentError("freq_range", ": a frequency sweep sets the frequency itself; range the others");
  UncertainBox widest = b;  // the costliest row: the largest width, or the highest frequency
  const double top = s.axis == SweepAxis::deadzone ? to : to * move.shaper.modes.front().wn();
  (s.axis == SweepAxis::deadzone ? widest.deadzone : widest.wn) = {top, top};
  require_within("points", std::to_string(s.points),
                 s.points * box::evaluation_cost(*move.designed, widest, BoxSearch::certified),
                 "knot terms of R over the box in all rows", "max_evaluations", s.max_evaluations);
  return b;
}

// The row's worst over the box with the swept value v held: {worst, bound}.
std::pair<Cell, Cell> worst_cells(UncertainBox b, const MoveSweep& s, const Move& move, double v) {
  if (s.axis == SweepAxis::deadzone) b.deadzone = {v, v};
  else b.wn = {move.mode.wn(), move.mode.wn()};
  const BoxWorst w = worst_over_box(*move.designed, move.drive.inverse.value_or(0.0), b, BoxSearch::certified);
  return {w.value, w.bound.value_or(w.value)};
}

// One row: `move` (the sweep's, its shaper designed) with the swept value v, predicted, and its
// worst over the box.
std::vector<Cell> row_at(const MoveSweep& s, Move move, const std::optional<UncertainBox>& box, double v,
                         double scale) {
  const bool dz = s.axis == SweepAxis::deadzone;
  if (dz) {
    move.drive.deadzone = v;
    move.drive.deadzone_negative.reset();
  } else {
    const Mode& design = move.shaper.modes.front();
    const Expected<Mode> plant = Mode::make(v * design.wn(), s.move.mode.zeta());
    if (!plant) throw Error(fmt::format("ratio {}: the plant's {}", v, message(plant.status())));
    move.mode = *plant;
  }
  const Prediction p = predict(move);
  Cell cf, eq;
  if (p.closed_form) {
    cf = p.closed_form->value * scale;
    eq = std::to_string(p.closed_form->equation) + (p.closed_form->generalized ? "g" : "");
  }
  std::vector<Cell> row{v,
                        dz ? Cell(v * scale) : Cell(move.mode.wn() / (2.0 * std::numbers::pi)),
                        cf,
                        eq,
                        p.r.magnitude() * scale,
                        p.simulated * scale};
  if (box) {
    const auto [worst, bound] = worst_cells(*box, s, move, v);
    row.insert(row.end(), {worst, bound});
  }
  return row;
}
}  // namespace

std::span<const SweepAxis> sweep_axes() noexcept { return kAxes; }

std::string_view sweep_axis_name(SweepAxis axis) noexcept {
  return axis == SweepAxis::deadzone ? "deadzone" : "frequency";
}

Table sweep_move(const MoveSweep& s) {
  const auto [from, to] = range_of(s);
  const std::string points = std::to_string(s.points);
  require_within("points", points, s.points, "rows", "max_points", s.max_points);
  const double knots = static_cast<double>(s.move.command.knots().size());
  require_within("points", points, s.points * knots, fmt::format("evaluations of a command of {} knots", knots),
                 "max_knot_evaluations", limits::knot_evaluations);  // fixed: max_evaluations bounds the box's
  const std::vector<double> values = detail::grid(from, to, s.points);
  const bool dz = s.axis == SweepAxis::deadzone;
  Move move = s.move;
  if (!dz && move.shaper.modes.empty()) move.shaper.modes = {move.mode};
  move.designed = designed_shaper(move);  // once: neither axis changes the shaper
  const std::optional<UncertainBox> box = box_of(s, move, to);
  Table t{{dz ? "d" : "ratio", dz ? "d_over_H" : "freq", "closed_form", "equation", "numeric", "simulated"}, {}};
  if (box) t.columns.insert(t.columns.end(), {"worst_over_box", "worst_bound"});
  const double H = move.command.final_value();
  const double scale = H != 0.0 ? 1.0 / std::abs(H) : 1.0;
  t.rows.resize(values.size());
  parallel_for(values.size(), s.threads, [&](std::size_t i) { t.rows[i] = row_at(s, move, box, values[i], scale); });
  return t;
}

MoveSweepSummary summarize_move_sweep(const Table& t) {
  // Columns: value, d_over_H | freq, closed_form, equation, numeric, simulated.
  MoveSweepSummary out;
  out.rows = t.rows.size();
  for (const auto& row : t.rows) {
    const double numeric = std::get<double>(row[4]);
    if (const double* cf = std::get_if<double>(&row[2])) {
      out.max_closed_minus_numeric = std::max(out.max_closed_minus_numeric.value_or(0.0), std::abs(*cf - numeric));
      ++out.closed_form_rows;
    }
    out.max_simulated_minus_numeric =
        std::max(out.max_simulated_minus_numeric, std::abs(std::get<double>(row[5]) - numeric));
    if (numeric >= out.worst) std::tie(out.worst, out.worst_at) = std::pair{numeric, std::get<double>(row[0])};
    if (row.size() < 8) continue;  // no box
    const double worst = std::get<double>(row[6]), bound = std::get<double>(row[7]);
    if (worst >= out.worst_over_box.value_or(0.0))
      out.worst_over_box = worst, out.worst_over_box_at = std::get<double>(row[0]);
    out.worst_over_box_bound = std::max(out.worst_over_box_bound.value_or(0.0), bound);
  }
  return out;
}

double max_closed_minus_numeric(const Table& t) {
  double worst = 0.0;
  const std::size_t cf = t.columns.size() - 2;
  for (const auto& row : t.rows)
    worst = std::max(worst, std::abs(std::get<double>(row[cf]) - std::get<double>(row[cf + 1])));
  return worst;
}

}  // namespace posicast
