#include "commands/move.hpp"

#include <cmath>

#include <fmt/format.h>

#include "commands/shaper.hpp"
#include "posicast/analysis/smoothing.hpp"

namespace posicast::cli {

namespace {
// The profile on a uniform grid: the command, the shaped command (the sum of its shifted copies,
// the smoother's train included), the drive's output (the trolley velocity) and its exact
// integral (the trolley position).
std::size_t write_profile(const std::string& path, double dt, double t_end, const MoveOutcome& m) {
  const double n = std::floor(t_end / dt * (1.0 + 1e-12)) + 1.0;  // t_end itself when dt divides it
  if (!(n <= 1e7)) throw Error(fmt::format("--dt {}: {} s of profile would be more than 10^7 rows", dt, t_end));
  CsvWriter csv(path, "t,command,shaped,velocity,position");
  const PiecewiseLinear& velocity = m.whole.signal;
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
    const double t = static_cast<double>(k) * dt;
    double shaped = 0.0;
    for (const Impulse& p : m.filter.impulses()) shaped += p.a * m.command(t - p.t);
    const double row[] = {t, m.command(t), shaped, velocity(t), distance_at(velocity, t)};
    csv.row(row, 5);
  }
  csv.commit();
  return static_cast<std::size_t>(n);
}

nlohmann::json chords_json(const std::optional<ChordApproximation>& c) {
  if (!c) return nullptr;
  return {{"step", c->step}, {"knots", c->knots}, {"r_bound", c->r_bound}, {"position_bound", c->position_bound}};
}

nlohmann::json smoother_json(const PointToPoint& p2p, const std::optional<SmootherOutcome>& s) {
  if (!s) return nullptr;
  return {{"type", std::string(smoother_name(p2p.smoother->type()))},
          {"freq", p2p.smoother->design_freq()},
          {"duration", s->duration},
          {"time_shift", s->time_shift},
          {"spread", s->spread},
          {"cells", p2p.smoother_cells},
          {"impulses", s->impulses},
          {"residual", s->residual},
          {"train_residual", s->train_residual},
          {"train_error", s->train_error},
          {"train_error_bound", s->train_error_bound},
          {"smoothing", s->smoothing}};
}

std::string profile_words(const PointToPoint& p, const MoveOutcome& m) {
  if (!p.accel) return "stepped speed";
  const std::string kind = p.jerk ? "an S-curve" : m.triangular ? "a triangle" : "a trapezoid";
  std::string words = kind;
  if (m.triangular) words += fmt::format(" (peak {:.6g}/s)", m.peak_speed);
  if (m.peak_accel && *m.peak_accel < *p.accel) words += fmt::format(" (peak accel {:.6g}/s^2)", *m.peak_accel);
  return words;
}

std::string smoother_text(const MoveRequest& r, const MoveOutcome& m) {
  if (!m.smoother) return {};
  const SmootherOutcome& s = *m.smoother;
  return fmt::format(
      "smoother {} at {:.6g} Hz: T_sm {:.6g} s (delay {:.6g} s, spread {:.6g} s), V = {:.6g} at the mode; its "
      "{} impulses {:.6g} (error {:.3g}, bound {:.3g}); Klipper's smoothing {:.6g} mm (its definition, at its "
      "{:g} mm/s^2 and scv {:g} mm/s, not this move's)\n",
      smoother_name(r.p2p.smoother->type()), r.p2p.smoother->design_freq(), s.duration, s.time_shift, s.spread,
      s.residual, s.impulses, s.train_residual, s.train_error, s.train_error_bound, s.smoothing, klipper_accel,
      klipper_scv);
}

std::string text_of(const MoveRequest& r, const Move& move, const MoveOutcome& m) {
  const Prediction& p = m.whole;
  const PointToPoint& q = r.p2p;
  std::string t = fmt::format(
      "move: {:.6g} at {:.6g}/s{}, {} shaper; {}, {:.6g} s, the drive settles at t = {:.6g} s\n", m.commanded, q.speed,
      q.accel
          ? fmt::format(" (ramps at {:.6g}/s^2{})", *q.accel, q.jerk ? fmt::format(", jerk {:.6g}/s^3", *q.jerk) : "")
          : std::string(),
      spec_label(move.shaper), profile_words(q, m), m.duration, p.r.tf);
  t += smoother_text(r, m);
  t += fmt::format("residual |R| = {:.6g} (start {:.6g}, stop {:.6g}; simulated {:.6g})", p.r.magnitude(),
                   m.start.magnitude(), m.stop.magnitude(), p.simulated);
  t += m.sway_amplitude ? fmt::format(", sway amplitude {:.6g}\n", *m.sway_amplitude) : std::string("\n");
  if (m.exact)
    t +=
        fmt::format("the continuous move's |R| = {:.9g} (closed form, a drive without blocks)\n", m.exact->magnitude());
  if (m.chords)
    t += fmt::format("the S-curve as {} chords of {:.3g} s: |R| within {:.3g}, the position within {:.3g}\n",
                     m.chords->knots, m.chords->step, m.chords->r_bound, m.chords->position_bound);
  const double error = m.position_error;
  t += fmt::format("the trolley stops at {:.9g}: error {:+.6g}{}\n", m.travelled, error,
                   std::abs(error) <= 1e-9 * std::abs(m.commanded) ? " (none)"
                   : move.drive.deadzone && !move.drive.inverse    ? " (what the dead-zone loses)"
                                                                   : "");
  return t;
}
}  // namespace

