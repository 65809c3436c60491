// The virtual crane against the linear model, and the paper's procedures on it.
#include <cmath>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/status.hpp"
#include "posicast/sim/crane.hpp"
#include "posicast/sim/experiment.hpp"

using namespace posicast;

TEST(Crane, SmallSwingsFollowTheLinearModelEq15) {
  // H = 3 mm/s swings the hook by ~2 mm (theta ~ 4e-4 rad): the nonlinear pendulum's payload
  // velocity must match G of eq. (15) on the same trolley velocity to the ODE tolerance plus
  // the O(theta^2) nonlinearity, 1e-6 H.
  CraneParams p;
  p.max_speed = 0.003;
  p.noise = 0.0;
  const VirtualCrane crane(p);
  std::mt19937_64 rng(1);
  const PiecewiseLinear shaped = shape(PiecewiseLinear::step(p.max_speed), zv_shaper(crane.mode()));
  const CraneRun run = crane.run(shaped, 0.3 * p.max_speed, 0.2 * p.max_speed, rng, 0.05);
  const auto linear = response(SecondOrderPlant::crane_payload(crane.mode()), run.drive, run.trace_t);
  double worst = 0.0;
  for (std::size_t i = 0; i < linear.size(); ++i)
    worst = std::max(worst, std::abs(run.trace_payload_velocity[i] - linear[i]));
  EXPECT_LT(worst, 1e-8 * p.max_speed);                 // measured 3.8e-9 H
  for (std::size_t i = 0; i < run.trace_t.size(); ++i)  // no lag: the trolley follows the drive
    ASSERT_NEAR(run.trace_trolley_velocity[i], run.drive(run.trace_t[i]), 1e-12);
}

TEST(Crane, DriveLagOnlyScalesTheResidual) {
  // A first-order lag multiplies every residual by the same |1/(1 + tau mu)|: ratios keep.
  CraneParams p;
  p.noise = 0.0;
  p.drive_lag = 0.2;
  const CraneExperiment ex = deadzone_experiment(VirtualCrane(p), 3, 6);
  // measured 3.8e-5: the pendulum's O(theta^2) nonlinearity, as without a lag
  for (const auto& t : ex.trials) EXPECT_NEAR(t.measured, t.theory_linear, 1e-4) << t.d_over_H;
}

// An uncertainty u (a 95 % half-width) is honest when about 95 % of the trials fall within it,
// from both sides (binomial, 3 standard deviations for the n trials: 0.919..0.981 for 455,
// 0.906..0.994 for 220), and the deviations are not all far inside it either: mean
// |deviation| / u near E|z| / 1.96 = 0.407 of a normal (3 standard deviations of that mean:
// 0.93 / sqrt(n)). Approximate: trials of a small amplitude use a 2-D 95 % radius (a ratio near
// 0.51 there), and trials of one seed share its reference fit. Measured: 433 of 455 with a mean
// of 0.395; 210 of 220, 0.4075. With 4x the uncertainties both tests fail.
static void expect_honest_coverage(int inside, int total, double ratio_sum) {
  const double n = total, share = inside / n, mean = ratio_sum / n, band = 3.0 * std::sqrt(0.95 * 0.05 / n);
  EXPECT_NEAR(share, 0.95, band) << inside << " of " << total;
  EXPECT_NEAR(mean, 0.407, 0.93 / std::sqrt(n)) << "mean |deviation| / uncertainty";
}

