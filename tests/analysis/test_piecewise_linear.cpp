#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "posicast/analysis/check.hpp"
#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/rt/status.hpp"

using namespace posicast;

TEST(PiecewiseLinear, EvaluatesValuesAndLeftLimits) {
  const PiecewiseLinear x({{1.0, 0.0}, {2.0, 2.0}, {2.0, 5.0}, {4.0, 1.0}});
  EXPECT_EQ(x(0.5), 0.0);  // 0 before the first knot (eq. 5)
  EXPECT_EQ(x(1.5), 1.0);
  EXPECT_EQ(x.left(2.0), 2.0);  // jump at t = 2
  EXPECT_EQ(x(2.0), 5.0);       // right-continuous
  EXPECT_EQ(x(3.0), 3.0);
  EXPECT_EQ(x(10.0), 1.0);  // holds the last value (eq. 6)
  EXPECT_EQ(x.settle_time(), 4.0);
  EXPECT_EQ(x.final_value(), 1.0);
  EXPECT_EQ(PiecewiseLinear::step(2.0, 0.5).left(0.5), 0.0);
}

TEST(PiecewiseLinear, FromSamplesHoldAndLinear) {
  const double t[] = {0.0, 1.0, 2.0};
  const double u[] = {1.0, 3.0, 3.0};
  const auto hold = PiecewiseLinear::from_samples(t, u, Interp::hold);
  EXPECT_EQ(hold(0.5), 1.0);
  EXPECT_EQ(hold(1.0), 3.0);
  EXPECT_EQ(hold.settle_time(), 1.0);
  const auto lin = PiecewiseLinear::from_samples(t, u, Interp::linear);
  EXPECT_EQ(lin(0.0), 1.0);
  EXPECT_EQ(lin.left(0.0), 0.0);  // the command jumps from rest to the first sample
  EXPECT_EQ(lin(0.5), 2.0);
  EXPECT_EQ(lin.settle_time(), 1.0);
  const double bad_t[] = {0.0, 0.0, 1.0};
  EXPECT_THROW(PiecewiseLinear::from_samples(bad_t, u, Interp::hold), Error);
  const double nan_u[] = {0.0, std::nan(""), 1.0};
  EXPECT_THROW(PiecewiseLinear::from_samples(t, nan_u, Interp::linear), Error);
}

TEST(PiecewiseLinear, ValidatesKnots) {
  EXPECT_THROW(PiecewiseLinear({{1.0, 0.0}, {0.5, 1.0}}), Error);
  EXPECT_THROW(PiecewiseLinear({{1.0, 0.0}, {1.0, 1.0}, {1.0, 2.0}}), Error);
  EXPECT_THROW(PiecewiseLinear({{1.0, std::numeric_limits<double>::infinity()}}), Error);
}

TEST(PiecewiseLinear, TidyDropsOnlyRedundantKnots) {
  const auto x = tidy(
      {{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}, {1.0, 2.0}, {1.0, 2.0}, {2.0, 2.0}, {3.0, 2.0}, {4.0, 1.0}, {5.0, 1.0}});
  ASSERT_EQ(x.knots().size(), 3u);
  EXPECT_EQ(x(1.0), 2.0);
  EXPECT_EQ(x(2.5), 2.0);
  EXPECT_EQ(x(3.5), 1.5);
  EXPECT_EQ(x.settle_time(), 4.0);
  const auto ramp = tidy({{0.0, 0.0}, {1.0, 1.0}});  // a ramp from rest keeps its start
  EXPECT_EQ(ramp.knots().size(), 2u);
  EXPECT_TRUE(tidy({{0.0, 0.0}, {1.0, 0.0}}).empty());
}

TEST(CheckIncreasing, NamesTheFirstTimeThatDoesNotIncrease) {
  const double ok[] = {0.0, 0.5, 1.0};
  EXPECT_EQ(check::increasing(ok), "");
  EXPECT_EQ(check::increasing(std::span<const double>()), "");
  const double flat[] = {0.0, 0.25, 0.25, 0.1};  // index 2 equals index 1; index 3 goes back, but 2 is first
  EXPECT_EQ(check::increasing(flat),
            "at index 2: t=0.25 is not after the previous sample's t=0.25 (t must strictly increase)");
  const double back[] = {1.0, 0.5};
  EXPECT_EQ(check::increasing(back),
            "at index 1: t=0.5 is not after the previous sample's t=1 (t must strictly increase)");
  const double nan_t[] = {0.0, std::nan(""), 1.0};  // NaN is not after anything
  EXPECT_NE(check::increasing(nan_t).find("at index 1: "), std::string::npos);
}
