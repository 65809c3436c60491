// A user's own move with its dead-zone or its plant frequency swept (analysis/sweep.hpp).
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "grid.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/sweep.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
constexpr std::array kAxes{SweepAxis::deadzone, SweepAxis::frequency};

void check_range(const MoveSweep& s) {
  const bool ok = s.axis == SweepAxis::deadzone ? valid::width(s.from) && valid::width(s.to) && s.from <= s.to
                                                : valid::positive(s.from) && valid::positive(s.to) && s.from <= s.to;
  if (!ok)
    throw Error(fmt::format(
        "a {} sweep needs {}, got [{}, {}]", sweep_axis_name(s.axis),
        s.axis == SweepAxis::deadzone ? "widths 0 <= from <= to <= 1e150" : "frequency ratios 0 < from <= to", s.from,
        s.to));
}
}  // namespace

std::span<const SweepAxis> sweep_axes() noexcept { return kAxes; }

std::string_view sweep_axis_name(SweepAxis axis) noexcept {
  return axis == SweepAxis::deadzone ? "deadzone" : "frequency";
}

Table sweep_move(const MoveSweep& s) {
  check_range(s);
  const std::string points = std::to_string(s.points);
  require_within("points", points, s.points, "rows", "max_points", limits::points);
  const double knots = static_cast<double>(s.move.command.knots().size());
  require_within("points", points, s.points * knots, fmt::format("evaluations of a command of {} knots", knots),
                 "max_evaluations", limits::knot_evaluations);
  const std::vector<double> values = detail::grid(s.from, s.to, s.points);
  const bool dz = s.axis == SweepAxis::deadzone;
  Table t{{dz ? "d" : "ratio", dz ? "d_over_H" : "freq", "closed_form", "equation", "numeric", "simulated"}, {}};
  Move move = s.move;
  if (!dz && move.shaper.modes.empty()) move.shaper.modes = {move.mode};
  move.designed = designed_shaper(move);  // once: neither axis changes the shaper
  const double H = move.command.final_value();
  const double scale = H != 0.0 ? 1.0 / std::abs(H) : 1.0;
  for (double v : values) {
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
    t.add({v, dz ? Cell(v * scale) : Cell(move.mode.wn() / (2.0 * std::numbers::pi)), cf, eq, p.r.magnitude() * scale,
           p.simulated * scale});
  }
  return t;
}

}  // namespace posicast
