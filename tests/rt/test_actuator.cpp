#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/status.hpp"
#include "support.hpp"

using namespace posicast;

namespace {
// One battery of properties stamped over every memoryless block.
template <class B>
class StaticBlock : public ::testing::Test {};
using StaticBlocks = ::testing::Types<DeadZone, InverseDeadZone, Saturation>;
TYPED_TEST_SUITE(StaticBlock, StaticBlocks);

template <class B> B make_block(double p) { return B(p); }

// Inputs that probe every branch: zero, both signs, the block's own parameter exactly, tiny
// and huge values.
std::vector<double> probes(double p) {
  std::vector<double> x = {0.0, -0.0, p, -p, std::nextafter(p, 0.0), std::nextafter(p, 10.0), 1e-300, -1e-300,
                           1e300, -1e300, std::numeric_limits<double>::infinity(), std::nan("")};
  for (int i = 0; i < 2000; ++i) x.push_back(test::uniform(-3.0, 3.0));
  return x;
}
}  // namespace

TYPED_TEST(StaticBlock, ExactMapEqualsPointwiseMapAtEveryTime) {
  for (int i = 0; i < 300; ++i) {
    const TypeParam blk = make_block<TypeParam>(test::uniform(0.05, 1.5));
    const StaticMap f = static_map(blk);
    const PiecewiseLinear x = test::random_command(8);
    const PiecewiseLinear y = f.apply(x);
    for (int j = 0; j < 50; ++j) {
      const double t = test::uniform(-0.5, 12.0);
      ASSERT_NEAR(y(t), blk(x(t)), 1e-12) << "t=" << t;
      ASSERT_NEAR(f(x(t)), blk(x(t)), 1e-15);
    }
    EXPECT_NEAR(y.final_value(), blk(x.final_value()), 1e-15);
  }
}

TYPED_TEST(StaticBlock, IsOddAndMapsZeroToZero) {
  const TypeParam blk = make_block<TypeParam>(0.4);
  EXPECT_EQ(blk(0.0), 0.0);
  for (double x : {0.1, 0.4, 0.7, 3.0}) EXPECT_EQ(blk(-x), -blk(x));
}

TYPED_TEST(StaticBlock, OddMapEqualsTheBlockAtEveryInputAndGivesPositiveZero) {
  for (double p : {0.0, 0.1, 0.37, 2.0}) {
    if (std::is_same_v<TypeParam, Saturation> && p == 0.0) continue;  // a limit must be positive
    const TypeParam blk(p);
    const OddMap m = OddMap::of(blk);
    for (double x : probes(p)) {
      if (std::isnan(x)) {
        ASSERT_TRUE(std::isnan(blk(x)));
        ASSERT_TRUE(std::isnan(m(x)));
        continue;
      }
      ASSERT_EQ(m(x), blk(x)) << "p=" << p << " x=" << x;  // == : the block may give -0
      if (m(x) == 0.0) ASSERT_FALSE(std::signbit(m(x))) << x;
    }
  }
}

TEST(DeadZone, PointValues) {
  const DeadZone dz(0.3);
  EXPECT_EQ(dz(0.2), 0.0);
  EXPECT_EQ(dz(0.3), 0.0);
  EXPECT_DOUBLE_EQ(dz(1.0), 0.7);
  EXPECT_DOUBLE_EQ(dz(-1.0), -0.7);
  EXPECT_THROW(DeadZone(-0.1), Error);
  EXPECT_THROW(DeadZone(std::nan("")), Error);
}

TEST(InverseDeadZone, Eq25AndItsJumpAtZero) {
  const InverseDeadZone inv(0.25);
  EXPECT_EQ(inv(0.0), 0.0);
  EXPECT_DOUBLE_EQ(inv(0.5), 0.75);
  EXPECT_DOUBLE_EQ(inv(-0.5), -0.75);
  // A ramp through zero jumps from -d_m to +d_m where it crosses.
  const PiecewiseLinear x({{0.0, -1.0}, {2.0, 1.0}});
  const PiecewiseLinear y = static_map(inv).apply(x);
  EXPECT_DOUBLE_EQ(y.left(1.0), -0.25);
  EXPECT_DOUBLE_EQ(y(1.0), 0.25);
  // Dead-zone after its exact inverse is the identity.
  for (int i = 0; i < 100; ++i) {
    const PiecewiseLinear c = test::random_command();
    const Chain both({InverseDeadZone(0.3), DeadZone(0.3)});
    const PiecewiseLinear z = exact_output(both, c);
    for (int j = 0; j < 20; ++j) {
      const double t = test::uniform(0.0, 10.0);
      ASSERT_NEAR(z(t), c(t), 1e-12);
    }
  }
}

