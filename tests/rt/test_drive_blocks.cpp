// One property battery over every drive block, stamped from rt's table (rt/drive_blocks.hpp): a
// block added to Block and drive_blocks is tested here without a line of its own. Each block is
// made from its table entry through make_drive_chain (so the table's Drive fields are the ones the
// chain reads), then checked against the table's ranges and Status codes, for unity where it
// holds, oddness where the table says so, the stream against the exact analysis
// (analysis/exact_chain.hpp) at the samples, no allocation per sample, and step() against process().
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "counting_new.hpp"  // this binary's allocations, counted
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/drive_blocks.hpp"
#include "support.hpp"

using namespace posicast;

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

template <std::size_t I>
struct At {
  static constexpr std::size_t index = I;
  static constexpr const DriveBlock& block = drive_blocks[I];
  using type = std::variant_alternative_t<I, Block>;
};
template <class>
struct Stamped;
template <std::size_t... I>
struct Stamped<std::index_sequence<I...>> {
  using types = ::testing::Types<At<I>...>;
};
using EveryBlock = Stamped<std::make_index_sequence<drive_blocks.size()>>::types;
struct NameOf {
  template <class A>
  static std::string GetName(int) {
    return std::string(A::block.name);
  }
};

template <class A>
class DriveBlockBattery : public ::testing::Test {};
TYPED_TEST_SUITE(DriveBlockBattery, EveryBlock, NameOf);

using Values = std::array<double, 2>;

// The Drive that sets the block's parameters to p, through the table's fields.
Drive drive_with(const DriveBlock& b, const Values& p) {
  Drive d;
  for (std::size_t i = 0; i < b.arity; ++i) d.*b.parameters[i].member = p[i];
  return d;
}

// The block of the table's entry A with parameters p, as make_drive_chain builds it: one block,
// the table's alternative.
template <class A>
Chain chain_of(const Values& p) {
  const Chain c = drive_chain(drive_with(A::block, p));
  EXPECT_EQ(c.blocks().size(), 1u);
  EXPECT_EQ(c.blocks().front().index(), A::index);
  EXPECT_EQ(block_name(c.blocks().front()), A::block.name);
  return c;
}

// Random parameters in every parameter's range (0 now and then where the range has it); the
// sides of a two-parameter block differ, or the drive would make the one-parameter block.
Values random_values(const DriveBlock& b) {
  Values p{};
  for (std::size_t i = 0; i < b.arity; ++i)
    p[i] = b.parameters[i].valid(0.0) && test::uniform(0.0, 1.0) < 0.2 ? 0.0 : test::uniform(0.05, 1.5);
  if (b.arity == 2 && p[0] == p[1]) p[1] += 0.1;
  return p;
}

// The instant of the exact output that sample k of the stream is, for a held input: a rate
// limiter's step k is the held input's ramp at its end, every other block acts at once.
double sampled_at(const DriveBlock& b, double t, double dt) { return b.form == BlockForm::slew ? t + dt : t + dt / 2; }

// The range of each kind of parameter, written independently of posicast::valid.
bool in_range(const BlockParameter& p, double x) {
  if (p.valid == &valid::width) return x >= 0.0 && x <= 1e150;
  EXPECT_EQ(p.valid, &valid::positive) << p.symbol;
  return x > 0.0 && x < inf;
}
}  // namespace

TYPED_TEST(DriveBlockBattery, MakeRefusesExactlyOutsideTheTablesRangeWithItsStatus) {
  const DriveBlock& b = TypeParam::block;
  const Values ok{0.3, 0.7};
  for (std::size_t i = 0; i < b.arity; ++i) {
    const BlockParameter& p = b.parameters[i];
    for (double x :
         {-1.0, -1e-300, -0.0, 0.0, 1e-300, 0.5, 1e150, std::nextafter(1e150, inf), 1e300, inf, -inf, std::nan("")}) {
      Values v = ok;
      v[i] = x;
      const Expected<Chain> c = make_drive_chain(drive_with(b, v));
      ASSERT_EQ(c.ok(), in_range(p, x)) << p.symbol << " = " << x;
      if constexpr (TypeParam::block.arity == 1) {  // and the block's own make(), the same check
        const auto own = TypeParam::type::make(x);
        ASSERT_EQ(own.ok(), in_range(p, x)) << x;
        if (own.ok()) { EXPECT_EQ(block_parameter(Block(*own)), x); }
      }
      if (c.ok()) continue;
      EXPECT_EQ(c.status(), p.invalid) << p.symbol << " = " << x;
      if (!std::isnan(x)) { EXPECT_EQ(c.got(), x); }
    }
  }
  // The Python keyword is the CLI option's spelling with '-' written '_' (python/posicast's rule).
  std::string option = "--" + std::string(b.keyword);
  for (char& ch : option)
    if (ch == '_') ch = '-';
  EXPECT_EQ(b.option, option);
}

