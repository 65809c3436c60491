// fit_modes and the windows (identify/mode_fit.hpp, identify/window.hpp) on synthetic free decays
// with known parameters (closed form, tests/identify/synthetic.hpp): exact without noise, within a
// few stated sigmas with noise, the sigmas honest over many logs, and every refusal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "posicast/identify/mode_fit.hpp"
#include "posicast/identify/window.hpp"
#include "posicast/rt/status.hpp"
#include "synthetic.hpp"

using namespace posicast;
using namespace identify_test;

namespace {

TEST(ModeFit, ExactWithoutNoiseFromNoHint) {
  // Offset and drift too: the fit must take them out, whatever the frequency and sampling.
  for (const auto& [freq, zeta, fs] : {std::tuple{0.05, 0.0, 30.0}, std::tuple{0.3, 0.02, 30.0},
                                       std::tuple{2.0, 0.3, 100.0}, std::tuple{50.0, 0.01, 200.0}}) {
    SCOPED_TRACE(testing::Message() << "f " << freq << " zeta " << zeta << " fs " << fs);
    const std::size_t n = std::clamp<std::size_t>(static_cast<std::size_t>(fs * 10.0 / freq), 400, 6000);
    const DecayLog log = decay_log({{freq, zeta, 0.5, 1.1}}, fs, n, 0.0, 1, 0.2, -0.01 * freq, 3.0);
    const ModeFit f = fit_modes(log.t, log.y);
    ASSERT_EQ(f.modes.size(), 1u);
    EXPECT_NEAR(f.modes[0].freq / freq, 1.0, 1e-9);
    EXPECT_NEAR(f.modes[0].zeta, zeta, 1e-9);
    EXPECT_NEAR(f.modes[0].amplitude, 0.5, 1e-8);
    EXPECT_NEAR(f.offset, 0.2, 1e-8);
    EXPECT_NEAR(f.drift, -0.01 * freq, 1e-8);
    EXPECT_EQ(f.samples, n);
    EXPECT_EQ(f.from, 3.0);
  }
}

// Noisy logs of random modes: f log-uniform in [0.05, 50] Hz (below fs / 3), zeta in [0, 0.3],
// fs in [30, 200] Hz, noise 0.5% to 10% of the amplitude, drift and offset; 10 to 40 periods (down
// to 6, and a lower fs, where that would take more than 4000 samples), at least 300 samples.
struct Case {
  Decay mode;
  DecayLog log;
};
Case random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double fs = 30.0 + 170.0 * u(rng);
  const double f_max = std::min(50.0, fs / 3.0);
  Case c;
  c.mode.freq = 0.05 * std::pow(f_max / 0.05, u(rng));
  c.mode.zeta = 0.3 * u(rng);
  c.mode.amplitude = 1.0;
  c.mode.phase = 6.28 * u(rng);
  double periods = 10.0 + 30.0 * u(rng);
  periods = std::max(6.0, std::min(periods, 4000.0 * c.mode.freq / fs));
  fs = std::max(30.0, std::min(fs, 4000.0 * c.mode.freq / periods));
  const auto n = std::max<std::size_t>(static_cast<std::size_t>(periods * fs / c.mode.freq), 300);
  const double noise = 0.005 * std::pow(20.0, u(rng));
  const double duration = static_cast<double>(n) / fs;
  c.log = decay_log({c.mode}, fs, n, noise, rng(), u(rng) - 0.5, (u(rng) - 0.5) / duration, 10.0 * u(rng));
  return c;
}

TEST(ModeFit, NoisyEstimatesWithinFiveSigma) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 40; ++i) {
    const Case c = random_case(rng);
    SCOPED_TRACE(testing::Message() << "case " << i << ": f " << c.mode.freq << " zeta " << c.mode.zeta);
    const ModeFit f = fit_modes(c.log.t, c.log.y);
    // 5 sigma: a false alarm once in 1.7 million checks if the sigmas are right (tested below).
    EXPECT_LE(std::abs(f.modes[0].freq - c.mode.freq), 5.0 * f.modes[0].freq_sigma);
    EXPECT_LE(std::abs(f.modes[0].zeta - c.mode.zeta), 5.0 * f.modes[0].zeta_sigma);
    EXPECT_LE(std::abs(f.modes[0].amplitude - 1.0), 5.0 * f.modes[0].amplitude_sigma);
    EXPECT_LT(f.modes[0].freq_sigma, 0.02 * c.mode.freq);  // and informative: these are good logs
  }
}

TEST(ModeFit, UncertaintiesAreHonest) {
  // 400 logs: the truth within 2 stated sigmas in 95.45% of them if the sigmas are right. Binomial
  // sd 1.04%: [0.92, 0.98] is 3.3 sd below and 2.4 above. Halved sigmas would cover ~68%, doubled
  // ~99.99%: both fail.
  std::mt19937_64 rng(2024);
  const int runs = 400;
  int freq_in = 0, zeta_in = 0, warned = 0;
  for (int i = 0; i < runs; ++i) {
    const Case c = random_case(rng);
    const ModeFit f = fit_modes(c.log.t, c.log.y);
    warned += !f.warnings.empty();
    freq_in += std::abs(f.modes[0].freq - c.mode.freq) <= 2.0 * f.modes[0].freq_sigma;
    zeta_in += std::abs(f.modes[0].zeta - c.mode.zeta) <= 2.0 * f.modes[0].zeta_sigma;
  }
  const double freq_coverage = freq_in / double(runs), zeta_coverage = zeta_in / double(runs);
  RecordProperty("freq_coverage", std::to_string(freq_coverage));
  RecordProperty("zeta_coverage", std::to_string(zeta_coverage));
  std::printf("2-sigma coverage over %d logs: freq %.4f, zeta %.4f\n", runs, freq_coverage, zeta_coverage);
  EXPECT_GE(freq_coverage, 0.92);
  EXPECT_LE(freq_coverage, 0.98);
  EXPECT_GE(zeta_coverage, 0.92);
  EXPECT_LE(zeta_coverage, 0.98);
  EXPECT_LE(warned, 8);  // the data fit the model: the checks' false alarms stay rare (2%)
}