nlohmann::json move_json(const Move& move, const PointToPoint& p2p, const MoveOutcome& m) {
  const Prediction& p = m.whole;
  nlohmann::json j = to_json(move);
  j.update({{"distance", m.commanded},
            {"speed", p2p.speed},
            {"accel", to_json(p2p.accel)},
            {"jerk", to_json(p2p.jerk)},
            {"peak_speed", m.peak_speed},
            {"peak_accel", to_json(m.peak_accel)},
            {"triangular", m.triangular},
            {"duration", m.duration},
            {"r_value", p.r.magnitude()},
            {"r_phase", p.r.phase()},
            {"r_value_exact", m.exact ? nlohmann::json(m.exact->magnitude()) : nlohmann::json(nullptr)},
            {"tf_exact", m.exact ? nlohmann::json(m.exact->tf) : nlohmann::json(nullptr)},
            {"start_residual", m.start.magnitude()},
            {"stop_residual", m.stop.magnitude()},
            {"simulated", p.simulated},
            {"sway_amplitude", to_json(m.sway_amplitude)},
            {"tf", p.r.tf},
            {"final_position", m.travelled},
            {"position_error", m.position_error},
            {"chords", chords_json(m.chords)},
            {"smoother", smoother_json(p2p, m.smoother)}});
  return j;
}

void add_move_over_box(Report& out, const Move& move, const MoveOutcome& m, const RangeBox& ranges) {
  Move used = move;  // the same command and filter over the box
  used.command = m.command;
  add_worst_over_box(out, m.filter, used, ranges);
}

Report move_report(const MoveRequest& r) {
  naming_options([&] { require_box_for_limits(r.ranges, r.ranges.any()); });
  Move move;
  move.mode = r.mode;
  move.shaper = r.shaper;
  move.designed = shaper_for(r.shaper, r.mode);
  move.plant = r.drive.plant;
  move.drive = drive_of(r.drive, r.p2p.speed, r.mode);  // --K: relative to the cruise speed
  PointToPoint p2p = r.p2p;
  if (r.smoother)
    p2p.smoother = naming_options([&] { return Smoother(*r.smoother, r.smoother_freq.value_or(r.mode.freq_hz())); });
  const MoveRequest with{r.mode, r.shaper, r.drive, p2p, r.smoother, r.smoother_freq, r.out, r.dt, r.ranges, r.modes};
  const MoveOutcome m = naming_options([&] { return rest_to_rest(move, p2p); });
  const Prediction& p = m.whole;

  Report out;
  out.json = move_json(move, p2p, m);
  out.text = text_of(with, move, m);
  if (r.modes.any())  // |R|/H with H the cruise speed, the velocity command's height
    add_modal_residuals(out, r.modes, modal_residuals(p.signal, r.modes.modes, move.plant), move.plant, r.p2p.speed);
  if (r.ranges.any()) add_move_over_box(out, move, m, r.ranges);
  if (r.out) {
    const double t_end = p.r.tf + 2.0 * move.mode.period();
    const double dt = r.dt.value_or(t_end / 2000.0);
    const std::size_t rows = write_profile(*r.out, dt, t_end, m);
    out.json["out"] = *r.out;
    out.json["rows"] = rows;
    out.text += fmt::format("wrote {} rows to {} (dt = {:.6g} s)\n", rows, *r.out, dt);
  }
  return out;
}

}  // namespace posicast::cli
