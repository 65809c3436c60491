#include "posicast/sim/experiment_machine.hpp"

#include <random>
#include <vector>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/sim/experiment.hpp"

namespace posicast {

namespace {
// A dead-zone as a fraction of H: with H <= 1000 m/s (VirtualCrane) the width stays far inside valid::max_width.
void require_d_over_H(double d_over_H) {
  if (!(valid::non_negative(d_over_H) && d_over_H <= 100.0))
    throw ArgumentError("d_over_H", fmt::format(" must be in [0, 100], got {}", d_over_H));
}
}  // namespace

Table machine_log(const VirtualCrane& crane, std::uint64_t seed, double d_over_H, int holds, double velocity_noise) {
  require_d_over_H(d_over_H);
  require(check::non_negative(velocity_noise), "velocity noise");
  if (holds < 1 || holds > 10000) throw Error(fmt::format("holds: expected 1 to 10000, got {}", holds));
  std::mt19937_64 rng(seed);
  const double H = crane.params().max_speed;
  std::uniform_real_distribution<double> level(-H, H), hold(2.0, 5.0);
  std::vector<Knot> k{{0.0, 0.0}};
  double t = 1.0;
  for (int i = 0; i <= holds; ++i) {  // the last one: the step to H whose free swing ends the log
    const double u = i == holds ? H : level(rng);
    k.push_back({t, k.back().y});
    k.push_back({t, u});
    t += hold(rng);
  }
  const PiecewiseLinear command = tidy(std::move(k));
  const CraneRun run = crane.run(command, d_over_H * H, std::nullopt, rng);
  std::normal_distribution<double> encoder(0.0, velocity_noise * H);
  Table out{{"t", "command", "velocity", "sway"}, {}};
  for (std::size_t i = 0; i < run.camera_t.size(); ++i) {
    const double ti = run.camera_t[i];
    out.add({ti, command(ti), run.drive(ti) + encoder(rng), run.camera_swing[i]});
  }
  return out;
}

CraneTrace trace_move(const VirtualCrane& crane, std::uint64_t seed, double d_over_H,
                      const std::optional<Shaper>& shaper, std::optional<double> inverse, double trace_dt) {
  require_d_over_H(d_over_H);
  require(check::positive(trace_dt), "trace step");
  if (inverse) require(check::width(*inverse), "inverse dead-zone d_m");
  std::mt19937_64 rng(seed);
  const double H = crane.params().max_speed;
  const PiecewiseLinear shaped = shape(PiecewiseLinear::step(H), shaper ? *shaper : zv_shaper(crane.mode()));
  const CraneRun run = crane.run(shaped, d_over_H * H, inverse, rng, trace_dt);
  CraneTrace out;
  out.table = {{"t", "d_over_H", "command", "trolley_velocity", "swing", "swing_measured"}, {}};
  std::size_t cam = 0;
  for (std::size_t i = 0; i < run.trace_t.size(); ++i) {
    const double ti = run.trace_t[i];
    Cell measured;  // the camera frame falling in this trace step, if any
    while (cam < run.camera_t.size() && run.camera_t[cam] < ti - 0.5 * trace_dt) ++cam;
    if (cam < run.camera_t.size() && run.camera_t[cam] < ti + 0.5 * trace_dt) measured = run.camera_swing[cam];
    out.table.add({ti, d_over_H, shaped(ti), run.trace_trolley_velocity[i], run.trace_swing[i], measured});
  }
  const Mode m = crane.mode_at(crane.final_length());
  const CameraWindow w = residual_window(run);
  out.residual = fit_amplitude(w.t, w.y, run.tf, m.wd(), m.sigma());
  return out;
}

}  // namespace posicast
