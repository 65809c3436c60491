#include "posicast/sim/experiment.hpp"

#include <cmath>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"
#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

namespace {
constexpr double z95 = 1.959963984540054;  // two-sided 95% normal quantile

class Procedure {
 public:
  Procedure(const VirtualCrane& crane, std::uint64_t seed)
      : crane_(crane),
        rng_(seed),
        H_(crane.params().max_speed),
        mode_(crane.mode()),
        zv_(zv_shaper(mode_)),
        rate_(crane.rate_limit()) {
    // Step (1): an unshaped step of H, no dead-zone. Identify amplitude, frequency and damping.
    const CraneRun run = crane_.run(PiecewiseLinear::step(H_), 0.0, std::nullopt, rng_);
    unit_ = identify_reference(run, run.tf, mode_);
    unit_r_ = r_value(exact_output(RateLimiter(rate_), PiecewiseLinear::step(H_)), mode_).magnitude();
  }

  const SinusoidFit& unit() const { return unit_; }

  // Steps (2)-(3): a ZV-shaped step of H through the drive, normalized by H P^_unit.
  CraneTrial trial(double d, std::optional<double> E) {
    std::optional<double> d_m;
    if (E) d_m = d * (1.0 + *E);  // eq. (27)
    const PiecewiseLinear shaped = shape(PiecewiseLinear::step(H_), zv_);
    const CraneRun run = crane_.run(shaped, d, d_m, rng_);
    const CameraWindow w = residual_window(run);
    CraneTrial t;
    t.d_over_H = d / H_;
    t.E = E;
    t.fit = fit_amplitude(w.t, w.y, run.tf, unit_.wd, unit_.sigma);
    const AmplitudeRatio ratio = amplitude_ratio(t.fit, unit_);
    t.measured = ratio.value;
    t.uncertainty = ratio.uncertainty;
    const double zeta = crane_.params().zeta;
    t.theory = E ? closed_form::zv_step_inverse_deadzone(H_, d, *E, zeta) / H_
                 : closed_form::zv_step_deadzone(H_, d, zeta) / H_;
    t.theory_linear = r_value(run.drive, mode_).magnitude() / unit_r_;  // eq. (16), exact
    return t;
  }

 private:
  VirtualCrane crane_;
  std::mt19937_64 rng_;
  double H_;
  Mode mode_;
  Shaper zv_;
  double rate_;
  SinusoidFit unit_;
  double unit_r_ = 0.0;
};
}  // namespace

CameraWindow residual_window(const CraneRun& run) {
  CameraWindow w;
  for (std::size_t i = 0; i < run.camera_t.size(); ++i)
    if (run.camera_t[i] >= run.window_start) {
      w.t.push_back(run.camera_t[i]);
      w.y.push_back(run.camera_swing[i]);
    }
  return w;
}

SinusoidFit identify_reference(const CraneRun& run, double t_ref, const Mode& expected) {
  const CameraWindow w = residual_window(run);
  const SinusoidFit unit = fit_damped_sinusoid(w.t, w.y, t_ref, expected.wd(), expected.sigma());
  // Every ratio is relative to this move: refuse to go on when it is not a clear measurement.
  if (!(unit.amplitude > 20.0 * unit.amplitude_sigma) || unit.zeta < 0.0 ||
      std::abs(unit.wd / expected.wd() - 1.0) > 0.1)
    throw Error(
        fmt::format("the reference move's swing cannot be measured: amplitude {:.3g} +- {:.2g} m "
                    "at {:.4g} Hz (zeta {:.3g}), expected ~{:.4g} Hz; raise H or K or lower the "
                    "camera noise",
                    unit.amplitude, unit.amplitude_sigma, unit.wn / (2 * M_PI), unit.zeta, expected.freq_hz()));
  return unit;
}

AmplitudeRatio amplitude_ratio(const SinusoidFit& trial, const SinusoidFit& reference) {
  const double A = trial.amplitude;
  const double U = reference.amplitude;
  // Far from zero the amplitude is nearly Gaussian: 1.96 sigma. Near zero hypot(a, b) is
  // Rayleigh-like and biased up, so use the radius of the 95% region of (a, b) itself,
  // sqrt(chi2_2(0.95)) = 2.448 sigma along its worst direction, which covers whatever A is.
  const double half = A >= 3.0 * trial.amplitude_sigma ? z95 * trial.amplitude_sigma : 2.4477 * trial.ab_sigma_max;
  return {A / U, std::hypot(half / U, z95 * A * reference.amplitude_sigma / (U * U))};
}

CraneExperiment deadzone_experiment(const VirtualCrane& crane, std::uint64_t seed, int points) {
  if (points < 2) throw Error("the dead-zone experiment needs at least 2 values of d");
  Procedure proc(crane, seed);
  CraneExperiment ex{crane.params(), seed, proc.unit(), {}};
  for (int i = 0; i < points; ++i) {
    const double d = crane.params().max_speed * i / (points - 1);
    ex.trials.push_back(proc.trial(d, std::nullopt));
  }
  return ex;
}

CraneExperiment mitigation_experiment(const VirtualCrane& crane, std::uint64_t seed, const MitigationGrid& grid) {
  for (double x : grid.d_over_H) require(check::positive(x), "d/H of a mitigation trial");
  for (double e : grid.E)
    if (!std::isfinite(e) || e < -1.0) throw Error("E of a mitigation trial must be finite and >= -1");
  Procedure proc(crane, seed);
  CraneExperiment ex{crane.params(), seed, proc.unit(), {}};
  for (double e : grid.E)
    for (double x : grid.d_over_H) ex.trials.push_back(proc.trial(x * crane.params().max_speed, e));
  return ex;
}

Table trials_table(const CraneExperiment& ex) {
  Table t{{"d_over_H", "E", "measured", "uncertainty", "theory", "theory_linear"}, {}};
  for (const auto& r : ex.trials) {
    Cell e;  // empty without an inverse dead-zone
    if (r.E) e = *r.E;
    t.add({r.d_over_H, std::move(e), r.measured, r.uncertainty, r.theory, r.theory_linear});
  }
  return t;
}

}  // namespace posicast
