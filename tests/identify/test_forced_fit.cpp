// fit_forced_modes (identify/forced_fit.hpp) on synthetic logs of a response to a logged input,
// the response integrated independently (Runge-Kutta, tests/identify/synthetic.hpp): exact
// without noise for each input kind, honest sigmas over many logs with white and AR(1) noise,
// and what it refuses or warns about. Also: a free-decay fit of a forced log is never confidently
// wrong, and a frequency that changes with amplitude is flagged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "posicast/identify/forced_fit.hpp"
#include "posicast/identify/mode_fit.hpp"
#include "synthetic.hpp"

using namespace posicast;
using namespace identify_test;

namespace {

std::vector<double> times(std::size_t n, double fs, double t0 = 0.0) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = t0 + static_cast<double>(i) / fs;
  return t;
}

InputKind kind_of(Input input) {
  return input == Input::acceleration ? InputKind::acceleration
         : input == Input::velocity   ? InputKind::velocity
                                      : InputKind::position;
}

TEST(ForcedFit, ExactWithoutNoiseForEveryInput) {
  // A crane's sway (0.35 Hz, rope 2.03 m: gain -1/L) answering the trolley's velocity, and the same
  // input read as acceleration or position; starting mid-swing, with an offset.
  const double fs = 20.0;
  const std::size_t n = 1200;
  const std::vector<double> t = times(n, fs, 4.0), u = trolley_velocity(n, fs, 0.5, 0.4, 3);
  for (Input input : {Input::velocity, Input::acceleration, Input::position}) {
    SCOPED_TRACE(static_cast<int>(input));
    const std::vector<Oscillator> truth{{0.35, 0.03, -1.0 / 2.03, 0.02, -0.01}};
    const std::vector<double> y = forced_response(truth, t, u, input, 0.1);
    const ModeFit f = fit_forced_modes(t, y, u, kind_of(input));
    ASSERT_EQ(f.modes.size(), 1u);
    EXPECT_EQ(f.method, FitMethod::forced);
    EXPECT_NEAR(f.modes[0].freq / 0.35, 1.0, 1e-7);
    EXPECT_NEAR(f.modes[0].zeta, 0.03, 1e-7);
    EXPECT_NEAR(f.modes[0].gain * 2.03, -1.0, 1e-6);
    EXPECT_NEAR(f.offset, 0.1, 1e-7);
    EXPECT_LT(f.residual_rms, 1e-8);
  }
}

TEST(ForcedFit, TwoAndThreeModes) {
  // A hook and payload (0.3 and 0.8 Hz) answering the trolley, then a third mode at 1.9 Hz.
  const double fs = 25.0;
  const std::size_t n = 3000;
  const std::vector<double> t = times(n, fs), u = trolley_velocity(n, fs, 0.5, 0.5, 8);
  std::vector<Oscillator> truth{{0.3, 0.01, -0.4}, {0.8, 0.04, 0.15}, {1.9, 0.02, 0.05}};
  for (std::size_t modes : {2u, 3u}) {
    SCOPED_TRACE(modes);
    const std::vector<Oscillator> used(truth.begin(), truth.begin() + static_cast<std::ptrdiff_t>(modes));
    const std::vector<double> y = forced_response(used, t, u, Input::velocity);
    const ModeFit f = fit_forced_modes(t, y, u, InputKind::velocity, modes);
    ASSERT_EQ(f.modes.size(), modes);
    for (std::size_t k = 0; k < modes; ++k) {
      EXPECT_NEAR(f.modes[k].freq / used[k].freq, 1.0, 1e-7);
      EXPECT_NEAR(f.modes[k].zeta, used[k].zeta, 1e-7);
      EXPECT_NEAR(f.modes[k].gain / used[k].gain, 1.0, 1e-6);
    }
  }
}

// A random crane log: f in [0.2, 1] Hz, zeta in [0.005, 0.1], rope gain -1/L, sampled at 10 to 30
// samples per period... (fs 20 Hz), 60 s; noise 2% to 10% of the sway's range, white or AR(1).
struct ForcedCase {
  Oscillator mode;
  std::vector<double> t, u, y;
};
ForcedCase forced_case(std::mt19937_64& rng, double rho, bool rest = true) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  ForcedCase c;
  c.mode.freq = 0.2 + 0.8 * uni(rng);
  c.mode.zeta = 0.005 + 0.095 * uni(rng);
  c.mode.gain = -1.0 / (9.80665 / std::pow(two_pi * c.mode.freq, 2));
  const double fs = 20.0;
  const std::size_t n = 1200;
  c.t = times(n, fs, 100.0 * uni(rng));
  c.u = trolley_velocity(n, fs, 0.5, 0.4, rng(), rest);
  c.y = forced_response({c.mode}, c.t, c.u, Input::velocity, uni(rng) - 0.5);
  double lo = c.y[0], hi = c.y[0];
  for (double v : c.y) lo = std::min(lo, v), hi = std::max(hi, v);
  const double sd = (hi - lo) * (0.02 + 0.08 * uni(rng));
  const std::vector<double> e = ar1_noise(n, sd, rho, rng());
  for (std::size_t i = 0; i < n; ++i) c.y[i] += e[i];
  return c;
}

