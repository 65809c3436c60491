// Resonance tests (identify/resonance.hpp, identify/welch.hpp), their test signal
// (analysis/excitation.hpp), Klipper's smoothing and max_accel (analysis/smoothing.hpp) and the
// virtual test (sim/resonance_test.hpp): against independent computations, with stated tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "posicast/analysis/excitation.hpp"
#include "posicast/analysis/smoothing.hpp"
#include "posicast/identify/resonance.hpp"
#include "posicast/identify/welch.hpp"
#include "posicast/rt/shaper_families.hpp"
#include "posicast/rt/status.hpp"
#include "posicast/sim/resonance_test.hpp"

using namespace posicast;

namespace {

constexpr double fs = 3200.0;

// A virtual sweep's spectrum (x channel) and its log's samples.
WelchSpectrum sweep_spectrum(const SweepTest& sweep, const std::vector<AxisMode>& modes, double noise,
                             std::uint64_t seed) {
  WelchAccumulator acc(1);
  simulate_resonance_test(sweep_segments(sweep), 1.0 / fs, modes, noise, seed,
                          [&](double t, double, double y) { acc.add(t, std::span(&y, 1)); });
  return acc.spectrum();
}

TEST(Smoothing, KlipperDefinitionsByHand) {
  // ZV at 50 Hz, zeta 0: impulses 1/2 at 0 and 0.01 s; ts = 0.005; offset_90 = sqrt2 * 1/2 (5 + 2500*0.005) 0.005,
  // offset_180 = 2500 * 0.005^2 (both impulses) = 0.0625.
  const std::vector<Impulse> zv{{0.0, 0.5}, {0.01, 0.5}};
  const double o90 = std::numbers::sqrt2 * 0.5 * (5.0 + 2500.0 * 0.005) * 0.005;
  EXPECT_NEAR(shaper_smoothing(zv), std::max(o90, 0.0625), 1e-15);
  // max_accel against a bisection on the definition (Klipper's way), to 1e-6 mm/s^2.
  for (ShaperType type : {ShaperType::zv, ShaperType::mzv, ShaperType::ei, ShaperType::three_hump_ei}) {
    const Shaper s = design_shaper(type, Mode::from_hz(40.0, 0.1)).value();
    double lo = 1e-9, hi = 1e9;
    while (hi - lo > 1e-7) {
      const double mid = 0.5 * (lo + hi);
      (shaper_smoothing(s.impulses(), mid) <= 0.12 ? lo : hi) = mid;
    }
    EXPECT_NEAR(shaper_max_accel(s.impulses()), lo, 1e-6) << shaper_type_name(type);
  }
  EXPECT_EQ(shaper_max_accel(zv, 1e6), 0.0);  // scv alone smooths past the target
  EXPECT_THROW(shaper_smoothing({}), ArgumentError);
}

TEST(Smoothing, AttenuationIsResidualVibrationForZeroDamping) {
  const Shaper s = design_shaper(ShaperType::ei, Mode::from_hz(50.0, 0.0)).value();
  for (double f : {20.0, 45.0, 50.0, 80.0})
    EXPECT_NEAR(shaper_attenuation(s.impulses(), f, 0.0), residual_vibration(s, Mode::from_hz(f, 0.0)), 1e-12);
}

TEST(Excitation, KlipperSweepSequence) {
  const SweepTest sweep{5.0, 6.0, 1.0, 60.0};
  const auto seg = sweep_segments(sweep);
  ASSERT_GE(seg.size(), 4u);
  EXPECT_NEAR(seg[0].t_end, 0.05, 1e-15);  // quarter period at 5 Hz
  EXPECT_EQ(seg[0].accel, 300.0);
  EXPECT_EQ(seg[1].accel, -300.0);
  EXPECT_NEAR(seg[2].freq, 5.1, 1e-12);  // + rate / (2 f)
  EXPECT_LT(seg[2].accel, 0.0);
  // The velocity of the sampled profile returns to 0 after each half period, peaking at A/(4 f).
  double vmax = 0.0, vend = 1.0;
  sample_profile(seg, 1e-4, [&](double t, double, double v, double) {
    vmax = std::max(vmax, v);
    if (std::abs(t - seg[1].t_end) < 5e-5) vend = v;
  });
  EXPECT_NEAR(vmax, 15.0, 1e-9 + 300.0 * 1e-4);
  EXPECT_NEAR(vend, 0.0, 300.0 * 1e-4);
  EXPECT_THROW(sweep_segments({5.0, 4.0}), ArgumentError);
}

TEST(Welch, MatchesTheDefinitionOnASine) {
  // A direct periodogram average (the definition) against the streamed accumulator.
  const std::size_t n = 1000, seg = 256;
  const double N = static_cast<double>(seg);
  std::vector<double> t(n), x(n);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(i) / 100.0;
    x[i] = std::sin(2.0 * std::numbers::pi * 12.3 * t[i]) + 0.1 * g(rng);
  }
  const WelchSpectrum s = welch(t, x, 1.0, seg);
  std::vector<double> ref(seg / 2 + 1, 0.0);
  double w2 = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < seg; ++k)
    w2 += std::pow(0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / N), 2);
  for (std::size_t start = 0; start + seg <= n; start += seg / 2, ++count) {
    double mean = 0.0;
    for (std::size_t k = 0; k < seg; ++k) mean += x[start + k] / seg;
    for (std::size_t b = 0; b <= seg / 2; ++b) {
      std::complex<double> sum = 0.0;
      for (std::size_t k = 0; k < seg; ++k)
        sum += (0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / N)) * (x[start + k] - mean) *
               std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(b * k) / N);
      ref[b] += std::norm(sum) / (100.0 * w2) * (b == 0 || b == seg / 2 ? 1.0 : 2.0);
    }
  }
  ASSERT_EQ(s.segments, count);
  for (std::size_t b = 0; b <= seg / 2; ++b)
    EXPECT_NEAR(s.psd[0][b], ref[b] / static_cast<double>(count), 1e-12 * (1.0 + ref[b]));
  EXPECT_NEAR(s.fs, 100.0, 1e-9);
}

}  // namespace