TEST(RateLimiter, RampsAndCatchesUpExactly) {
  // Input up at slope 2 to (1, 2), down at slope -2 to (2, 0); rate 1. The output rises at 1,
  // meets the falling input at t = 4/3, then falls at 1 and reaches 0 at t = 8/3.
  const PiecewiseLinear x({{0.0, 0.0}, {1.0, 2.0}, {2.0, 0.0}});
  const PiecewiseLinear y = exact_output(RateLimiter(1.0), x);
  for (double t : {0.0, 0.5, 1.0, 4.0 / 3.0, 2.0, 7.0 / 3.0, 8.0 / 3.0, 3.0}) {
    const double expected = t <= 4.0 / 3.0 ? t : std::max(0.0, 4.0 / 3.0 - (t - 4.0 / 3.0));
    EXPECT_NEAR(y(t), expected, 1e-15) << t;
  }
  EXPECT_NEAR(y.settle_time(), 8.0 / 3.0, 1e-15);
  EXPECT_EQ(y.final_value(), 0.0);
  // A slow input passes unchanged.
  const PiecewiseLinear slow({{0.0, 0.0}, {4.0, 1.0}});
  const PiecewiseLinear z = exact_output(RateLimiter(1.0), slow);
  EXPECT_EQ(z.knots().size(), 2u);
  EXPECT_DOUBLE_EQ(z(2.0), 0.5);
  // A step of H becomes a ramp of duration H / rate.
  const PiecewiseLinear s = exact_output(RateLimiter(2.0), PiecewiseLinear::step(3.0, 1.0));
  EXPECT_DOUBLE_EQ(s.settle_time(), 2.5);
  EXPECT_DOUBLE_EQ(s(1.75), 1.5);
  EXPECT_THROW(RateLimiter(0.0), Error);
}

TEST(RateLimiter, ExactOutputOnHeldInputEqualsTheSampledLimiter) {
  // For a held input the continuous limiter at t_{k+1} is y_k = y_{k-1} + clamp(u_k - y_{k-1},
  // +-rate dt): the per-sample block must reproduce the exact path at every sample.
  const double dt = 0.01;
  const double rate = 3.0;
  const auto [t, u] = test::random_staircase(2000, 97, dt, 2.0);
  const PiecewiseLinear exact = exact_output(RateLimiter(rate), PiecewiseLinear::from_samples(t, u, Interp::hold));
  ChainStream stream(Chain({RateLimiter(rate)}), dt);
  for (std::size_t k = 0; k < u.size(); ++k) ASSERT_NEAR(stream.step(u[k]), exact(t[k] + dt), 1e-12) << k;
}

TEST(RateLimiter, OutputNeverExceedsTheRate) {
  for (int i = 0; i < 300; ++i) {
    const double rate = test::uniform(0.2, 5.0);
    const PiecewiseLinear x = test::random_command(8);
    const PiecewiseLinear y = exact_output(RateLimiter(rate), x);
    const auto& k = y.knots();
    for (std::size_t j = 0; j + 1 < k.size(); ++j) {
      ASSERT_GT(k[j + 1].t, k[j].t - 1e-300);
      if (k[j + 1].t > k[j].t)
        // catch-up points sit on the input line: rounding |slope| ulp(t) ~ 1e-13 here
        ASSERT_LE(std::abs(k[j + 1].y - k[j].y), rate * (k[j + 1].t - k[j].t) + 1e-12);
      else
        ASSERT_NEAR(k[j + 1].y, k[j].y, 1e-12);  // no jumps, up to rounding
    }
    EXPECT_NEAR(y.final_value(), x.final_value(), 1e-12);
    for (int j = 0; j < 40; ++j) {  // and it never lags more than it must: away from the input,
      const double t = test::uniform(0.0, 12.0);  // it moves at the full rate
      const double h = 1e-7;
      if (std::abs(y(t) - x(t)) > 1e-6 && std::abs(y(t + h) - x(t + h)) > 1e-6)
        ASSERT_NEAR(std::abs(y(t + h) - y(t)) / h, rate, 1e-6 * rate) << t;
    }
  }
}

TEST(Chain, StagesAndStreamingAgreeOnHeldInput) {
  const Chain chain({InverseDeadZone(0.1), DeadZone(0.2), Saturation(1.5)});
  const double dt = 0.05;
  std::vector<double> t;
  std::vector<double> u;
  for (int k = 0; k < 400; ++k) {
    t.push_back(k * dt);
    u.push_back(2.0 * std::sin(0.05 * k));
  }
  const PiecewiseLinear x = PiecewiseLinear::from_samples(t, u, Interp::hold);
  const auto exact = stages(chain, x);
  ASSERT_EQ(exact.size(), 3u);
  ChainStream stream(chain, dt);
  double out[3];
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double y = stream.step(u[k], out);
    for (int s = 0; s < 3; ++s) ASSERT_NEAR(out[s], exact[s](t[k]), 1e-12);
    ASSERT_EQ(y, out[2]);
  }
  EXPECT_EQ(block_name(chain.blocks()[0]), "inverse_deadzone");
  EXPECT_EQ(block_name(Block(RateLimiter(1.0))), "rate_limit");
}

TEST(Block, ParameterIsWhatTheBlockNamesIt) {
  EXPECT_EQ(block_parameter(Block(DeadZone(0.25))), DeadZone(0.25).d());
  EXPECT_EQ(block_parameter(Block(InverseDeadZone(0.5))), 0.5);
  EXPECT_EQ(block_parameter(Block(Saturation(2.0))), Saturation(2.0).limit());
  EXPECT_EQ(block_parameter(Block(RateLimiter(3.0))), RateLimiter(3.0).rate());
}
