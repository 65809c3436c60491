#include "posicast/analysis/move.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
// The command's first ramp, held at the peak: what the start alone would be.
PiecewiseLinear first_ramp(const PiecewiseLinear& command) {
  std::vector<Knot> k;
  for (const Knot& p : command.knots()) {
    if (!k.empty() && std::abs(p.y) < std::abs(k.back().y)) break;
    k.push_back(p);
  }
  return PiecewiseLinear(std::move(k));
}
}  // namespace

double distance_at(const PiecewiseLinear& v, double t) noexcept {
  const std::vector<Knot>& k = v.knots();
  double s = 0.0;  // trapezoids between knots, exact for straight segments
  std::size_t i = 1;
  for (; i < k.size() && k[i].t <= t; ++i) s += 0.5 * (k[i].y + k[i - 1].y) * (k[i].t - k[i - 1].t);
  if (k.empty() || t <= k.front().t) return 0.0;
  if (i < k.size()) s += 0.5 * (v.left(t) + k[i - 1].y) * (t - k[i - 1].t);  // into segment i
  else s += k.back().y * (t - k.back().t);                                   // held after the last knot
  return s;
}

PiecewiseLinear point_to_point_command(const PointToPoint& m) {
  if (!valid::finite(m.distance))
    throw ArgumentError("distance", fmt::format(": must be a finite number, got {}", m.distance));
  if (m.distance == 0.0) throw ArgumentError("distance", ": expected a distance other than 0");
  if (!valid::positive(m.speed))
    throw ArgumentError("speed", fmt::format(": must be a finite number > 0, got {}", m.speed));
  if (m.accel && !valid::positive(*m.accel))
    throw ArgumentError("accel", fmt::format(": must be a finite number > 0, got {}", *m.accel));
  const double X = std::abs(m.distance);
  const double sign = m.distance > 0.0 ? 1.0 : -1.0;
  std::vector<Knot> k;
  if (!m.accel) {  // steps: the speed held for X / speed
    const double T = X / m.speed;
    if (!(T > 0.0) || !std::isfinite(T))
      throw Error(fmt::format("a move of {} at {} takes no representable time", X, m.speed));
    k = {{0.0, 0.0}, {0.0, sign * m.speed}, {T, sign * m.speed}, {T, 0.0}};
  } else {
    const double A = *m.accel;
    const double ramp = m.speed / A;
    if (X >= m.speed * ramp) {  // trapezoid: cruise for X / speed - ramp
      const double cruise = X / m.speed - ramp;
      k = {{0.0, 0.0}, {ramp, sign * m.speed}, {ramp + cruise, sign * m.speed}, {2.0 * ramp + cruise, 0.0}};
    } else {  // triangle
      const double peak = std::sqrt(X * A);
      const double up = peak / A;
      k = {{0.0, 0.0}, {up, sign * peak}, {2.0 * up, 0.0}};
    }
  }
  for (const Knot& p : k)
    if (!std::isfinite(p.t) || !std::isfinite(p.y)) throw Error("the move's times overflow double precision");
  return tidy(std::move(k));
}

void require_outside_deadzone(double speed, const Drive& d) {
  const double pass = std::max(d.deadzone.value_or(0.0), d.deadzone_negative.value_or(0.0));
  if (!d.inverse && pass > 0.0 && speed <= pass)
    throw ArgumentError("speed", fmt::format(" {} is inside the dead-zone (d = {}): the drive passes nothing and the "
                                             "trolley does not move (raise the speed or add an inverse dead-zone)",
                                             speed, pass));
}

MoveOutcome rest_to_rest(Move move, const PointToPoint& p2p) {
  move.command = point_to_point_command(p2p);
  require_outside_deadzone(p2p.speed, move.drive);
  move.designed = designed_shaper(move);  // once, for the whole move and its start
  MoveOutcome out;
  out.whole = predict(move);
  const PiecewiseLinear& y = out.whole.signal;
  if (std::abs(y.final_value()) > 0.0)
    throw Error(fmt::format("the drive's output does not return to rest (it ends at {}): the trolley would not stop",
                            y.final_value()));
  // By linearity of eq. (7) in the signal: stop = whole - start, both at the whole's t_f.
  const PiecewiseLinear start = exact_output(drive_chain(move.drive), shape(first_ramp(move.command), *move.designed));
  const double tf = std::max(out.whole.r.tf, start.settle_time());
  out.start = r_value(start, move.mode, tf);
  out.stop = {out.whole.r.R * std::exp(-move.mode.sigma() * (tf - out.whole.r.tf)) - out.start.R, tf};
  for (const Knot& p : move.command.knots()) out.peak_speed = std::max(out.peak_speed, std::abs(p.y));
  out.commanded = p2p.distance;
  out.travelled = distance_at(y, y.knots().back().t);
  out.position_error = out.travelled - out.commanded;
  out.triangular = out.peak_speed < p2p.speed;
  out.duration = move.command.knots().back().t;
  if (move.plant == PlantKind::crane_payload) out.sway_amplitude = out.whole.r.magnitude() / move.mode.wd();
  return out;
}

}  // namespace posicast