namespace {

TEST(Resonance, TwoModesOfTheIssue) {
  // Modes at 42 and 61 Hz (identify blends them): Klipper's default sweep, noise 200 mm/s^2.
  const SweepTest sweep{};
  const WelchSpectrum s = sweep_spectrum(sweep, {{42.0, 0.05, 1.0}, {61.0, 0.04, 0.5}}, 200.0, 7);
  const ResonanceFit fit = fit_resonance(s, s.psd[0], {sweep});
  ASSERT_EQ(fit.modes.size(), 2u);
  EXPECT_NEAR(fit.modes[0].freq, 42.0, 3.0 * fit.modes[0].freq_sigma + 0.05);
  EXPECT_NEAR(fit.modes[1].freq, 61.0, 3.0 * fit.modes[1].freq_sigma + 0.05);
  EXPECT_NEAR(fit.modes[0].zeta, 0.05, 3.0 * fit.modes[0].zeta_sigma + 0.002);
  EXPECT_NEAR(fit.modes[1].zeta, 0.04, 3.0 * fit.modes[1].zeta_sigma + 0.002);
  EXPECT_TRUE(fit.warnings.empty());
  ASSERT_EQ(fit.candidates.size(), 6u);
  EXPECT_LT(fit.candidates[fit.recommended].vibration, 0.05);
  EXPECT_NE(fit.candidates[fit.recommended].type, ShaperType::zvd);  // not one of Klipper's autotune families
}

// Coverage of the stated sigmas over 100 seeded sweeps of two modes (f1 in 30-50 Hz, f2 1.3-1.6 f1,
// zeta 0.03-0.12 each, g2 of either sign, 0.3-1 of g1, noise 100-500 mm/s^2, a 15-110 Hz sweep at
// 4 Hz/s): 2 sigma must cover the truth in at least 80 % of the modes fitted, the sigmas stay
// small (mean sigma_f/f under 1 %, sigma_zeta/zeta under 20 %), and a log the model cannot
// take is refused, never more than 10 of 100.
TEST(Resonance, SigmasCoverTheTruth) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int n = 0, refused = 0, fcov = 0, zcov = 0, fcov1 = 0, zcov1 = 0;
  double fw = 0.0, zw = 0.0;
  for (int log = 0; log < 100; ++log) {
    const double f1 = 30.0 + 20.0 * u(rng), f2 = f1 * (1.3 + 0.3 * u(rng));
    const double z1 = 0.03 + 0.09 * u(rng), z2 = 0.03 + 0.09 * u(rng);
    const double g2 = (u(rng) < 0.5 ? -1.0 : 1.0) * (0.3 + 0.7 * u(rng));
    const SweepTest sweep{15.0, 110.0, 4.0, 60.0};
    const WelchSpectrum s = sweep_spectrum(sweep, {{f1, z1, 1.0}, {f2, z2, g2}}, 100.0 + 400.0 * u(rng), 100 + log);
    ResonanceOptions o{sweep, 2};
    o.shapers = false;
    ResonanceFit fit;
    try {
      fit = fit_resonance(s, s.psd[0], o);
    } catch (const Error&) {
      ++refused;
      continue;
    }
    const double tf[2] = {f1, f2}, tz[2] = {z1, z2};
    for (std::size_t k = 0; k < 2; ++k) {
      const auto& m = fit.modes[k];
      ++n;
      fcov += std::abs(m.freq - tf[k]) <= 2.0 * m.freq_sigma;
      zcov += std::abs(m.zeta - tz[k]) <= 2.0 * m.zeta_sigma;
      fcov1 += std::abs(m.freq - tf[k]) <= m.freq_sigma;
      zcov1 += std::abs(m.zeta - tz[k]) <= m.zeta_sigma;
      fw += m.freq_sigma / tf[k];
      zw += m.zeta_sigma / tz[k];
    }
  }
  RecordProperty("coverage", testing::PrintToString(std::vector<double>{fcov / double(n), zcov / double(n),
                                                                        fcov1 / double(n), zcov1 / double(n)}));
  std::printf(
      "modes %d (refused logs %d): 2 sigma freq %.3f zeta %.3f; 1 sigma freq %.3f zeta %.3f; "
      "mean sigma_f/f %.2g sigma_z/z %.2g\n",
      n, refused, fcov / double(n), zcov / double(n), fcov1 / double(n), zcov1 / double(n), fw / n, zw / n);
  EXPECT_LE(refused, 10);
  EXPECT_GE(fcov, 0.8 * n);
  EXPECT_GE(zcov, 0.8 * n);
  EXPECT_LT(fw / n, 0.01);
  EXPECT_LT(zw / n, 0.2);
}

}  // namespace
