// fit_drive (identify/drive_fit.hpp) on synthetic drive logs (tests/identify/synthetic.hpp: random
// held commands through the drive model, white noise 0.5% of full speed, 50-500 Hz): the widths and
// the rate within a few stated sigmas, the sigmas honest over many logs, the asymmetry test's
// verdicts, and the refusals of logs without information.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "posicast/identify/drive_fit.hpp"
#include "posicast/rt/status.hpp"
#include "synthetic.hpp"

using namespace posicast;
using namespace identify_test;

namespace {

struct Case {
  DriveTruth truth;
  DriveLog log;
};
// d in [0, 0.3] (d_neg = d_pos, or independent when `asymmetric`), rate in [0.5, 5] full speed / s,
// 50 to 500 Hz, 25 holds of 1-4 s.
Case random_case(std::mt19937_64& rng, bool asymmetric) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Case c;
  c.truth.d_pos = 0.3 * u(rng);
  c.truth.d_neg = asymmetric ? 0.3 * u(rng) : c.truth.d_pos;
  c.truth.rate = 0.5 * std::pow(10.0, u(rng));
  const double fs = 50.0 * std::pow(10.0, u(rng));
  c.log = drive_log(c.truth, fs, 25, 0.005, rng());
  return c;
}

TEST(DriveFit, ExactWithoutNoise) {
  const DriveLog log = drive_log({0.12, 0.07, 1.5}, 100.0, 30, 0.0, 5);
  const DriveEstimate d = fit_drive(log.t, log.cmd, log.v);
  EXPECT_NEAR(d.deadzone_positive, 0.12, 1e-12);
  EXPECT_NEAR(d.deadzone_negative, 0.07, 1e-12);
  EXPECT_NEAR(d.rate_limit, 1.5, 1e-9);
  EXPECT_TRUE(d.asymmetric);
}

TEST(DriveFit, NoisyEstimatesWithinFiveSigma) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 30; ++i) {
    const Case c = random_case(rng, i % 2 == 1);
    SCOPED_TRACE(testing::Message() << "case " << i << ": d " << c.truth.d_pos << ":" << c.truth.d_neg << " rate "
                                    << c.truth.rate);
    const DriveEstimate d = fit_drive(c.log.t, c.log.cmd, c.log.v);
    // 5 sigma: a false alarm once in 1.7 million checks if the sigmas are right (tested below).
    EXPECT_LE(std::abs(d.deadzone_positive - c.truth.d_pos), 5.0 * d.deadzone_positive_sigma);
    EXPECT_LE(std::abs(d.deadzone_negative - c.truth.d_neg), 5.0 * d.deadzone_negative_sigma);
    EXPECT_LE(std::abs(d.rate_limit - c.truth.rate), 5.0 * d.rate_limit_sigma);
    EXPECT_NEAR(d.noise, 0.005, 0.0005);  // the noise's sd, from thousands of residuals
    EXPECT_LT(d.deadzone_positive_sigma, 0.002);
    EXPECT_LT(d.rate_limit_sigma, 0.02 * c.truth.rate);
  }
}

TEST(DriveFit, UncertaintiesAreHonest) {
  // 300 symmetric logs: each of d_pos, d_neg, the pooled d and the rate within 2 stated sigmas in
  // 95.45% of them if the sigmas are right (binomial sd 1.2%: [0.92, 0.98] is 2.9 sd below and 2.1
  // above; halved sigmas would cover ~68%, doubled ~99.99%). And the asymmetry test, at 3 sigma,
  // calls a symmetric drive asymmetric in 0.27% of logs: at most 3 of 300.
  std::mt19937_64 rng(99);
  const int runs = 300;
  int pos = 0, neg = 0, both = 0, rate = 0, false_alarms = 0;
  for (int i = 0; i < runs; ++i) {
    const Case c = random_case(rng, false);
    const DriveEstimate d = fit_drive(c.log.t, c.log.cmd, c.log.v);
    pos += std::abs(d.deadzone_positive - c.truth.d_pos) <= 2.0 * d.deadzone_positive_sigma;
    neg += std::abs(d.deadzone_negative - c.truth.d_neg) <= 2.0 * d.deadzone_negative_sigma;
    both += std::abs(d.deadzone - c.truth.d_pos) <= 2.0 * d.deadzone_sigma;
    rate += std::abs(d.rate_limit - c.truth.rate) <= 2.0 * d.rate_limit_sigma;
    false_alarms += d.asymmetric;
  }
  std::printf(
      "2-sigma coverage over %d drive logs: deadzone_positive %.4f, deadzone_negative %.4f, deadzone %.4f, "
      "rate_limit %.4f; asymmetric verdicts %d\n",
      runs, pos / double(runs), neg / double(runs), both / double(runs), rate / double(runs), false_alarms);
  for (int inside : {pos, neg, both, rate}) {
    EXPECT_GE(inside / double(runs), 0.92);
    EXPECT_LE(inside / double(runs), 0.98);
  }
  EXPECT_LE(false_alarms, 3);
}

TEST(DriveFit, DetectsAnAsymmetricDeadZone) {
  // A difference of 0.02 (4 noise sds) between the sides, with sigmas ~1e-4, is always found.
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const DriveLog log = drive_log({0.10, 0.12, 2.0}, 200.0, 25, 0.005, seed);
    const DriveEstimate d = fit_drive(log.t, log.cmd, log.v);
    EXPECT_TRUE(d.asymmetric) << seed;
    EXPECT_LT(d.asymmetry_z, -3.0);
    EXPECT_NEAR(d.deadzone, 0.11, 5.0 * d.deadzone_sigma);
  }
}

TEST(DriveFit, RefusesLogsWithoutInformation) {
  const DriveLog good = drive_log({0.1, 0.1, 2.0}, 100.0, 20, 0.005, 1);
  expect_error(
      [&] { fit_drive(std::span(good.t).first(30), std::span(good.cmd).first(30), std::span(good.v).first(30)); },
      "too short: 30 samples");
  // Every command inside the dead-zone: the velocity is noise.
  DriveLog inside = good;
  for (double& u : inside.cmd) u *= 0.05;
  const DriveLog quiet = drive_log({1.5, 1.5, 2.0}, 100.0, 20, 0.005, 1);
  expect_error([&] { fit_drive(quiet.t, quiet.cmd, quiet.v); }, "never leaves the dead-zone");
  // Commands of one sign only: nothing on the other side.
  DriveLog one_way = good;
  for (std::size_t i = 0; i < one_way.cmd.size(); ++i) {
    one_way.cmd[i] = std::abs(one_way.cmd[i]);
    one_way.v[i] = std::abs(one_way.v[i]);
  }
  expect_error([&] { fit_drive(one_way.t, one_way.cmd, one_way.v); }, "no information on deadzone_negative");
  // A rate so high that every step is over in one sample: the rate limit is never seen.
  const DriveLog instant = drive_log({0.1, 0.1, 1e4}, 100.0, 20, 0.005, 1);
  expect_error([&] { fit_drive(instant.t, instant.cmd, instant.v); }, "no information on the rate limit");
  DriveLog nan = good;
  nan.v[7] = NAN;
  expect_error([&] { fit_drive(nan.t, nan.cmd, nan.v); }, "finite");
}

}  // namespace
