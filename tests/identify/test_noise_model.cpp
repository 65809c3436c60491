// fit_noise, whiten and ljung_box_p (identify/noise_model.hpp) on seeded series of known colour:
// the order BIC picks, Burg's coefficient against its sampling sd, Ljung-Box's false-alarm rate on
// white noise and its power on coloured noise left unmodelled.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "posicast/identify/noise_model.hpp"
#include "synthetic.hpp"

using namespace posicast;
using identify_test::ar1_noise;

namespace {

TEST(NoiseModel, WhiteNoiseIsWhite) {
  int white = 0, alarms = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    const NoiseModel m = fit_noise(ar1_noise(2000, 0.3, 0.0, seed));
    white += m.ar.empty();
    alarms += m.whiteness_p < 0.05;
    EXPECT_NEAR(m.sigma, 0.3, 0.3 * 5.0 / std::sqrt(2.0 * 2000.0));  // 5 sd of a sample sd
  }
  // BIC's false order over 2000 samples: ~2% of series. Ljung-Box at 5%: 20 +- 4.4 of 400.
  EXPECT_GE(white, 380);
  EXPECT_GE(alarms, 7);
  EXPECT_LE(alarms, 34);
}

TEST(NoiseModel, Ar1CoefficientWithinItsSamplingError) {
  for (double rho : {0.5, 0.9, 0.98}) {
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      const std::size_t n = 3000;
      const NoiseModel m = fit_noise(ar1_noise(n, 1.0, rho, 100 + seed));
      ASSERT_GE(m.ar.size(), 1u) << rho;
      if (m.ar.size() != 1) continue;  // a higher order now and then: BIC's false alarm
      EXPECT_NEAR(m.ar[0], rho, 5.0 * std::sqrt((1.0 - rho * rho) / n)) << rho << " seed " << seed;
      EXPECT_NEAR(m.sigma, std::sqrt(1.0 - rho * rho), 0.1 * std::sqrt(1.0 - rho * rho));
    }
  }
}

TEST(NoiseModel, ColourLeftUnmodelledFailsWhiteness) {
  const std::vector<double> r = ar1_noise(2000, 1.0, 0.5, 3);
  EXPECT_LT(fit_noise(r, 0).whiteness_p, 1e-6);  // order 0 forced: rho_1 = 0.5 over 2000 samples
  EXPECT_GT(fit_noise(r).whiteness_p, 1e-3);     // modelled: white innovations
}

TEST(NoiseModel, WhitenIsTheFilter) {
  const std::vector<double> r{1.0, 2.0, 4.0, 3.0}, ar{0.5, -0.25};
  std::vector<double> e(2);
  whiten(ar, r, e);
  EXPECT_DOUBLE_EQ(e[0], 4.0 - 0.5 * 2.0 + 0.25 * 1.0);
  EXPECT_DOUBLE_EQ(e[1], 3.0 - 0.5 * 4.0 + 0.25 * 2.0);
  EXPECT_EQ(NoiseModel{}.name(), "white");
  EXPECT_EQ((NoiseModel{{0.5, 0.1}}).name(), "AR(2)");
}

}  // namespace