TYPED_TEST(DriveBlockBattery, UnityAtItsIdentityParameterOrForACommandWithinIt) {
  // At the table's identity value the block passes every sample and the exact command unchanged;
  // a block without one (a limit, a rate) passes a command far inside it to its final value.
  const DriveBlock& b = TypeParam::block;
  const bool identity = b.parameters[0].identity.has_value();
  Values p{100.0, 100.0};
  for (std::size_t i = 0; i < b.arity; ++i)
    if (identity) p[i] = *b.parameters[i].identity;
  const Chain chain = drive_chain(drive_with(b, p));  // at identity the two sides are equal: the symmetric block
  ASSERT_EQ(chain.blocks().size(), 1u);
  const double dt = 0.01;
  for (int trial = 0; trial < 50; ++trial) {
    const PiecewiseLinear x = test::random_command(6);
    const PiecewiseLinear y = exact_output(chain, x);
    EXPECT_NEAR(y.final_value(), x.final_value(), 1e-12);
    if (!identity) continue;
    for (int j = 0; j < 50; ++j) {
      const double t = test::uniform(-0.5, 12.0);
      ASSERT_NEAR(y(t), x(t), 1e-15) << t;
    }
    ChainStream s(chain, dt);
    for (const double u : test::random_staircase(300, 23, dt, 2.0).u) ASSERT_EQ(s.step(u), u);
  }
}

TYPED_TEST(DriveBlockBattery, OddWhereTheTableSaysSoAndOnlyThere) {
  const DriveBlock& b = TypeParam::block;
  const double dt = 0.01;
  for (int trial = 0; trial < 50; ++trial) {
    const Chain chain = chain_of<TypeParam>(random_values(b));
    ChainStream plus(chain, dt), minus(chain, dt);
    for (const double x : test::random_staircase(400, 29, dt, 2.0).u) {
      const double y = plus.step(x), z = minus.step(-x);
      if (b.odd()) { ASSERT_EQ(z, -y) << "x=" << x; }
    }
    const PiecewiseLinear x = test::random_command(6);
    std::vector<Knot> flipped = x.knots();
    for (Knot& k : flipped) k.y = -k.y;
    const PiecewiseLinear neg(flipped);
    const PiecewiseLinear y = exact_output(chain, x), z = exact_output(chain, neg);
    for (int j = 0; j < 50 && b.odd(); ++j) {
      const double at = test::uniform(-0.5, 12.0);
      ASSERT_NEAR(z(at), -y(at), 1e-12) << at;
    }
    if (!b.odd()) {  // not odd: a step between the two sides shows it
      const double d_pos = std::get<AsymmetricDeadZone>(chain.blocks()[0]).d_pos();
      const double d_neg = std::get<AsymmetricDeadZone>(chain.blocks()[0]).d_neg();
      ChainStream s(chain, dt), r(chain, dt);
      const double h = std::max(d_pos, d_neg) + 0.5;
      EXPECT_NE(s.step(-h), -r.step(h));
      EXPECT_EQ(s.step(-h), -h + d_neg);
    }
  }
}

TYPED_TEST(DriveBlockBattery, StreamIsTheExactChainAtTheSamples) {
  // Held staircases for every block (a rate limiter at t_k + dt, the others mid-sample), and
  // linear commands for the rate-independent ones (monotone between samples, so the per-sample
  // play operator and every static map are exact at t_k). Measured worst differences printed.
  const DriveBlock& b = TypeParam::block;
  const double dt = 0.01;
  double worst_held = 0.0, worst_linear = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Chain chain = chain_of<TypeParam>(random_values(b));
    const auto [t, u] = test::random_staircase(600, 53, dt, 2.0);
    const PiecewiseLinear held = exact_output(chain, PiecewiseLinear::from_samples(t, u, Interp::hold));
    ChainStream s(chain, dt);
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double y = s.step(u[k]), e = held(sampled_at(b, t[k], dt));
      ASSERT_NEAR(y, e, 1e-12) << "trial " << trial << " k=" << k;
      worst_held = std::max(worst_held, std::abs(y - e));
    }
    if (b.form == BlockForm::slew) continue;  // a ramp's samples are not the limiter's input
    std::vector<double> ramp;
    double level = 0.0, slope = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (k % 37 == 0) slope = test::uniform(-3.0, 3.0);
      ramp.push_back(level);
      level += slope * dt;
    }
    const PiecewiseLinear linear = exact_output(chain, PiecewiseLinear::from_samples(t, ramp, Interp::linear));
    ChainStream r(chain, dt);
    for (std::size_t k = 0; k < ramp.size(); ++k) {
      const double y = r.step(ramp[k]);
      if (k == 0) continue;  // at 0 the command leaves 0 at once: the exact signal is the value just after
      ASSERT_NEAR(y, linear(t[k]), 1e-12) << "trial " << trial << " k=" << k;
      worst_linear = std::max(worst_linear, std::abs(y - linear(t[k])));
    }
  }
  if (b.form == BlockForm::slew)
    std::printf("%s: stream vs exact, held %.3g\n", std::string(b.name).c_str(), worst_held);
  else
    std::printf("%s: stream vs exact, held %.3g, linear %.3g\n", std::string(b.name).c_str(), worst_held, worst_linear);
}

