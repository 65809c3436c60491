// The sensitivity curve V(r) and the insensitivity band against closed forms written here:
// ZV |cos(pi r/2)|, ZV-D^n |cos(pi r/2)|^(n+1) undamped, the damped ZV of eqs. (1)-(4), and an
// undamped EI whose hump touches Vtol at r = 1.
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/sensitivity.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/status.hpp"
#include "support.hpp"

using namespace posicast;
constexpr double pi = std::numbers::pi;

namespace {
// The damped ZV of eqs. (1)-(4) for (wn, zeta), evaluated at r wn with zeta held:
// V(r) = |A1 e^{-sigma_r t2} + A2 e^{i wd_r t2}|, sigma_r t2 = r pi zeta/sqrt(1-zeta^2), wd_r t2 = r pi.
double zv_damped(double r, double zeta) {
  const double q = pi * zeta / std::sqrt(1.0 - zeta * zeta);
  const double K = std::exp(q);
  const double A1 = K / (1.0 + K), A2 = 1.0 / (1.0 + K);
  return std::abs(A1 * std::exp(-r * q) + A2 * std::polar(1.0, r * pi));
}

// The crossing of a continuous f through 0 in [a, b] by bisection (f(a), f(b) of opposite signs).
template <class F>
double root(F f, double a, double b) {
  const bool fa = f(a) < 0.0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) < 0.0) == fa ? a : b) = m;
  }
  return 0.5 * (a + b);
}

// Undamped EI (Singhose): (1+V)/4, (1-V)/2, (1+V)/4 at 0, T/2, T. V(r) = |(1-V)/2 + (1+V)/2 cos(pi r)|,
// = Vtol at r = 1 (the hump's top); the band's edges are where it reaches +Vtol.
Shaper ei_undamped(const Mode& m, double v) {
  const double T = 2.0 * pi / m.wn();
  return Shaper({{0.0, (1 + v) / 4}, {T / 2, (1 - v) / 2}, {T, (1 + v) / 4}});
}
}  // namespace

TEST(Sensitivity, ZvUndampedIsAbsCos) {
  for (double wn : {0.3, 1.0, 2 * pi * 0.25, 40.0}) {
    const Mode m(wn);
    const Shaper s = zv_shaper(m);
    const SensitivityCurve c = sensitivity_curve(s, m, 0.5, 1.5, 201);
    ASSERT_EQ(c.ratio.size(), 201u);
    EXPECT_EQ(c.ratio.front(), 0.5);
    EXPECT_EQ(c.ratio.back(), 1.5);
    for (std::size_t i = 0; i < c.ratio.size(); ++i) {
      EXPECT_NEAR(c.ratio[i], 0.5 + 0.005 * static_cast<double>(i), 1e-15);
      EXPECT_NEAR(c.vibration[i], std::abs(std::cos(pi * c.ratio[i] / 2)), 1e-14) << c.ratio[i];
    }
    for (double r : {0.01, 0.3, 1.0, 2.0, 2.7, 3.0, 5.5})
      EXPECT_NEAR(vibration_at_ratio(s, m, r), std::abs(std::cos(pi * r / 2)), 1e-14) << r;
  }
}

TEST(Sensitivity, ZvdAndZvddUndampedArePowersOfCos) {
  const Mode m(2.0);
  const Shaper zvd = designed_shaper(ShaperType::zvd, m), zvdd = designed_shaper(ShaperType::zvdd, m);
  const SensitivityCurve a = sensitivity_curve(zvd, m, 0.2, 2.4, 101);
  const SensitivityCurve b = sensitivity_curve(zvdd, m, 0.2, 2.4, 101);
  for (std::size_t i = 0; i < a.ratio.size(); ++i) {
    const double c = std::cos(pi * a.ratio[i] / 2);
    EXPECT_NEAR(a.vibration[i], c * c, 1e-14) << a.ratio[i];
    EXPECT_NEAR(b.vibration[i], std::abs(c * c * c), 1e-14) << b.ratio[i];
  }
}

TEST(Sensitivity, ZvBandIsTheClosedForm) {
  const Mode m = Mode::from_hz(0.25);
  for (double v : {0.05, 0.01, 0.2, 0.5}) {
    const auto band = insensitivity(zv_shaper(m), m, v);
    ASSERT_TRUE(band);
    const double low = (2 / pi) * std::acos(v);
    EXPECT_EQ(band->vtol, v);
    EXPECT_NEAR(band->low, low, 1e-10) << v;
    EXPECT_NEAR(band->high, 2.0 - low, 1e-10) << v;
    EXPECT_NEAR(band->width(), 2.0 - 2.0 * low, 2e-10) << v;
  }
  // ZVD: cos^2(pi r / 2) = v; ZVDD: |cos|^3 = v.
  for (double v : {0.05, 0.1}) {
    const auto zvd = insensitivity(designed_shaper(ShaperType::zvd, m), m, v);
    const auto zvdd = insensitivity(designed_shaper(ShaperType::zvdd, m), m, v);
    ASSERT_TRUE(zvd && zvdd);
    EXPECT_NEAR(zvd->low, (2 / pi) * std::acos(std::sqrt(v)), 1e-10);
    EXPECT_NEAR(zvd->high, 2.0 - (2 / pi) * std::acos(std::sqrt(v)), 1e-10);
    EXPECT_NEAR(zvdd->low, (2 / pi) * std::acos(std::cbrt(v)), 1e-10);
    EXPECT_NEAR(zvdd->high, 2.0 - (2 / pi) * std::acos(std::cbrt(v)), 1e-10);
  }
}