TEST(Crane, NoisyExperimentsMatchTheoryWithinTheirUncertainty) {
  // Five seeds of both procedures (Fig. 11 and Fig. 16): 5 x (11 + 80) trials.
  int inside = 0, total = 0;
  double worst_eq24 = 0.0, ratio_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const CraneParams p;
    const CraneExperiment a = deadzone_experiment(VirtualCrane(p), seed, 11);
    const CraneExperiment b = mitigation_experiment(VirtualCrane(p), seed);  // the paper's grid
    for (const auto* ex : {&a, &b})
      for (const auto& t : ex->trials) {
        inside += std::abs(t.measured - t.theory_linear) <= t.uncertainty;
        ratio_sum += std::abs(t.measured - t.theory_linear) / t.uncertainty;
        ++total;
        worst_eq24 = std::max(worst_eq24, std::abs(t.theory - t.theory_linear));
      }
    EXPECT_NEAR(a.unit.zeta, p.zeta, 3 * a.unit.zeta_sigma);
    EXPECT_NEAR(a.unit.wn, std::sqrt(p.gravity / p.cable_length), 1e-3);
  }
  expect_honest_coverage(inside, total, ratio_sum);
  // Eq. (24): at K = 8 the rate limit (with zeta = 0.01) moves the ratios from eqs. (12)/(26) by
  // at most 0.0136 H over all these trials (measured 0.01353).
  EXPECT_LT(worst_eq24, 0.0136);
}

TEST(Crane, WhereEq24HoldsTheMeasurementsMatchEq12WithinUncertainty) {
  // Issue 3's check, literally: measured ratios within their uncertainty of eq. (12) in >= 95% of
  // the trials. It needs the drive's rate limit to be negligible against the camera's resolution,
  // which is the premise of eq. (24): at K = 1000 (t_r = 4.5 ms) the rate limit moves the ratio by
  // 2.4e-5 H at most, against an uncertainty of ~1.5e-3 H. (At the paper's K = 8 it moves it by up to 0.0136 H, ~8
  // uncertainties: that case is checked against the rate-limited prediction in the test above.)
  int inside = 0, total = 0;
  double ratio_sum = 0.0;
  for (std::uint64_t seed = 11; seed <= 30; ++seed) {
    CraneParams p;
    p.K = 1000.0;
    for (const auto& t : deadzone_experiment(VirtualCrane(p), seed, 11).trials) {
      inside += std::abs(t.measured - t.theory) <= t.uncertainty;
      ratio_sum += std::abs(t.measured - t.theory) / t.uncertainty;
      ++total;
      ASSERT_LT(std::abs(t.theory - t.theory_linear), 3e-5);  // measured 2.4e-5
    }
  }
  expect_honest_coverage(inside, total, ratio_sum);
}

TEST(Crane, RefusesMeaninglessMeasurements) {
  CraneParams noisy;
  noisy.noise = 1e3;  // the reference swing drowns: no ratio can be formed
  EXPECT_THROW(deadzone_experiment(VirtualCrane(noisy), 1, 3), Error);
  CraneParams fast;
  fast.camera_hz = 1e6;
  EXPECT_THROW(VirtualCrane{fast}, Error);
  CraneParams stiff;
  stiff.drive_lag = 1e-6;
  EXPECT_THROW(VirtualCrane{stiff}, Error);
}

TEST(Crane, ReproducibleForASeed) {
  const CraneParams p;
  const auto a = trials_table(deadzone_experiment(VirtualCrane(p), 42, 4));
  const auto b = trials_table(deadzone_experiment(VirtualCrane(p), 42, 4));
  const auto c = trials_table(deadzone_experiment(VirtualCrane(p), 43, 4));
  ASSERT_EQ(a.rows.size(), 4u);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_NE(a.rows, c.rows);
}

TEST(Crane, RejectsBadParameters) {
  CraneParams p;
  p.cable_length = -1.0;
  EXPECT_THROW(VirtualCrane{p}, Error);
  p = CraneParams{};
  p.zeta = 1.0;
  EXPECT_THROW(VirtualCrane{p}, Error);
  p = CraneParams{};
  p.ode.rtol = -1.0;  // refused when the crane is built, not at its first run
  EXPECT_THROW(VirtualCrane{p}, Error);
  EXPECT_THROW(deadzone_experiment(VirtualCrane(CraneParams{}), 1, 1), Error);
}
