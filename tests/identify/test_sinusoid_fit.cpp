// The damped-sinusoid fit on synthetic noisy signals with known parameters.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/identify/sinusoid_fit.hpp"
#include "posicast/rt/status.hpp"

using namespace posicast;

namespace {
struct Signal {
  std::vector<double> t, y;
};
// 30 Hz, 36 s, y = c + A e^{-s tau} cos(w tau + phi) + noise, tau = t - t_ref.
Signal synth(double A, double w, double zeta, double phi, double noise, std::uint64_t seed, double t_ref = 2.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  const double s = zeta * w / std::sqrt(1 - zeta * zeta);
  Signal sig;
  for (int k = 0; k < 1080; ++k) {
    const double t = 3.0 + k / 30.0;
    sig.t.push_back(t);
    sig.y.push_back(0.01 + A * std::exp(-s * (t - t_ref)) * std::cos(w * (t - t_ref) + phi) + n(rng));
  }
  return sig;
}
}  // namespace

TEST(Fit, RecoversAmplitudeFrequencyAndDampingWithoutNoise) {
  const Signal s = synth(0.2, 1.4, 0.01, 0.7, 0.0, 1);
  const SinusoidFit f = fit_damped_sinusoid(s.t, s.y, 2.0, 1.4 * 1.15);  // 15% off guess
  EXPECT_NEAR(f.amplitude, 0.2, 1e-9);
  EXPECT_NEAR(f.wd, 1.4, 1e-9);
  EXPECT_NEAR(f.zeta, 0.01, 1e-9);
  EXPECT_NEAR(f.phase, 0.7, 1e-8);
  EXPECT_NEAR(f.offset, 0.01, 1e-9);
}

TEST(Fit, NoisyEstimatesLieWithinTheirUncertainty) {
  // 200 noisy signals: each estimate within 1.96 sigma of the truth about 95% of the time, and the
  // reported sigma is the actual scatter of the estimates.
  int inside_A = 0, inside_w = 0, inside_z = 0;
  const int runs = 200;
  const double noise = 0.003;
  double sigma_sum = 0.0, sum = 0.0, sum2 = 0.0;
  for (int r = 0; r < runs; ++r) {
    const Signal s = synth(0.2, 1.4, 0.01, -1.0, noise, 100 + r);
    const SinusoidFit f = fit_damped_sinusoid(s.t, s.y, 2.0, 1.3);
    inside_A += std::abs(f.amplitude - 0.2) <= 1.96 * f.amplitude_sigma;
    inside_w += std::abs(f.wd - 1.4) <= 1.96 * f.wd_sigma;
    inside_z += std::abs(f.zeta - 0.01) <= 1.96 * f.zeta_sigma;
    sigma_sum += f.amplitude_sigma;
    sum += f.amplitude;
    sum2 += f.amplitude * f.amplitude;
  }
  // Binomial(200, 0.95): 3 standard deviations below 190 is 180; 199 or 200 (p = 4e-4) would say
  // the sigmas are inflated (measured 185, 190, 186; with the sigmas doubled all three are 200).
  for (const int inside : {inside_A, inside_w, inside_z}) {
    EXPECT_GE(inside, 180);
    EXPECT_LE(inside, 198);
  }
  // The scatter's standard deviation, estimated from 200 draws, is good to ~5%: allow 3 of those.
  const double scatter = std::sqrt(sum2 / runs - (sum / runs) * (sum / runs));
  EXPECT_NEAR(sigma_sum / runs / scatter, 1.0, 0.15);
  EXPECT_NEAR(sum / runs, 0.2, 3 * scatter / std::sqrt(runs));  // unbiased
}

TEST(Fit, KnownModeAmplitudeEvenInNoise) {
  int inside = 0;
  for (int r = 0; r < 200; ++r) {
    const Signal s = synth(0.001, 1.4, 0.01, 2.0, 0.003, 500 + r);  // amplitude 1/3 of the noise
    const SinusoidFit f = fit_amplitude(s.t, s.y, 2.0, 1.4, 0.01 * 1.4 / std::sqrt(1 - 1e-4));
    inside += std::abs(f.amplitude - 0.001) <= 1.96 * f.amplitude_sigma;
  }
  EXPECT_GE(inside, 180);
  EXPECT_LE(inside, 198);  // as above: both sides of 95 % (measured 193)
}

TEST(Fit, RejectsTooFewSamples) {
  const std::vector<double> t{0, 1, 2}, y{0, 1, 0};
  EXPECT_THROW(fit_damped_sinusoid(t, y, 0.0, 1.0), Error);
  EXPECT_THROW(fit_amplitude(t, y, 0.0, 1.0, 0.0), Error);
}
