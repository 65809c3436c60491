// The streams of fixed structure (FixedShaperStream<N>, LimiterChainStream) against the general
// ones they specialize: the same bits for every shaper family and tap layout, for every chain of
// the paper's kind, NaN / inf / -0 / huge samples included; their refusals; no allocation.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/fixed_shaper_stream.hpp"
#include "posicast/rt/limiter_chain_stream.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper_families.hpp"
#include "support.hpp"

#include "counting_new.hpp"  // this binary's allocations, counted

using namespace posicast;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// A staircase with ramps, and every awkward value a controller may feed: NaN, +-inf, -0, +-1e300,
// subnormals (fixed seed).
std::vector<double> hostile_command(std::size_t n) {
  std::vector<double> u(n);
  double level = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % 37 == 0) level = test::uniform(-1.5, 1.5);
    u[k] = level + (k % 5 == 0 ? 0.01 * test::uniform(-1.0, 1.0) : 0.0);
  }
  const double odd[] = {kNaN, kInf, -kInf, -0.0, 1e300, -1e300, 4.9e-324, -2.2e-308};
  for (std::size_t i = 0; i < std::size(odd); ++i) u[(i * 977 + 300) % n] = odd[i];
  return u;
}

// FixedShaperStream<N> against ShaperStream for one shaper: step by step, process() in pieces
// and in place, then reset() and the same again.
template <std::size_t N>
void expect_same_bits_as_shaper_stream(const Shaper& shaper, double dt, GridPlacement placement) {
  const std::vector<double> u = hostile_command(5000);
  ShaperStream general(shaper, dt, placement);
  FixedShaperStream<N> by_step(shaper, dt, placement);
  FixedShaperStream<N> by_block(shaper, dt, placement);
  ASSERT_EQ(by_step.delay_samples(), general.delay_samples());
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> block(u.size());
    by_block.process(u.data(), block.data(), 7);             // shorter than the delay: step()'s path
    by_block.process(u.data() + 7, block.data() + 7, 2993);  // longer: the FIR's
    std::copy(u.begin() + 3000, u.end(), block.begin() + 3000);
    by_block.process(block.data() + 3000, block.data() + 3000, u.size() - 3000);  // in place
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double want = general.step(u[k]);
      ASSERT_EQ(bits(by_step.step(u[k])), bits(want)) << N << " taps, pass " << pass << ", k = " << k;
      ASSERT_EQ(bits(block[k]), bits(want)) << N << " taps (process), pass " << pass << ", k = " << k;
    }
    general.reset();
    by_step.reset();
    by_block.reset();
  }
}

// Runs f.template operator()<N>() for the N (1 .. 24) known only at run time.
template <class F, std::size_t... I>
bool with_tap_count(std::size_t n, F&& f, std::index_sequence<I...>) {
  return ((n == I + 1 ? (f.template operator()<I + 1>(), true) : false) || ...);
}
template <class F>
bool with_tap_count(std::size_t n, F&& f) {
  return with_tap_count(n, std::forward<F>(f), std::make_index_sequence<24>{});
}
}  // namespace

TEST(FixedShaperStream, EveryFamilyAndTapLayoutGivesShaperStreamsBits) {
  const Mode m(3.0, 0.05);
  std::vector<Shaper> shapers;
  for (ShaperType type : designable_shaper_types()) {
    if (type == ShaperType::none) continue;                                             // no delayed tap: a gain
    shapers.push_back(designed_shaper(type, m, {.band_low = 0.8, .band_high = 1.25}));  // the band: si's
  }
  ASSERT_EQ(shapers.size(), designable_shaper_types().size() - 1);
  shapers.push_back(Shaper({{0.03, 0.25}, {0.2, 0.75}}));                            // no lead
  shapers.push_back(Shaper({{0.0, 0.2}, {0.05, 0.3}, {0.123, 0.25}, {0.3, 0.25}}));  // single, pair, single
  shapers.push_back(
      convolve(designed_shaper(ShaperType::zvd, m, {.order = 3}), zv_shaper(Mode(7.0, 0.1))));  // > 10 taps
  int ran = 0;
  for (const Shaper& s : shapers) {
    for (GridPlacement placement : {GridPlacement::split, GridPlacement::nearest}) {
      const std::size_t n = ShaperStream::realize(s, 0.01, placement)->delay.size();
      const bool done =
          with_tap_count(n, [&]<std::size_t N>() { expect_same_bits_as_shaper_stream<N>(s, 0.01, placement); });
      ASSERT_TRUE(done) << n << " delayed taps: outside the counts this test instantiates";
      if (HasFatalFailure()) return;
      ++ran;
    }
  }
  EXPECT_EQ(ran, 2 * static_cast<int>(shapers.size()));
}

TEST(FixedShaperStream, RefusesAnotherTapCountAndWhatShaperStreamRefuses) {
  const Shaper zv = zv_shaper(Mode(3.0, 0.05));
  ASSERT_EQ(ShaperStream::realize(zv, 0.01, GridPlacement::split)->delay.size(), 2u);
  EXPECT_TRUE(FixedShaperStream<2>::make(zv, 0.01).ok());
  const Expected<FixedShaperStream<3>> three = FixedShaperStream<3>::make(zv, 0.01);
  ASSERT_FALSE(three.ok());
  EXPECT_EQ(three.status(), Status::tap_count_mismatch);
  EXPECT_EQ(three.got(), 2.0);  // the realized count, for the message
  EXPECT_EQ(FixedShaperStream<1>::make(zv, 0.01).status(), Status::tap_count_mismatch);
  // Nearest placement puts the ZV's second impulse on one sample: one delayed tap.
  EXPECT_TRUE(FixedShaperStream<1>::make(zv, 0.01, GridPlacement::nearest).ok());
  EXPECT_EQ(FixedShaperStream<2>::make(zv, 0.0).status(), Status::bad_dt);
  EXPECT_EQ(FixedShaperStream<2>::make(zv, 1e-12).status(), Status::history_too_long);
  EXPECT_THROW(FixedShaperStream<4>(zv, 0.01), Error);
}