struct Coverage {
  int runs = 0, freq1 = 0, freq2 = 0, zeta1 = 0, zeta2 = 0, warned = 0;
  void add(const ModeEstimate& m, double freq, double zeta, bool warning) {
    ++runs;
    freq1 += std::abs(m.freq - freq) <= m.freq_sigma, freq2 += std::abs(m.freq - freq) <= 2.0 * m.freq_sigma;
    zeta1 += std::abs(m.zeta - zeta) <= m.zeta_sigma, zeta2 += std::abs(m.zeta - zeta) <= 2.0 * m.zeta_sigma;
    warned += warning;
  }
  // Nominal: 68.3% within 1 sigma, 95.4% within 2. Over 200 logs (binomial sd 3.3% and 1.5%):
  // 2 sigma covers at least 88% (the issue asks 80%), 1 sigma at most 80%: sigmas 1.5x too small
  // cover ~82% at 2 sigma and fail; 1.5x too wide cover ~82% at 1 sigma and fail.
  void expect_honest(const char* what) const {
    const auto share = [&](int k) { return k / static_cast<double>(runs); };
    std::printf("%s: coverage over %d logs: freq %.3f (1 sigma) %.3f (2 sigma), zeta %.3f %.3f; warned %d\n", what,
                runs, share(freq1), share(freq2), share(zeta1), share(zeta2), warned);
    EXPECT_GE(share(freq2), 0.88) << what;
    EXPECT_GE(share(zeta2), 0.88) << what;
    EXPECT_LE(share(freq1), 0.80) << what;
    EXPECT_LE(share(zeta1), 0.80) << what;
    EXPECT_GE(share(freq1), 0.55) << what;
    EXPECT_GE(share(zeta1), 0.55) << what;
    EXPECT_LE(warned, runs / 20) << what;  // warnings on data that fit the model: rare
  }
};

TEST(ForcedFit, UncertaintiesAreHonestForWhiteAndColouredNoise) {
  for (double rho : {0.0, 0.9}) {
    std::mt19937_64 rng(rho == 0.0 ? 41 : 42);
    Coverage cov;
    for (int i = 0; i < 200; ++i) {
      const ForcedCase c = forced_case(rng, rho);
      const ModeFit f = fit_forced_modes(c.t, c.y, c.u, InputKind::velocity);
      cov.add(f.modes[0], c.mode.freq, c.mode.zeta, !f.warnings.empty());
      if (rho == 0.0) { EXPECT_LE(f.noise.ar.size(), 1u) << f.noise.name(); }
    }
    cov.expect_honest(rho == 0.0 ? "forced, white noise" : "forced, AR(1) rho 0.9");
  }
}

TEST(ModeFitNoise, FreeDecayUncertaintiesAreHonestForColouredNoise) {
  // 200 free decays with AR(1) rho = 0.9 noise: the white-noise sigmas covered 42-53% at 2 sigma.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Coverage cov;
  for (int i = 0; i < 200; ++i) {
    const Decay mode{0.2 + 2.0 * uni(rng), 0.005 + 0.05 * uni(rng), 1.0, 6.28 * uni(rng)};
    const double fs = 20.0 * mode.freq * (1.0 + uni(rng));
    const auto n = static_cast<std::size_t>(fs / mode.freq * (10.0 + 20.0 * uni(rng)));
    DecayLog log = decay_log({mode}, fs, n, 0.0, 1, uni(rng) - 0.5, 0.0, 10.0 * uni(rng));
    const std::vector<double> e = ar1_noise(n, 0.02 + 0.08 * uni(rng), 0.9, rng());
    for (std::size_t k = 0; k < n; ++k) log.y[k] += e[k];
    const ModeFit f = fit_modes(log.t, log.y);
    cov.add(f.modes[0], mode.freq, mode.zeta, !f.warnings.empty());
    EXPECT_FALSE(f.noise.ar.empty());  // the colour is seen
  }
  cov.expect_honest("free decay, AR(1) rho 0.9");
}

