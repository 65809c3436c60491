#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/drive_blocks.hpp"
#include "posicast/rt/status.hpp"
#include "support.hpp"

using namespace posicast;

namespace {
// One battery of properties stamped over every odd memoryless block of the drive's table
// (rt/drive_blocks.hpp; the battery of every block is tests/rt/test_drive_blocks.cpp).
template <class B>
class StaticBlock : public ::testing::Test {};
template <std::size_t... I>
auto odd_static_blocks(std::index_sequence<I...>) -> decltype(std::tuple_cat(
    std::declval<std::conditional_t<drive_blocks[I].form == BlockForm::odd_static,
                                    std::tuple<std::variant_alternative_t<I, Block>>, std::tuple<>>>()...));
template <class>
struct TypesOf;
template <class... B>
struct TypesOf<std::tuple<B...>> {
  using types = ::testing::Types<B...>;
};
using OddStatic = decltype(odd_static_blocks(std::make_index_sequence<std::variant_size_v<Block>>{}));
static_assert(std::tuple_size_v<OddStatic> == 3);  // today: dead-zone, inverse dead-zone, saturation
using StaticBlocks = TypesOf<OddStatic>::types;
TYPED_TEST_SUITE(StaticBlock, StaticBlocks);

template <class B>
B make_block(double p) {
  return B(p);
}

// Inputs that probe every branch: zero, both signs, the block's own parameter exactly, tiny
// and huge values.
std::vector<double> probes(double p) {
  std::vector<double> x = {0.0,
                           -0.0,
                           p,
                           -p,
                           std::nextafter(p, 0.0),
                           std::nextafter(p, 10.0),
                           1e-300,
                           -1e-300,
                           1e300,
                           -1e300,
                           std::numeric_limits<double>::infinity(),
                           std::nan("")};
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
    if (!drive_block(TypeParam::kind).parameters[0].valid(p)) continue;  // a limit must be positive
    const TypeParam blk(p);
    const OddMap m = OddMap::of(blk);
    for (double x : probes(p)) {
      if (std::isnan(x)) {
        ASSERT_TRUE(std::isnan(blk(x)));
        ASSERT_TRUE(std::isnan(m(x)));
        continue;
      }
      ASSERT_EQ(m(x), blk(x)) << "p=" << p << " x=" << x;  // == : the block may give -0
      if (m(x) == 0.0) { ASSERT_FALSE(std::signbit(m(x))) << x; }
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
      else ASSERT_NEAR(k[j + 1].y, k[j].y, 1e-12);  // no jumps, up to rounding
    }
    EXPECT_NEAR(y.final_value(), x.final_value(), 1e-12);
    for (int j = 0; j < 40; ++j) {                // and it never lags more than it must: away from the input,
      const double t = test::uniform(0.0, 12.0);  // it moves at the full rate
      const double h = 1e-7;
      if (std::abs(y(t) - x(t)) > 1e-6 && std::abs(y(t + h) - x(t + h)) > 1e-6) {
        ASSERT_NEAR(std::abs(y(t + h) - y(t)) / h, rate, 1e-6 * rate) << t;
      }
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

// ---- Beyond the paper: the asymmetric dead-zone, backlash, and the drive with saturation ----

TEST(AsymmetricDeadZone, DefinitionAtProbesAndItsSignMap) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [dp, dn] :
       std::vector<std::pair<double, double>>{{0.3, 0.1}, {0.0, 0.4}, {0.25, 0.0}, {0.0, 0.0}, {0.2, 0.2}}) {
    const AsymmetricDeadZone blk(dp, dn);
    EXPECT_EQ(blk.d_pos(), dp);
    EXPECT_EQ(blk.d_neg(), dn);
    EXPECT_EQ(block_parameter(Block(blk)), dp);
    const SignMap m = SignMap::of(blk);
    std::vector<double> xs = probes(dp);
    for (double x : {dn, -dn, std::nextafter(-dn, 0.0), std::nextafter(-dn, -10.0), -inf}) xs.push_back(x);
    for (double x : xs) {
      // The definition, written independently: 0 on [-dn, dp], x - dp above, x + dn below.
      const double want = std::isnan(x) ? x : x > dp ? x - dp : x < -dn ? x + dn : 0.0;
      if (std::isnan(x)) {
        ASSERT_TRUE(std::isnan(blk(x)) && std::isnan(m(x)));
        continue;
      }
      ASSERT_EQ(blk(x), want) << dp << ":" << dn << " x=" << x;
      ASSERT_EQ(m(x), want) << dp << ":" << dn << " x=" << x;
      if (m(x) == 0.0) { ASSERT_FALSE(std::signbit(m(x))) << x; }
      if (blk(x) == 0.0) { ASSERT_FALSE(std::signbit(blk(x))) << x; }
    }
  }
  EXPECT_EQ(block_name(Block(AsymmetricDeadZone(0.1, 0.2))), "asymmetric_deadzone");
  EXPECT_EQ(AsymmetricDeadZone::make(-0.1, 0.2).status(), Status::bad_deadzone_positive);
  EXPECT_EQ(AsymmetricDeadZone::make(0.1, std::nan("")).status(), Status::bad_deadzone_negative);
  EXPECT_EQ(AsymmetricDeadZone::make(0.1, inf).status(), Status::bad_deadzone_negative);
  EXPECT_TRUE(AsymmetricDeadZone::make(valid::max_width, valid::max_width).ok());
  EXPECT_THROW(AsymmetricDeadZone(0.1, 1e151), Error);
}

TEST(AsymmetricDeadZone, ExactMapEqualsPointwiseMapAtEveryTime) {
  for (int i = 0; i < 300; ++i) {
    const double dp = i % 5 == 0 ? 0.0 : test::uniform(0.05, 1.5);
    const double dn = i % 7 == 0 ? 0.0 : test::uniform(0.05, 1.5);
    const AsymmetricDeadZone blk(dp, dn);
    const StaticMap f = static_map(blk);
    const PiecewiseLinear x = test::random_command(8);
    const PiecewiseLinear y = f.apply(x);
    for (int j = 0; j < 50; ++j) {
      const double t = test::uniform(-0.5, 12.0);
      ASSERT_NEAR(y(t), blk(x(t)), 1e-12) << "t=" << t;
      ASSERT_EQ(f(x(t)), blk(x(t)));
    }
    EXPECT_NEAR(y.final_value(), blk(x.final_value()), 1e-15);
  }
}

namespace {
// The play operator on a refinement of x: every knot and 40 points inside every piece, where x is
// straight, so monotone between points, and the output at each point is clamp(y, x -+ b) of the
// previous one: the definition, evaluated independently of exact_output's contact times.
double play_at(const PiecewiseLinear& x, double b, double t_end) {
  const auto& k = x.knots();
  double y = 0.0;
  const auto clamp = [b](double held, double u) { return std::min(std::max(held, u - b), u + b); };
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (k[i].t > t_end) {
      const Knot a = k[i - 1];
      return clamp(y, a.y + (k[i].y - a.y) * ((t_end - a.t) / (k[i].t - a.t)));
    }
    if (i > 0 && k[i].t > k[i - 1].t)
      for (int j = 1; j < 40; ++j) {
        const double s = j / 40.0;
        y = clamp(y, k[i - 1].y + s * (k[i].y - k[i - 1].y));
      }
    y = clamp(y, k[i].y);
  }
  return y;
}
}  // namespace

