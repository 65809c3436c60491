// detail::phasor4 (rt/detail/phasor.hpp) against long double exp, cos and sin of the same
// rounded products w t and sigma t: its stated accuracy over the arguments the box search gives
// it (|w t| up to 1e5, sigma t down to -700), the large-argument and underflow lanes, and lanes
// independent of each other (the same bits in any lane).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "posicast/rt/detail/phasor.hpp"
#include "support.hpp"

using namespace posicast;
using detail::Lanes4;

namespace {
struct PhasorError {
  double absolute = 0.0, magnitude = 0.0;  // |phasor - exact|; | |phasor| / e^{sigma t} - 1 |
};
// The largest errors over the four lanes of t.
PhasorError errors_of(const Lanes4& t, double sigma, double w) {
  Lanes4 re, im;
  detail::phasor4(t, sigma, w, re, im);
  PhasorError e;
  for (int i = 0; i < 4; ++i) {
    const double theta = t[i] * w, x = t[i] * sigma;
    const long double m = std::exp(static_cast<long double>(x));
    const long double cr = m * std::cos(static_cast<long double>(theta)),
                      ci = m * std::sin(static_cast<long double>(theta));
    e.absolute =
        std::max({e.absolute, static_cast<double>(std::abs(re[i] - cr)), static_cast<double>(std::abs(im[i] - ci))});
    if (m > 1e-300L) {
      const long double r = std::hypot(static_cast<long double>(re[i]), static_cast<long double>(im[i]));
      e.magnitude = std::max(e.magnitude, static_cast<double>(std::abs(r / m - 1.0L)));
    }
  }
  return e;
}
}  // namespace

TEST(Phasor, IsWithinItsStatedAccuracyOverTheBoxSearchsArguments) {
  PhasorError worst;
  for (int n = 0; n < 250000; ++n) {
    const double span = std::pow(10.0, test::uniform(-2.0, 3.0));  // t in [-span, 0]
    Lanes4 t;
    for (int i = 0; i < 4; ++i) t[i] = -test::uniform(0.0, span);
    const double w = std::pow(10.0, test::uniform(-2.0, 2.0)), sigma = w * test::uniform(0.0, 0.9);
    const PhasorError e = errors_of(t, sigma, w);
    worst.absolute = std::max(worst.absolute, e.absolute), worst.magnitude = std::max(worst.magnitude, e.magnitude);
  }
  EXPECT_LE(worst.absolute, 2.5e-16);   // measured 2.0e-16 here, 2.3e-16 over 8e6 lanes
  EXPECT_LE(worst.magnitude, 4.0e-16);  // measured 3.0e-16 here, 3.5e-16 over 8e6 lanes
  EXPECT_GT(worst.absolute, 0.0);       // the comparison is not with itself
}

TEST(Phasor, GrowingExponentialsKeepTheirRelativeAccuracy) {
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const Lanes4 t{test::uniform(0.0, 700.0), test::uniform(0.0, 1.0), test::uniform(0.0, 30.0), 0.0};
    worst = std::max(worst, errors_of(t, 1.0, test::uniform(0.0, 10.0)).magnitude);
  }
  EXPECT_LE(worst, 4.0e-16);  // measured 2.8e-16
}

TEST(Phasor, LargeAnglesUnderflowAndNaNTakeTheirOwnLanes) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Lanes4 t{-1e7, -800.0, nan, -0.5};
  Lanes4 re, im;
  detail::phasor4(t, 1.0, 1.0, re, im);
  EXPECT_EQ(re[0], std::exp(-1e7) * std::cos(-1e7));  // libm's lane: e^{-1e7} = 0
  EXPECT_EQ(re[1], 0.0);                              // below the smallest normal
  EXPECT_EQ(im[1], 0.0);
  EXPECT_TRUE(std::isnan(re[2]) && std::isnan(im[2]));
  EXPECT_NEAR(re[3], std::exp(-0.5) * std::cos(-0.5), 2e-16);  // the other lanes unchanged
  EXPECT_NEAR(im[3], std::exp(-0.5) * std::sin(-0.5), 2e-16);
  const Lanes4 big{-2e6, -3.5e6, -1e6, -1.7e6};  // |w t| past 1.6e6 in three lanes: libm's
  detail::phasor4(big, 0.0, 1.0, re, im);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(re[i], std::cos(big[i]), 2e-16);
    EXPECT_NEAR(im[i], std::sin(big[i]), 2e-16);
  }
}

TEST(Phasor, EachLaneIsTheSameWhateverItsNeighbours) {
  for (int n = 0; n < 1000; ++n) {
    const double x = -test::uniform(0.0, 100.0), sigma = test::uniform(0.0, 1.0), w = test::uniform(0.0, 20.0);
    Lanes4 re, im, r0, i0;
    detail::phasor4(Lanes4{x, x, x, x}, sigma, w, r0, i0);
    Lanes4 t{-test::uniform(0.0, 5e6), -test::uniform(0.0, 100.0), x, -test::uniform(0.0, 1e3)};
    detail::phasor4(t, sigma, w, re, im);
    ASSERT_EQ(re[2], r0[0]);
    ASSERT_EQ(im[2], i0[0]);
    ASSERT_EQ(r0[0], r0[3]);
  }
}