TEST(ForcedFit, AFreeDecayFitOfAForcedLogIsNeverConfidentlyWrong) {
  // The trolley keeps moving: a free-decay fit over the whole log must refuse, warn, or cover the
  // truth with its 2 sigma; the forced fit of the same log finds it (within 5 sigma).
  std::mt19937_64 rng(5);
  int refused = 0, warned = 0, covered = 0;
  for (int i = 0; i < 50; ++i) {
    const ForcedCase c = forced_case(rng, i % 2 == 0 ? 0.0 : 0.9, false);
    try {
      const ModeFit f = fit_modes(c.t, c.y);
      const ModeEstimate& m = f.modes[0];
      const bool inside =
          std::abs(m.freq - c.mode.freq) <= 2.0 * m.freq_sigma && std::abs(m.zeta - c.mode.zeta) <= 2.0 * m.zeta_sigma;
      EXPECT_TRUE(!f.warnings.empty() || inside)
          << i << ": " << m.freq << " +- " << m.freq_sigma << " for " << c.mode.freq << ", zeta " << m.zeta << " +- "
          << m.zeta_sigma << " for " << c.mode.zeta;
      warned += !f.warnings.empty(), covered += inside;
    } catch (const Error&) { ++refused; }
    const ModeFit g = fit_forced_modes(c.t, c.y, c.u, InputKind::velocity);
    EXPECT_LE(std::abs(g.modes[0].freq - c.mode.freq), 5.0 * g.modes[0].freq_sigma) << i;
    EXPECT_LE(std::abs(g.modes[0].zeta - c.mode.zeta), 5.0 * g.modes[0].zeta_sigma) << i;
  }
  std::printf("free-decay fits of 50 forced logs: %d refused, %d warned, %d covered the truth\n", refused, warned,
              covered);
}

TEST(ForcedFit, RefusesAnInputThatDoesNotMoveAndWarnsOfOneThatDoesNotDrive) {
  const double fs = 20.0;
  const std::size_t n = 1200;
  const std::vector<double> t = times(n, fs);
  const std::vector<double> still(n, 0.3);
  const DecayLog decay = decay_log({{0.5, 0.02, 1.0}}, fs, n, 0.01, 9);
  expect_error([&] { fit_forced_modes(t, decay.y, still, InputKind::velocity); }, "does not move");
  std::vector<double> ramp(n);
  for (std::size_t i = 0; i < n; ++i) ramp[i] = 0.1 * t[i];
  expect_error([&] { fit_forced_modes(t, decay.y, ramp, InputKind::position); }, "no acceleration");
  // An input unrelated to the free decay: the mode is found, with a warning that nothing drives it.
  const std::vector<double> unrelated = trolley_velocity(n, fs, 0.5, 0.4, 10);
  const ModeFit f = fit_forced_modes(t, decay.y, unrelated, InputKind::velocity);
  ASSERT_FALSE(f.warnings.empty());
  EXPECT_NE(f.warnings[0].find("not driven by the input"), std::string::npos) << f.warnings[0];
  EXPECT_LE(std::abs(f.modes[0].freq - 0.5), 5.0 * f.modes[0].freq_sigma);
  std::vector<double> bad = unrelated;
  bad[3] = NAN;
  expect_error([&] { fit_forced_modes(t, decay.y, bad, InputKind::velocity); }, "finite");
  expect_error([&] { fit_forced_modes(t, decay.y, std::span(unrelated).first(10), InputKind::velocity); },
               "input values");
}

TEST(ModeFitChecks, AFrequencyThatChangesWithAmplitudeIsFlagged) {
  // A pendulum released at 60 degrees: sin(theta), not theta, so its frequency rises 7% as it
  // decays. The halves of the window disagree and the fit says so.
  const double wn = two_pi * 0.5, zeta = 0.01, fs = 50.0;
  std::vector<double> t, y;
  double th = 60.0 * std::numbers::pi / 180.0, om = 0.0;
  const int sub = 20;
  const double h = 1.0 / (fs * sub);
  const auto acc = [&](double a, double w) { return -wn * wn * std::sin(a) - 2.0 * zeta * wn * w; };
  for (int i = 0; i < 3000; ++i) {
    t.push_back(i / fs);
    y.push_back(th);
    for (int j = 0; j < sub; ++j) {
      const double k1a = om, k1w = acc(th, om), k2a = om + 0.5 * h * k1w, k2w = acc(th + 0.5 * h * k1a, k2a);
      const double k3a = om + 0.5 * h * k2w, k3w = acc(th + 0.5 * h * k2a, k3a);
      const double k4a = om + h * k3w, k4w = acc(th + h * k3a, k4a);
      th += h / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
      om += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    }
  }
  const std::vector<double> e = ar1_noise(t.size(), 0.002, 0.0, 4);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += e[i];
  const ModeFit f = fit_modes(t, y);
  bool halves = false;
  for (const std::string& w : f.warnings) halves |= w.find("differs between the window's halves") != std::string::npos;
  EXPECT_TRUE(halves) << (f.warnings.empty() ? "no warning" : f.warnings[0]);
}

}  // namespace