TEST(Backlash, ExactOutputIsThePlayOperator) {
  // A triangle 0 -> 1 -> -1 -> 0 over t = 0..4 through b = 0.25: contact at x = 0.25 (t = 0.25),
  // follows to 0.75 at t = 1, holds until x = 0.5 (t = 1.25), follows down to -0.75 at t = 2,
  // holds until x = -0.5 (t = 3), follows to -0.25 at t = 4 (knots where contact starts/ends).
  const PiecewiseLinear x({{0.0, 0.0}, {1.0, 1.0}, {2.0, -1.0}, {4.0, 0.0}});
  const PiecewiseLinear y = exact_output(Backlash(0.25), x);
  const std::vector<Knot> want = {{0.0, 0.0},   {0.25, 0.0},  {1.0, 0.75}, {1.25, 0.75},
                                  {2.0, -0.75}, {3.0, -0.75}, {4.0, -0.25}};
  for (const Knot& k : want) EXPECT_NEAR(y(k.t), k.y, 1e-15) << k.t;
  for (const Knot& k : y.knots()) {  // and no knot elsewhere
    bool listed = false;
    for (const Knot& w : want) listed = listed || (std::abs(k.t - w.t) < 1e-15 && std::abs(k.y - w.y) < 1e-15);
    EXPECT_TRUE(listed) << k.t << " " << k.y;
  }
  EXPECT_GE(y.knots().size(), want.size() - 1);  // (0, 0) may be dropped: the signal is 0 before its first knot
  // A step from rest moves the output at once to H - b; one inside the gap not at all.
  EXPECT_DOUBLE_EQ(exact_output(Backlash(0.25), PiecewiseLinear::step(1.0, 0.5))(0.5), 0.75);
  EXPECT_EQ(exact_output(Backlash(0.25), PiecewiseLinear::step(-0.2)).final_value(), 0.0);
  // Random commands of jumps and ramps: the exact output against the refined definition.
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    const double b = i % 10 == 0 ? 0.0 : test::uniform(0.0, 1.0);
    const PiecewiseLinear c = test::random_command(8);
    const PiecewiseLinear out = exact_output(Backlash(b), c);
    for (int j = 0; j < 50; ++j) {
      const double t = test::uniform(-0.5, 12.0);
      const double expected = t < c.knots().front().t ? 0.0 : play_at(c, b, t);
      ASSERT_NEAR(out(t), expected, 1e-12) << "b=" << b << " t=" << t;
      ASSERT_LE(std::abs(out(t) - c(t)), b + 1e-12);  // never farther than b from the input
      worst = std::max(worst, std::abs(out(t) - expected));
    }
  }
  std::printf("backlash exact vs refined definition: %.3g\n", worst);
  EXPECT_EQ(block_name(Block(Backlash(0.1))), "backlash");
  EXPECT_EQ(block_parameter(Block(Backlash(0.1))), 0.1);
  EXPECT_EQ(Backlash::make(-1.0).status(), Status::bad_backlash_width);
  EXPECT_EQ(Backlash::make(std::numeric_limits<double>::infinity()).status(), Status::bad_backlash_width);
  EXPECT_THROW(Backlash(std::nan("")), Error);
  EXPECT_TRUE(Backlash::make(valid::max_width).ok());
}

