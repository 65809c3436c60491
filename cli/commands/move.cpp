#include "commands/move.hpp"

#include <cmath>

#include <fmt/format.h>

#include "commands/shaper.hpp"

namespace posicast::cli {

namespace {
// The profile on a uniform grid: the command, the shaped command, the drive's output (the
// trolley velocity) and its exact integral (the trolley position).
std::size_t write_profile(const std::string& path, double dt, double t_end, const PiecewiseLinear& command,
                          const PiecewiseLinear& shaped, const PiecewiseLinear& velocity) {
  const double n = std::floor(t_end / dt * (1.0 + 1e-12)) + 1.0;  // t_end itself when dt divides it
  if (!(n <= 1e7)) throw Error(fmt::format("--dt {}: {} s of profile would be more than 10^7 rows", dt, t_end));
  CsvWriter csv(path, "t,command,shaped,velocity,position");
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
    const double t = static_cast<double>(k) * dt;
    const double row[] = {t, command(t), shaped(t), velocity(t), distance_at(velocity, t)};
    csv.row(row, 5);
  }
  csv.commit();
  return static_cast<std::size_t>(n);
}
}  // namespace

Report move_report(const MoveRequest& r) {
  Move move;
  move.mode = r.mode;
  move.shaper = r.shaper;
  move.designed = shaper_for(r.shaper, r.mode);
  move.plant = r.drive.plant;
  move.drive = drive_of(r.drive, r.p2p.speed, r.mode);  // --K: relative to the cruise speed
  const Drive& d = move.drive;
  const MoveOutcome m = naming_options([&] { return rest_to_rest(move, r.p2p); });
  const Prediction& p = m.whole;
  const double error = m.position_error;
  const bool triangle = m.triangular;

  Report out;
  out.json = to_json(move);
  out.json.update({{"distance", m.commanded},
                   {"speed", r.p2p.speed},
                   {"accel", to_json(r.p2p.accel)},
                   {"peak_speed", m.peak_speed},
                   {"triangular", triangle},
                   {"duration", m.duration},
                   {"r_value", p.r.magnitude()},
                   {"r_phase", p.r.phase()},
                   {"start_residual", m.start.magnitude()},
                   {"stop_residual", m.stop.magnitude()},
                   {"simulated", p.simulated},
                   {"sway_amplitude", to_json(m.sway_amplitude)},
                   {"tf", p.r.tf},
                   {"final_position", m.travelled},
                   {"position_error", error}});

  std::string& t = out.text;
  t = fmt::format("move: {:.6g} at {:.6g}/s{}, {} shaper; {}, {:.6g} s, the drive settles at t = {:.6g} s\n",
                  m.commanded, r.p2p.speed,
                  r.p2p.accel ? fmt::format(" (ramps at {:.6g}/s^2)", *r.p2p.accel) : std::string(),
                  shaper_type_name(move.shaper.type),
                  !r.p2p.accel ? "stepped speed"
                  : triangle   ? fmt::format("a triangle (peak {:.6g}/s)", m.peak_speed)
                               : "a trapezoid",
                  m.duration, p.r.tf);
  t += fmt::format("residual |R| = {:.6g} (start {:.6g}, stop {:.6g}; simulated {:.6g})", p.r.magnitude(),
                   m.start.magnitude(), m.stop.magnitude(), p.simulated);
  t += m.sway_amplitude ? fmt::format(", sway amplitude {:.6g}\n", *m.sway_amplitude) : std::string("\n");
  t += fmt::format("the trolley stops at {:.9g}: error {:+.6g}{}\n", m.travelled, error,
                   std::abs(error) <= 1e-9 * std::abs(m.commanded) ? " (none)"
                   : d.deadzone && !d.inverse                      ? " (what the dead-zone loses)"
                                                                   : "");
  if (r.out) {
    const PiecewiseLinear command = point_to_point_command(r.p2p);
    const double t_end = p.r.tf + 2.0 * move.mode.period();
    const double dt = r.dt.value_or(t_end / 2000.0);
    const std::size_t rows = write_profile(*r.out, dt, t_end, command, shape(command, *move.designed), p.signal);
    out.json["out"] = *r.out;
    out.json["rows"] = rows;
    t += fmt::format("wrote {} rows to {} (dt = {:.6g} s)\n", rows, *r.out, dt);
  }
  return out;
}

}  // namespace posicast::cli