TEST(ModeFit, TwoModesOfADoublePendulum) {
  // Hook 0.3 Hz and payload 0.8 Hz: sorted by frequency, each within 5 sigma; and over 150 logs the
  // 2-sigma coverage of all four rates is near 95% (100 logs, 400 rates, not independent: bounds
  // wider than for one mode).
  std::mt19937_64 rng(11);
  const int runs = 100;
  int inside = 0;
  for (int i = 0; i < runs; ++i) {
    const std::vector<Decay> modes{{0.8, 0.03, 0.3, 2.0}, {0.3, 0.01, 1.0, 0.5}};
    const DecayLog log = decay_log(modes, 50.0, 2000, 0.02, rng(), 0.1, 0.002);
    const ModeFit f = fit_modes(log.t, log.y, 2);
    ASSERT_EQ(f.modes.size(), 2u);
    const Decay* truth[2] = {&modes[1], &modes[0]};
    for (int k = 0; k < 2; ++k) {
      const ModeEstimate& m = f.modes[static_cast<std::size_t>(k)];
      EXPECT_LE(std::abs(m.freq - truth[k]->freq), 5.0 * m.freq_sigma) << i;
      EXPECT_LE(std::abs(m.zeta - truth[k]->zeta), 5.0 * m.zeta_sigma) << i;
      EXPECT_LE(std::abs(m.amplitude - truth[k]->amplitude), 5.0 * m.amplitude_sigma) << i;
      inside += std::abs(m.freq - truth[k]->freq) <= 2.0 * m.freq_sigma;
      inside += std::abs(m.zeta - truth[k]->zeta) <= 2.0 * m.zeta_sigma;
    }
  }
  const double coverage = inside / (4.0 * runs);
  std::printf("two modes: 2-sigma coverage of the 4 rates over %d logs: %.4f\n", runs, coverage);
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.985);
}

TEST(ModeFit, RefusesWhatIsNotAFreeDecay) {
  const DecayLog good = decay_log({{1.0, 0.02}}, 100.0, 2000, 0.01, 3);
  expect_error([&] { fit_modes(std::span(good.t).first(10), std::span(good.y).first(10)); }, "too short: 10 samples");
  const DecayLog line = decay_log({}, 100.0, 2000, 0.0, 3, 1.0, 0.5);
  expect_error([&] { fit_modes(line.t, line.y); }, "no oscillation");
  const DecayLog noise = decay_log({}, 100.0, 2000, 0.01, 3, 1.0, 0.5);
  expect_error([&] { fit_modes(noise.t, noise.y); }, "no significant oscillation");
  const DecayLog buried = decay_log({{1.0, 0.05, 0.002}}, 100.0, 2000, 0.05, 3);
  expect_error([&] { fit_modes(buried.t, buried.y); }, "too noisy");
  const DecayLog growth = decay_log({{1.0, -0.02, 0.1}}, 100.0, 2000, 0.01, 3);
  expect_error([&] { fit_modes(growth.t, growth.y); }, "growth instead of decay");
  expect_error([&] { fit_modes(good.t, good.y, 4); }, "--modes: 1 to 3 modes, not 4");
  std::vector<double> y = good.y;
  y[5] = NAN;
  expect_error([&] { fit_modes(good.t, y); }, "finite");
}

TEST(ModeFit, ZeroDampingIsNotRefusedAsGrowth) {
  // With zeta = 0 the estimate is below 0 about half the time: within its noise, not growth.
  int negative = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const DecayLog log = decay_log({{0.5, 0.0}}, 30.0, 1200, 0.05, seed);
    const ModeFit f = fit_modes(log.t, log.y);
    negative += f.modes[0].zeta < 0.0;
    EXPECT_LE(std::abs(f.modes[0].zeta), 4.0 * f.modes[0].zeta_sigma);
  }
  EXPECT_GT(negative, 2);
}

TEST(Window, BetweenAndFreeDecay) {
  const std::vector<double> t{0, 1, 2, 3, 4, 5}, cmd{0, 1, 1, 0, 0, 0};
  const SampleRange r = samples_between(t, 1.5, 4.0);
  EXPECT_EQ(r.begin, 2u);
  EXPECT_EQ(r.end, 5u);
  expect_error([&] { samples_between(t, 4.0, 4.0); }, "--from 4 is not below --to 4");
  EXPECT_EQ(free_decay_start(t, cmd, 0.5), 3.5);                          // last change at t = 3
  EXPECT_EQ(free_decay_start(t, std::vector<double>(6, 2.0), 0.5), 0.0);  // never changes
  expect_error([&] { free_decay_start(t, cmd, 3.0); }, "no free decay is left");
}

}  // namespace
