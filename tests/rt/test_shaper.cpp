#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/status.hpp"
#include "support.hpp"

using namespace posicast;
constexpr double pi = std::numbers::pi;

TEST(ZvShaper, MatchesEquations1To4) {
  for (double zeta : {0.0, 0.01, 0.2, 0.5, 0.9}) {
    const Mode m(3.0, zeta);
    const Shaper s = zv_shaper(m);
    ASSERT_EQ(s.impulses().size(), 2u);
    const double e = std::exp(pi * zeta / std::sqrt(1.0 - zeta * zeta));
    EXPECT_NEAR(s.impulses()[0].a, e / (1.0 + e), 1e-15);                              // eq. (2)
    EXPECT_NEAR(s.impulses()[1].a, 1.0 / (1.0 + e), 1e-15);                            // eq. (3)
    EXPECT_NEAR(s.impulses()[1].t, pi / (3.0 * std::sqrt(1.0 - zeta * zeta)), 1e-15);  // eq. (4)
    EXPECT_NEAR(s.gain(), 1.0, 1e-15);
    EXPECT_EQ(s.type(), ShaperType::zv);
  }
}

TEST(ZvShaper, LeavesNoResidualVibrationAtItsMode) {
  for (int i = 0; i < 1000; ++i) {
    const Mode m = test::random_mode();
    EXPECT_LE(residual_vibration(zv_shaper(m), m), 1e-12);
  }
}

TEST(ZvShaper, ResidualOffDesignMatchesUndampedFormula) {
  // Undamped ZV at frequency w designed for wn: V = |cos(pi w / (2 wn))|.
  const Mode design(2.0);
  for (double ratio : {0.5, 0.8, 1.2, 1.5, 2.0}) {
    const Mode actual(2.0 * ratio);
    EXPECT_NEAR(residual_vibration(zv_shaper(design), actual), std::abs(std::cos(pi * ratio / 2.0)), 1e-14);
  }
}

TEST(Shaper, ConvolutionOfTwoZvIsZvd) {
  const Mode m(5.0, 0.1);
  const Shaper zv = zv_shaper(m);
  const Shaper zvd = convolve(zv, zv);
  ASSERT_EQ(zvd.impulses().size(), 3u);  // equal middle times are merged
  const double a1 = zv.impulses()[0].a;
  const double a2 = zv.impulses()[1].a;
  EXPECT_NEAR(zvd.impulses()[0].a, a1 * a1, 1e-15);
  EXPECT_NEAR(zvd.impulses()[1].a, 2 * a1 * a2, 1e-15);
  EXPECT_NEAR(zvd.impulses()[2].a, a2 * a2, 1e-15);
  EXPECT_LE(residual_vibration(zvd, m), 1e-12);
  // ZVD is more robust: at 10% frequency error it leaves the square of ZV's residual.
  const Mode off(5.5, 0.1);
  EXPECT_NEAR(residual_vibration(zvd, off), std::pow(residual_vibration(zv, off), 2), 1e-12);
}

TEST(Shaper, ValidatesImpulses) {
  EXPECT_THROW(Shaper(std::vector<Impulse>{}), Error);
  EXPECT_THROW(Shaper({{-0.1, 1.0}}), Error);
  EXPECT_THROW(Shaper({{0.0, std::nan("")}}), Error);
  EXPECT_FALSE(parse_shaper_type("bogus").has_value());
  EXPECT_EQ(parse_shaper_type("zv"), ShaperType::zv);
  EXPECT_EQ(shaper_type_name(ShaperType::zv), "zv");
  EXPECT_EQ(designed_shaper(*parse_shaper_type("none"), Mode(1.0)).impulses().size(), 1u);
  const Shaper s({{0.5, 0.25}, {0.0, 0.5}, {0.5, 0.25}});
  ASSERT_EQ(s.impulses().size(), 2u);
  EXPECT_EQ(s.impulses()[0].t, 0.0);
  EXPECT_EQ(s.impulses()[1].a, 0.5);
}

TEST(Shaper, GridPlacementResidualsMatchTheirClosedForms) {
  // Undamped ZV, wn = 1: t2 = pi. With dt = 0.3, t2 = 10.4719... samples: off the grid.
  const Mode m(1.0);
  const Shaper zv = zv_shaper(m);
  const double dt = 0.3;
  const double k = pi / dt;
  const double f = k - std::floor(k);
  // nearest: the second impulse moves by delta; V = A2 |e^{i delta} - 1| = 2 A2 |sin(delta/2)|.
  const double delta = std::round(k) * dt - pi;
  EXPECT_NEAR(residual_vibration(zv.on_grid(dt, GridPlacement::nearest).value(), m), std::abs(std::sin(delta / 2.0)),
              1e-13);
  // split: A2 |(1-f) e^{-i f x} + f e^{i (1-f) x} - 1| with x = dt (relative to t2).
  const std::complex<double> i{0.0, 1.0};
  const double x = dt;
  const double split = 0.5 * std::abs((1 - f) * std::exp(-i * f * x) + f * std::exp(i * (1 - f) * x) - 1.0);
  EXPECT_NEAR(residual_vibration(zv.on_grid(dt, GridPlacement::split).value(), m), split, 1e-13);
  EXPECT_LE(split, x * x / 16.0 * 1.01);  // O((wn dt)^2): f (1-f) x^2 / 2 times A2
  const Shaper g = zv.on_grid(dt, GridPlacement::split).value();
  double mean = 0.0;
  for (const auto& p : g.impulses()) mean += p.a * p.t;
  EXPECT_NEAR(mean, 0.5 * pi, 1e-13);  // the split keeps each impulse's mean time
}

TEST(Shape, ZvShapedStepIsTheStaircaseOfFig1) {
  const Mode m(2.0, 0.05);
  const Shaper zv = zv_shaper(m);
  const double t2 = zv.duration();
  const double a1 = zv.impulses()[0].a;
  const PiecewiseLinear y = shape(PiecewiseLinear::step(3.0), zv);
  ASSERT_EQ(y.knots().size(), 3u);
  EXPECT_EQ(y(-1e-9), 0.0);
  EXPECT_DOUBLE_EQ(y(0.0), 3.0 * a1);
  EXPECT_DOUBLE_EQ(y.left(t2), 3.0 * a1);
  EXPECT_DOUBLE_EQ(y(t2), 3.0);
  EXPECT_DOUBLE_EQ(y.settle_time(), t2);
}

TEST(Shape, KeepsJumpsWhateverTheRounding) {
  // 0.1 + 0.3 - 0.3 != 0.1 in floating point: the jump at 0.1 must survive the shift.
  const PiecewiseLinear x({{0.1, 0.0}, {0.1, 1.0}, {0.7, 1.0}, {0.9, 0.0}});
  const Shaper s({{0.0, 0.5}, {0.3, 0.5}});
  const PiecewiseLinear y = shape(x, s);
  EXPECT_DOUBLE_EQ(y(0.1), 0.5);
  EXPECT_DOUBLE_EQ(y(0.4), 1.0);
  EXPECT_DOUBLE_EQ(y.left(0.4), 0.5);
  EXPECT_NEAR(y(0.8), 0.5 * 0.5 + 0.5, 1e-15);
  for (int i = 0; i < 200; ++i) {  // y(t) = sum a_i x(t - t_i) at random times
    const PiecewiseLinear c = test::random_command();
    const PiecewiseLinear ys = shape(c, s);
    const double t = test::uniform(-0.5, 8.0);
    EXPECT_NEAR(ys(t), 0.5 * c(t) + 0.5 * c(t - 0.3), 1e-12);
  }
}