TYPED_TEST(DriveBlockBattery, NoAllocationPerSampleAndStepEqualsProcessBitForBit) {
  const DriveBlock& b = TypeParam::block;
  std::vector<double> u(3000);
  for (std::size_t k = 0; k < u.size(); ++k)
    u[k] = k % 211 == 5 ? std::numeric_limits<double>::quiet_NaN() : std::sin(0.013 * static_cast<double>(k)) * 1.3;
  for (int trial = 0; trial < 20; ++trial) {
    const Chain chain = chain_of<TypeParam>(random_values(b));
    ChainStream by_step(chain, 1e-2), by_block(chain, 1e-2);
    std::vector<double> want(u.size()), got(u.size());
    const long before = test::allocations();
    for (std::size_t k = 0; k < u.size(); ++k) want[k] = by_step.step(u[k]);
    by_block.process(u.data(), got.data(), 1000);  // in pieces: the state carries over
    std::copy(u.begin() + 1000, u.end(), got.begin() + 1000);
    by_block.process(got.data() + 1000, got.data() + 1000, u.size() - 1000);  // and in place
    by_step.reset();
    EXPECT_EQ(test::allocations(), before);
    for (std::size_t k = 0; k < u.size(); ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(want[k]), std::bit_cast<std::uint64_t>(got[k])) << k;
    EXPECT_EQ(by_step.step(u[0]), ChainStream(chain, 1e-2).step(u[0]));  // reset: from rest again
  }
}

TEST(DriveBlocks, TheTableIsBlocksOrderAndEveryDriveFieldHasABlock) {
  ASSERT_EQ(drive_blocks.size(), std::variant_size_v<Block>);
  // Every field of Drive is some block's parameter, named as the field is.
  const std::pair<std::optional<double> Drive::*, const char*> fields[] = {
      {&Drive::inverse, "inverse"},
      {&Drive::deadzone, "deadzone"},
      {&Drive::rate_limit, "rate_limit"},
      {&Drive::saturation, "saturation"},
      {&Drive::deadzone_negative, "deadzone_negative"},
      {&Drive::backlash, "backlash"}};
  static_assert(sizeof(Drive) == std::size(fields) * sizeof(std::optional<double>));
  for (const auto& [member, name] : fields) {
    int uses = 0;
    for (const DriveBlock& b : drive_blocks)
      for (std::size_t i = 0; i < b.arity; ++i)
        if (b.parameters[i].member == member) {
          EXPECT_EQ(b.parameters[i].field, name);
          ++uses;
        }
    EXPECT_GE(uses, 1) << name;
  }
}

TEST(DriveBlocks, ResolveDriveTurnsKIntoARateByEq19) {
  DriveRequest r;
  r.K = 8.0;
  r.deadzone = 0.1;
  const Expected<Drive> d = resolve_drive(r, -2.0, 2.0);  // rate = |H| K / T = 2 * 8 / 2
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->rate_limit, 8.0);
  EXPECT_EQ(d->deadzone, 0.1);
  EXPECT_FALSE(d->inverse.has_value());
  const Expected<Drive> zero = resolve_drive(r, 0.0, 2.0);
  EXPECT_EQ(zero.status(), Status::bad_height);
  EXPECT_EQ(zero.got(), 0.0);
  r.K = 1e300;  // |H| K / T overflows: the rate it would be
  const Expected<Drive> huge = resolve_drive(r, 1e10, 1e-3);
  EXPECT_EQ(huge.status(), Status::bad_rate_limit);
  EXPECT_EQ(huge.got(), inf);
  r.K.reset();  // without K the request is its Drive
  r.rate_limit = 3.0;
  EXPECT_EQ(resolve_drive(r, 0.0, 2.0)->rate_limit, 3.0);
  r.K = 8.0;  // K sets the rate limit: never silently over one given
  EXPECT_EQ(resolve_drive(r, -2.0, 2.0).status(), Status::K_with_rate_limit);
}
