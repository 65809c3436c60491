#include "posicast/analysis/move.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

namespace {
// The smallest positive gap between consecutive times (inf for fewer than two distinct ones).
double smallest_gap(const std::vector<double>& t) {
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] > t[i - 1]) gap = std::min(gap, t[i] - t[i - 1]);
  return gap;
}

// Times near the move's end resolve steps of 1024 ulps (as a resampling --dt must: the grid rule).
double resolution_at(double t) { return 1024.0 * (std::nextafter(t, std::numeric_limits<double>::infinity()) - t); }

// The shaped command's times must be representable at its time scale: neither the command's
// knots (a move of 1e-308 s beside a shaper of 1 s) nor the shaper's impulses (3.3 ns apart at
// t = 1e10 s) may be closer than the resolution of the latest time, or the shaped pulse loses a
// part (it would "stop at 0.5") or its impulses merge (|R| = 1 for a ZV move).
void require_resolved(const PiecewiseLinear& command, const Shaper& shaper, const PointToPoint& p2p) {
  std::vector<double> knots, impulses;
  for (const Knot& k : command.knots()) knots.push_back(k.t);
  for (const Impulse& p : shaper.impulses()) impulses.push_back(p.t);
  const double end = knots.back() + shaper.duration(), resolved = resolution_at(end);
  if (smallest_gap(knots) < resolved)
    throw ArgumentError("speed", fmt::format(" {} makes the move's command change within {:.3g} s, which times up to "
                                             "the shaped move's end at {:.3g} s cannot resolve (1024 ulps = {:.3g} s)",
                                             p2p.speed, smallest_gap(knots), end, resolved));
  if (smallest_gap(impulses) < resolved && p2p.accel &&
      2.0 * p2p.speed / *p2p.accel >= std::abs(p2p.distance) / p2p.speed)
    throw ArgumentError("accel",
                        fmt::format(" {} makes ramps that last {:.3g} s, whose times cannot resolve the shaper's "
                                    "impulses {:.3g} s apart (1024 ulps = {:.3g} s): they would merge",
                                    *p2p.accel, p2p.speed / *p2p.accel, smallest_gap(impulses), resolved));
  if (smallest_gap(impulses) < resolved)
    throw ArgumentError("distance",
                        fmt::format(" {} at speed {} makes a move of {:.3g} s, whose times cannot resolve "
                                    "the shaper's impulses {:.3g} s apart (1024 ulps = {:.3g} s): they "
                                    "would merge",
                                    p2p.distance, p2p.speed, knots.back(), smallest_gap(impulses), resolved));
}
}  // namespace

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
  require_resolved(move.command, *move.designed, p2p);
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
  // A speed near the largest double overflows the residual or the distance travelled (found by
  // fuzz_limits: 1.8e308 m/s): refused rather than reported as inf.
  for (const double v : {out.whole.r.magnitude(), out.start.magnitude(), out.stop.magnitude(), out.travelled,
                         out.position_error, out.whole.simulated, out.sway_amplitude.value_or(0.0)})
    if (!std::isfinite(v))
      throw ArgumentError("speed", fmt::format(" {} with distance {}: the move's residual or travel overflows a double",
                                               p2p.speed, p2p.distance));
  return out;
}

}  // namespace posicast