TEST(Sensitivity, DampedZvAgainstItsFormula) {
  for (double zeta : {0.02, 0.1, 0.3, 0.6}) {
    const Mode m(3.0, zeta);
    const Shaper s = zv_shaper(m);
    const SensitivityCurve c = sensitivity_curve(s, m, 0.3, 2.5, 151);
    for (std::size_t i = 0; i < c.ratio.size(); ++i)
      EXPECT_NEAR(c.vibration[i], zv_damped(c.ratio[i], zeta), 1e-13) << zeta << " " << c.ratio[i];
    EXPECT_LT(vibration_at_ratio(s, m, 1.0), 1e-15);  // the design point
    const double v = 0.05;
    const auto band = insensitivity(s, m, v);
    ASSERT_TRUE(band);
    const auto f = [&](double r) { return zv_damped(r, zeta) - v; };
    EXPECT_NEAR(band->low, root(f, 0.5, 1.0), 1e-10) << zeta;
    EXPECT_NEAR(band->high, root(f, 1.0, 1.5), 1e-10) << zeta;
    EXPECT_GT(band->high - 1.0, 1.0 - band->low);  // damping held: the band leans to high r
  }
}

TEST(Sensitivity, ATouchingHumpAtRatioOneIsInsideTheBand) {
  const Mode m(1.7);
  for (double v : {0.05, 0.1}) {
    const Shaper s = ei_undamped(m, v);
    EXPECT_NEAR(vibration_at_ratio(s, m, 1.0), v, 1e-15);
    const auto band = insensitivity(s, m, v);
    ASSERT_TRUE(band);
    const double low = std::acos((3 * v - 1) / (1 + v)) / pi;
    EXPECT_NEAR(band->low, low, 1e-10) << v;
    EXPECT_NEAR(band->high, 2.0 - low, 1e-10) << v;
    // A hair below the hump's height, r = 1 is outside: no band.
    EXPECT_FALSE(insensitivity(s, m, v * (1 - 1e-6)));
  }
}

TEST(Sensitivity, AShaperForAnotherModeHasNoBand) {
  const Mode m(1.0);
  const Shaper s = zv_shaper(Mode(1.2));  // V(1) = |cos(pi/2.4)| = 0.259
  EXPECT_NEAR(vibration_at_ratio(s, m, 1.0), std::abs(std::cos(pi / 2.4)), 1e-14);
  EXPECT_FALSE(insensitivity(s, m, 0.05));
  const auto wide = insensitivity(s, m, 0.3);  // but inside at vtol 0.3: |cos(pi r/2.4)| <= 0.3
  ASSERT_TRUE(wide);
  EXPECT_NEAR(wide->low, 1.2 * (2 / pi) * std::acos(0.3), 1e-10);
  EXPECT_NEAR(wide->high, 1.2 * (2 - (2 / pi) * std::acos(0.3)), 1e-10);
  EXPECT_FALSE(insensitivity(Shaper(), m, 0.5));  // no shaper: V = 1 everywhere
}

TEST(Sensitivity, RandomCustomShapersAgainstTheDirectSum) {
  for (int trial = 0; trial < 200; ++trial) {
    const Mode m = test::random_mode(0.5);
    std::vector<Impulse> imp;
    double t = 0.0;
    for (int i = 0; i < 4; ++i) {
      imp.push_back({t, test::uniform(0.1, 1.0)});
      t += test::uniform(0.1, 2.0);
    }
    const Shaper s(imp);
    const double r = test::uniform(0.1, 3.0);
    const Mode at(r * m.wn(), m.zeta());
    std::complex<double> sum = 0.0;
    double gain = 0.0;
    for (const Impulse& p : s.impulses()) {
      sum += p.a * std::exp(std::complex<double>(at.sigma(), at.wd()) * (p.t - s.duration())) *
             std::polar(1.0, at.wd() * s.duration());
      gain += p.a;
    }
    EXPECT_NEAR(vibration_at_ratio(s, m, r), std::abs(sum) / gain, 1e-13);
  }
}

TEST(Sensitivity, BadArgumentsThrow) {
  const Mode m(1.0);
  const Shaper s = zv_shaper(m);
  EXPECT_THROW(sensitivity_curve(s, m, 1.5, 0.5, 10), Error);
  EXPECT_THROW(sensitivity_curve(s, m, 1.0, 1.0, 10), Error);
  EXPECT_THROW(sensitivity_curve(s, m, 0.0, 1.0, 10), Error);
  EXPECT_THROW(sensitivity_curve(s, m, -1.0, 1.0, 10), Error);
  EXPECT_THROW(sensitivity_curve(s, m, 0.5, NAN, 10), Error);
  EXPECT_THROW(sensitivity_curve(s, m, 0.5, 1.5, 1), Error);
  EXPECT_THROW(sensitivity_curve(s, m, 0.5, 1.5, 0), Error);
  EXPECT_THROW(sensitivity_curve(s, Mode(1e8), 0.5, 20.0, 10), Error);  // 2e9 rad/s
  EXPECT_EQ(sensitivity_curve(s, m, 0.5, 1.5, 2).ratio, (std::vector<double>{0.5, 1.5}));
  for (double v : {0.0, 1.0, -0.1, 1.5, double(NAN)}) EXPECT_THROW(insensitivity(s, m, v), Error) << v;
  EXPECT_THROW(vibration_at_ratio(s, m, 0.0), Error);
}
