#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "posicast/rt/mode.hpp"
#include "posicast/rt/status.hpp"

using posicast::Error;
using posicast::Mode;

TEST(Mode, DerivedQuantities) {
  const Mode m(4.0, 0.6);
  EXPECT_DOUBLE_EQ(m.wd(), 4.0 * 0.8);
  EXPECT_DOUBLE_EQ(m.sigma(), 2.4);
  EXPECT_DOUBLE_EQ(m.period(), 2.0 * std::numbers::pi / 4.0);
  EXPECT_DOUBLE_EQ(m.damped_period(), 2.0 * std::numbers::pi / 3.2);
  EXPECT_DOUBLE_EQ(m.lambda().real(), 2.4);
  EXPECT_DOUBLE_EQ(m.lambda().imag(), 3.2);
  const Mode h = Mode::from_hz(0.5);
  EXPECT_DOUBLE_EQ(h.wn(), std::numbers::pi);
  EXPECT_DOUBLE_EQ(h.freq_hz(), 0.5);
}

TEST(Mode, RejectsInvalidValuesWithNamedMessage) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double wn : {0.0, -1.0, nan, inf}) EXPECT_THROW(Mode(wn, 0.0), Error) << wn;
  for (double z : {1.0, -0.01, 1.5, nan, inf}) EXPECT_THROW(Mode(1.0, z), Error) << z;
  EXPECT_THROW(Mode::from_hz(0.0), Error);
  try {
    Mode(1.0, 1.0);
    FAIL();
  } catch (const Error& e) { EXPECT_STREQ(e.what(), "zeta must be in [0, 1), got 1"); }
  EXPECT_NO_THROW(Mode(1e-3, 0.999));
}