namespace {
// A random chain of the paper's kind: 0-3 odd static blocks, one rate limiter, 0-3 odd static
// blocks (widths 0 included: a block that does nothing is still a stage).
Chain random_limiter_chain() {
  const auto static_block = []() -> Block {
    const double pick = test::uniform(0.0, 3.0);
    const double w = test::uniform(0.0, 1.0) < 0.15 ? 0.0 : test::uniform(0.0, 0.4);
    if (pick < 1.0) return DeadZone(w);
    if (pick < 2.0) return InverseDeadZone(w);
    return Saturation(test::uniform(0.05, 2.0));
  };
  Chain c;
  for (int i = static_cast<int>(test::uniform(0.0, 4.0)); i > 0; --i) c.then(static_block());
  c.then(RateLimiter(test::uniform(0.1, 50.0)));
  for (int i = static_cast<int>(test::uniform(0.0, 4.0)); i > 0; --i) c.then(static_block());
  return c;
}
}  // namespace

TEST(LimiterChainStream, EveryChainOfThePapersKindGivesChainStreamsBits) {
  const std::vector<double> u = hostile_command(4000);
  for (int trial = 0; trial < 300; ++trial) {
    const Chain chain =
        trial == 0 ? drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0}) : random_limiter_chain();
    const double dt = test::uniform(1e-4, 0.05);
    ChainStream general(chain, dt);
    LimiterChainStream by_step(chain, dt);
    LimiterChainStream by_block(chain, dt);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<double> block(u);
      by_block.process(block.data(), block.data(), 1500);                       // in place
      by_block.process(u.data() + 1500, block.data() + 1500, u.size() - 1500);  // and not
      for (std::size_t k = 0; k < u.size(); ++k) {
        const double want = general.step(u[k]);
        ASSERT_EQ(bits(by_step.step(u[k])), bits(want)) << "trial " << trial << ", pass " << pass << ", k = " << k;
        ASSERT_EQ(bits(block[k]), bits(want)) << "trial " << trial << " (process), pass " << pass << ", k = " << k;
      }
      general.reset();
      by_step.reset();
      by_block.reset();
    }
  }
}

TEST(LimiterChainStream, RefusesEveryOtherChain) {
  const auto refused = [](const Chain& c) {
    return LimiterChainStream::make(c, 1e-3).status() == Status::not_a_limiter_chain;
  };
  EXPECT_TRUE(refused(Chain{}));
  EXPECT_TRUE(refused(drive_chain({.inverse = 0.1, .deadzone = 0.12})));  // no limiter
  EXPECT_TRUE(refused(Chain({RateLimiter(2.0), DeadZone(0.1), RateLimiter(5.0)})));
  EXPECT_TRUE(refused(drive_chain({.deadzone = 0.1, .rate_limit = 4.0, .deadzone_negative = 0.3})));
  EXPECT_TRUE(refused(drive_chain({.deadzone = 0.1, .rate_limit = 4.0, .backlash = 0.05})));
  EXPECT_EQ(LimiterChainStream::make(drive_chain({.rate_limit = 3.0}), 0.0).status(), Status::bad_dt);
  EXPECT_EQ(LimiterChainStream::make(drive_chain({.rate_limit = 3.0}), kNaN).status(), Status::bad_dt);
  EXPECT_TRUE(LimiterChainStream::make(drive_chain({.rate_limit = 3.0}), 1e-3).ok());
  EXPECT_THROW(LimiterChainStream(Chain{}, 1e-3), Error);
}

TEST(FixedStreams, TheBenchChainIsTheGeneralStreamsBitForBitAndAllocatesNothing) {
  // FixedShaperStream<2> -> LimiterChainStream -> PlantStream, as posicast-bench's
  // FixedChainStream runs it, against ShaperStream -> ChainStream -> PlantStream.
  const Mode m = Mode::from_hz(0.5, 0.05);
  const double dt = 1e-3;
  const Chain drive = drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0});
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(m);
  ShaperStream s(zv_shaper(m), dt);
  ChainStream c(drive, dt);
  PlantStream p(g, dt);
  FixedShaperStream<2> fs(zv_shaper(m), dt);
  LimiterChainStream fc(drive, dt);
  PlantStream fp(g, dt);
  std::vector<double> u = hostile_command(200'000), block(u.size());
  for (double& x : u) x = std::isfinite(x) && std::abs(x) < 2.0 ? x : 0.5;  // a plant's input stays finite
  const long before = test::allocations();
  int differ = 0;
  for (std::size_t k = 0; k < u.size(); ++k)
    differ += bits(p.step(c.step(s.step(u[k])))) != bits(fp.step(fc.step(fs.step(u[k]))));
  fs.reset();
  fc.reset();
  fs.process(u.data(), block.data(), u.size());
  fc.process(block.data(), block.data(), block.size());
  EXPECT_EQ(test::allocations() - before, 0);
  EXPECT_EQ(differ, 0);
  s.reset();
  c.reset();
  for (std::size_t k = 0; k < u.size(); ++k) ASSERT_EQ(bits(block[k]), bits(c.step(s.step(u[k])))) << k;
}