TEST(Backlash, PerSampleNextIsTheDefinitionAtProbes) {
  const Backlash bl(0.5);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(bl.next(0.0, 0.3), 0.0);
  EXPECT_EQ(bl.next(0.0, 2.0), 1.5);
  EXPECT_EQ(bl.next(1.5, 1.2), 1.5);
  EXPECT_EQ(bl.next(1.5, 0.5), 1.0);
  EXPECT_EQ(bl.next(0.2, std::nan("")), 0.2);  // NaN holds
  EXPECT_EQ(bl.next(0.2, inf), inf);
  EXPECT_EQ(bl.next(0.2, -inf), -inf);
  EXPECT_EQ(bl.next(inf, 3.0), 3.5);
  EXPECT_FALSE(std::signbit(Backlash(0.0).next(0.0, -0.0)));
}

TEST(Drive, SaturationAsymmetricDeadZoneAndBacklashInTheirPlaces) {
  const Chain c = drive_chain({.inverse = 0.1,
                               .deadzone = 0.2,
                               .rate_limit = 3.0,
                               .saturation = 0.9,
                               .deadzone_negative = 0.4,
                               .backlash = 0.05});
  ASSERT_EQ(c.blocks().size(), 5u);
  const char* order[] = {"inverse_deadzone", "asymmetric_deadzone", "saturation", "rate_limit", "backlash"};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(block_name(c.blocks()[i]), order[i]);
  EXPECT_EQ(std::get<AsymmetricDeadZone>(c.blocks()[1]).d_pos(), 0.2);
  EXPECT_EQ(std::get<AsymmetricDeadZone>(c.blocks()[1]).d_neg(), 0.4);
  EXPECT_EQ(block_parameter(c.blocks()[2]), 0.9);
  EXPECT_EQ(block_parameter(c.blocks()[4]), 0.05);
  // Equal sides are the paper's symmetric dead-zone; a negative side alone has d_pos = 0.
  const Chain eq = drive_chain({.deadzone = 0.2, .deadzone_negative = 0.2});
  ASSERT_EQ(eq.blocks().size(), 1u);
  EXPECT_TRUE(std::holds_alternative<DeadZone>(eq.blocks()[0]));
  const Chain neg = drive_chain({.deadzone_negative = 0.3});
  EXPECT_EQ(std::get<AsymmetricDeadZone>(neg.blocks()[0]).d_pos(), 0.0);
  EXPECT_EQ(make_drive_chain({.saturation = 0.0}).status(), Status::bad_saturation_limit);
  EXPECT_EQ(make_drive_chain({.deadzone = 0.1, .deadzone_negative = -1.0}).status(), Status::bad_deadzone_negative);
  EXPECT_EQ(make_drive_chain({.deadzone = -1.0, .deadzone_negative = 0.1}).status(), Status::bad_deadzone_positive);
  EXPECT_EQ(make_drive_chain({.backlash = 1e200}).status(), Status::bad_backlash_width);
  // The paper's drive, built by name.
  const Chain paper = drive_chain(Drive{.inverse = 0.1, .deadzone = 0.2, .rate_limit = 3.0});
  ASSERT_EQ(paper.blocks().size(), 3u);
  EXPECT_EQ(block_name(paper.blocks()[2]), "rate_limit");
}
