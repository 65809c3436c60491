// The per-sample chain: fused static maps against the blocks one by one, and the stream against
// the exact piecewise-linear path.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <type_traits>
#include <variant>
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
// A random chain: dead-zones, inverse dead-zones, saturations and (if limiters) rate limiters in
// any order, so that every kind may follow every other.
Chain random_chain(int n, bool limiters) {
  Chain c;
  for (int i = 0; i < n; ++i) {
    const double pick = test::uniform(0.0, limiters ? 4.0 : 3.0);
    const double p = test::uniform(0.0, 1.0);
    if (pick < 1.0) c.then(DeadZone(p));
    else if (pick < 2.0) c.then(InverseDeadZone(p));
    else if (pick < 3.0) c.then(Saturation(p + 0.05));
    else c.then(RateLimiter(test::uniform(0.5, 20.0)));
  }
  return c;
}

double one_by_one(const Chain& c, double x) {
  for (const Block& b : c.blocks())
    x = std::visit(
        [&](const auto& blk) -> double {
          if constexpr (requires { blk(x); }) return blk(x);
          else return x;  // the stateful blocks: not in the chains this is used for
        },
        b);
  return x;
}

// The maps of a chain's static blocks, in order.
std::vector<OddMap> maps_of(const Chain& c) {
  std::vector<OddMap> run;
  for (const Block& b : c.blocks())
    std::visit(
        [&](const auto& blk) {
          if constexpr (requires { OddMap::of(blk); }) run.push_back(OddMap::of(blk));
        },
        b);
  return run;
}

OddMap fused(const Chain& c) { return OddMap::fuse(maps_of(c)); }

// A random chain of the drive beyond the paper: every static kind including the asymmetric
// dead-zone, backlashes, and (if limiter) one rate limiter, with inverse dead-zones only before
// it (after a limiter, a sample that lands on a zero crossing takes the jump's value: see above).
Chain random_beyond_chain(int n, bool limiter) {
  Chain c;
  bool limited = false;
  const int at = limiter ? static_cast<int>(test::uniform(0.0, n)) : -1;
  for (int i = 0; i < n; ++i) {
    if (i == at) {
      c.then(RateLimiter(test::uniform(0.5, 20.0)));
      limited = true;
      continue;
    }
    const double pick = test::uniform(0.0, 5.0);
    const double p = test::uniform(0.0, 1.0);
    if (pick < 1.0) c.then(DeadZone(p));
    else if (pick < 2.0 && !limited) c.then(InverseDeadZone(p));
    else if (pick < 2.0) c.then(Saturation(p + 0.5));
    else if (pick < 3.0) c.then(Saturation(p + 0.05));
    else if (pick < 4.0) c.then(AsymmetricDeadZone(p, test::uniform(0.0, 1.0)));
    else c.then(Backlash(0.5 * p));
  }
  if (limiter && !limited) c.then(RateLimiter(test::uniform(0.5, 20.0)));
  return c;
}

// The static blocks of a chain (those with a pointwise call) as sign maps, in order.
std::vector<SignMap> sign_maps_of(const Chain& c) {
  std::vector<SignMap> run;
  for (const Block& b : c.blocks())
    std::visit(
        [&](const auto& blk) {
          using T = std::decay_t<decltype(blk)>;
          if constexpr (std::is_same_v<T, AsymmetricDeadZone>) run.push_back(SignMap::of(blk));
          else if constexpr (requires { OddMap::of(blk); }) run.push_back(SignMap::of(OddMap::of(blk)));
        },
        b);
  return run;
}

// A random run of static blocks, the asymmetric dead-zone among them.
Chain random_static_run(int n) {
  Chain c;
  for (int i = 0; i < n; ++i) {
    const double pick = test::uniform(0.0, 4.0);
    const double p = test::uniform(0.0, 1.0);
    if (pick < 1.0) c.then(DeadZone(p));
    else if (pick < 2.0) c.then(InverseDeadZone(p));
    else if (pick < 3.0) c.then(Saturation(p + 0.05));
    else c.then(AsymmetricDeadZone(p, test::uniform(0.0, 1.0)));
  }
  return c;
}
}  // namespace

TEST(SignMap, AnyRunWithAsymmetricDeadZonesFusesSideBySideUpToRounding) {
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    const Chain c = random_static_run(1 + i % 6);
    const SignMap m = SignMap::fuse(sign_maps_of(c));
    for (int j = 0; j < 200; ++j) {
      const double x = test::uniform(-4.0, 4.0);
      ASSERT_NEAR(m(x), one_by_one(c, x), 4e-15) << "chain " << i << " x=" << x;
      ++compared;
    }
    // The first ulps on either side of each side's threshold (placed exactly where the blocks stop
    // giving 0, by bisection; just past it the summed offsets may still round to 0 or an ulp).
    for (const double side : {1.0, -1.0}) {
      const double z = side > 0 ? m.pos.z : m.neg.z;
      if (!std::isfinite(z)) continue;
      double t = z;
      for (int k = 0; k < 6; ++k) t = std::nextafter(t, 0.0);
      for (int k = 0; k < 13; ++k, t = std::nextafter(t, 10.0)) {
        ASSERT_NEAR(m(side * t), one_by_one(c, side * t), 4e-15) << i << " " << side * t;
      }
    }
    ASSERT_EQ(m(0.0), 0.0);
    ASSERT_EQ(m(-0.0), 0.0);
    ASSERT_TRUE(std::isnan(m(std::nan(""))));
  }
  EXPECT_EQ(compared, 400000);
  // An asymmetric dead-zone of equal widths is the symmetric one's odd map on both sides.
  const SignMap eq = SignMap::of(AsymmetricDeadZone(0.3, 0.3));
  EXPECT_EQ(eq.pos.z, OddMap::of(DeadZone(0.3)).z);
  EXPECT_EQ(eq.neg.a, OddMap::of(DeadZone(0.3)).a);
  // Sides fuse independently: dead-zone (0.2, 0.5) then inverse 0.1: +0.3 -> 0.2, -0.3 -> 0.
  const SignMap two = SignMap::fuse(
      std::vector<SignMap>{SignMap::of(AsymmetricDeadZone(0.2, 0.5)), SignMap::of(OddMap::of(InverseDeadZone(0.1)))});
  EXPECT_DOUBLE_EQ(two(0.3), 0.2);
  EXPECT_EQ(two(-0.3), 0.0);
  EXPECT_DOUBLE_EQ(two(-0.7), -0.3);
}

TEST(ChainStream, BeyondThePaperFusedAgreesWithBlockByBlockAndWithTheExactPath) {
  // Held commands: without a limiter the stream is the exact output mid-sample; with one, at
  // t_k + dt (the limiter's held-input ramp, and a backlash after it sees an input monotone
  // between samples, where the play operator depends only on the end points). Measured worst
  // differences are printed.
  const double dt = 0.01;
  double worst_fused = 0.0, worst_exact = 0.0;
  int backlashes = 0;
  for (int i = 0; i < 400; ++i) {
    const bool limiter = i % 2 == 1;
    const Chain chain = random_beyond_chain(1 + i % 7, limiter);
    ChainStream fast(chain, dt);
    ChainStream staged(chain, dt);
    for (const Block& b : chain.blocks()) backlashes += std::holds_alternative<Backlash>(b);
    const auto [t, u] = test::random_staircase(600, 53, dt, 2.0);
    const PiecewiseLinear exact = exact_output(chain, PiecewiseLinear::from_samples(t, u, Interp::hold));
    std::vector<double> out(chain.blocks().size());
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double y = fast.step(u[k]);
      const double z = staged.step(u[k], out.data());
      ASSERT_EQ(z, out.back());
      ASSERT_NEAR(y, z, 4e-15) << "chain " << i << " k=" << k;
      worst_fused = std::max(worst_fused, std::abs(y - z));
      const double e = exact(limiter ? t[k] + dt : t[k] + dt / 2);
      ASSERT_NEAR(y, e, 1e-12) << "chain " << i << " k=" << k;
      worst_exact = std::max(worst_exact, std::abs(y - e));
    }
  }
  std::printf("held: fused vs staged %.3g, stream vs exact %.3g (%d backlashes)\n", worst_fused, worst_exact,
              backlashes);
  EXPECT_GT(backlashes, 200);
}

TEST(ChainStream, BeyondThePaperOnRampCommandsIsTheExactPathAtTheSamples) {
  // Linear commands through static blocks and backlashes: every block's input is monotone
  // between samples, so the per-sample play operator is the exact one at the samples.
  const double dt = 0.01;
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    const Chain chain = random_beyond_chain(1 + i % 7, false);
    ChainStream fast(chain, dt);
    std::vector<double> t, u;
    double level = 0.0, slope = 0.0;
    for (int k = 0; k < 800; ++k) {
      if (k % 37 == 0) slope = test::uniform(-3.0, 3.0);
      t.push_back(k * dt);
      u.push_back(level);
      level += slope * dt;
    }
    const PiecewiseLinear exact = exact_output(chain, PiecewiseLinear::from_samples(t, u, Interp::linear));
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double y = fast.step(u[k]);
      // At t = 0 the command is 0 and leaves it at once: the exact signal takes the value just
      // after (an inverse dead-zone's jump), the sample the value at 0. From the next sample on
      // the two agree (the play operator depends only on the end points of a monotone path).
      if (k == 0) continue;
      ASSERT_NEAR(y, exact(t[k]), 1e-12) << "chain " << i << " k=" << k;
      worst = std::max(worst, std::abs(y - exact(t[k])));
    }
  }
  std::printf("ramps: stream vs exact %.3g\n", worst);
}

TEST(ChainStream, BacklashHoldsInsideTheGapAndResets) {
  ChainStream s(Chain({Backlash(0.25)}), 0.01);
  // From rest (y = 0): inside the gap nothing moves; then pushed along at x - b; a reversal
  // holds while x travels 2b; then pulled along at x + b.
  const double in[] = {0.2, -0.25, 1.0, 0.9, 0.6, 0.5, 0.4, -1.0, -0.75, -0.5, -0.2};
  const double want[] = {0.0, 0.0, 0.75, 0.75, 0.75, 0.75, 0.65, -0.75, -0.75, -0.75, -0.45};
  for (std::size_t k = 0; k < std::size(in); ++k) ASSERT_DOUBLE_EQ(s.step(in[k]), want[k]) << k;
  EXPECT_DOUBLE_EQ(s.step(std::nan("")), -0.45);  // a NaN holds the output
  EXPECT_EQ(s.step(std::numeric_limits<double>::infinity()), std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.step(1.0), 1.25);  // and it comes back from an infinite input at the gap's side
  s.reset();
  EXPECT_EQ(s.step(0.2), 0.0);  // at rest again
  ChainStream zero(Chain({Backlash(0.0)}), 0.01);
  for (double x : {0.3, -0.0, -2.0, 1e300}) EXPECT_EQ(zero.step(x), x);
  EXPECT_FALSE(std::signbit(zero.step(-0.0)));
  // A general chain resets every stage, static and stateful.
  const Chain chain({InverseDeadZone(0.1), AsymmetricDeadZone(0.05, 0.2), RateLimiter(2.0), Backlash(0.1),
                     Saturation(0.8), RateLimiter(1.0), Backlash(0.05)});
  ChainStream a(chain, 0.01);
  ChainStream b(chain, 0.01);
  std::vector<double> out(chain.blocks().size());
  for (int k = 0; k < 500; ++k) a.step(std::sin(0.03 * k), k % 2 ? out.data() : nullptr);
  a.reset();
  for (int k = 0; k < 500; ++k) ASSERT_EQ(a.step(std::cos(0.02 * k)), b.step(std::cos(0.02 * k))) << k;
  // A NaN sample: the static blocks pass it on, the first stateful block holds where it was
  // (mid-ramp here: a NaN taken as the last valid input would move it on by 0.02), and the
  // blocks after it go on from that held, finite value; both paths alike.
  ChainStream f(chain, 0.01);
  ChainStream g(chain, 0.01);
  for (int k = 0; k < 10; ++k) f.step(0.3), g.step(0.3, out.data());
  const double first_limiter = out[2];
  const double held = f.step(std::nan(""));
  EXPECT_NEAR(held, g.step(std::nan(""), out.data()), 4e-15);
  EXPECT_TRUE(std::isnan(out[0]) && std::isnan(out[1]));  // before the first limiter
  EXPECT_EQ(out[2], first_limiter);
  for (std::size_t i = 3; i < out.size(); ++i) EXPECT_TRUE(std::isfinite(out[i])) << i;
}

TEST(ChainStream, BeyondThePaperWidestWidthsNeverOverflow) {
  const double inf = std::numeric_limits<double>::infinity();
  const double max = std::numeric_limits<double>::max();
  const double w = valid::max_width;
  EXPECT_EQ(AsymmetricDeadZone::make(1e151, 0.0).status(), Status::bad_deadzone_positive);
  EXPECT_EQ(AsymmetricDeadZone::make(0.0, -1.0).status(), Status::bad_deadzone_negative);
  EXPECT_EQ(Backlash::make(2e150).status(), Status::bad_backlash_width);
  const std::vector<Chain> chains = {
      Chain({InverseDeadZone(w), AsymmetricDeadZone(w, 0.0)}),
      Chain({AsymmetricDeadZone(0.0, w), InverseDeadZone(w), Backlash(w)}),
      Chain({InverseDeadZone(w), Backlash(w), AsymmetricDeadZone(w, w), Saturation(max)})};
  for (const Chain& chain : chains) {
    ChainStream fast(chain, 0.01);
    ChainStream staged(chain, 0.01);
    std::vector<double> out(chain.blocks().size());
    for (const double x : {-inf, -max, -1.7e308, -w, -0.5 * w, 0.0, 0.5 * w, w, 2.5 * w, 1.7e308, max, inf}) {
      const double a = fast.step(x);
      const double b = staged.step(x, out.data());
      if (std::isfinite(x)) {
        EXPECT_TRUE(std::isfinite(a) && std::isfinite(b)) << x << " -> " << a << ", " << b;
        EXPECT_NEAR(a, b, 4e-15 * std::max(std::abs(x), w)) << x;
      } else {
        EXPECT_EQ(a, b) << x;
      }
    }
  }
}

TEST(OddMap, IdentityAndComposition) {
  EXPECT_TRUE(OddMap{}.identity());
  EXPECT_FALSE(OddMap::of(DeadZone(0.1)).identity());
  EXPECT_TRUE(OddMap::of(DeadZone(0.0)).identity());
  // Saturation then a wider dead-zone: nothing gets through.
  const OddMap none = OddMap::of(Saturation(0.5)).then(OddMap::of(DeadZone(0.6)));
  for (double x : {0.1, 0.5, 3.0, -7.0, 1e300}) EXPECT_EQ(none(x), 0.0);
  // Dead-zone then inverse dead-zone of the same width: a jump from 0 to d at |x| = d.
  const OddMap jump = OddMap::of(DeadZone(0.3)).then(OddMap::of(InverseDeadZone(0.3)));
  EXPECT_EQ(jump(0.3), 0.0);
  EXPECT_EQ(jump(-0.2), 0.0);
  EXPECT_DOUBLE_EQ(jump(0.5), 0.5);
  EXPECT_DOUBLE_EQ(jump(-0.5), -0.5);
  EXPECT_TRUE(std::isnan(jump(std::nan(""))));
}

TEST(OddMap, FusedThresholdIsWhereTheBlocksStopGivingZero) {
  // then() alone would zero t <= 0.2 - (-0.1) = 0.30000000000000004 while the blocks zero
  // 0.1 + 0.2 - 0.1 - 0.2 <= 0: an ulp apart, which past the inverse dead-zone is a jump of 0.5.
  const std::vector<OddMap> run = {OddMap::of(DeadZone(0.1)), OddMap::of(DeadZone(0.2)),
                                   OddMap::of(InverseDeadZone(0.5))};
  const OddMap m = OddMap::fuse(run);
  const Chain chain({DeadZone(0.1), DeadZone(0.2), InverseDeadZone(0.5)});
  for (double x = 0.29999999999999993; x < 0.3000000000000001; x = std::nextafter(x, 1.0))
    for (double sx : {x, -x}) ASSERT_NEAR(m(sx), one_by_one(chain, sx), 4e-15) << sx;
  // And around the threshold of random runs: the first ulps on either side of z.
  for (int i = 0; i < 3000; ++i) {
    const Chain c = random_chain(2 + i % 5, false);
    const OddMap f = fused(c);
    if (!std::isfinite(f.z)) continue;
    double x = f.z;
    for (int k = 0; k < 6; ++k) x = std::nextafter(x, 0.0);
    for (int k = 0; k < 13; ++k, x = std::nextafter(x, 10.0))
      ASSERT_NEAR(f(x), one_by_one(c, x), 4e-15) << i << " " << x;
  }
}

TEST(OddMap, AnyRunOfStaticBlocksFusesToOneMapUpToRounding) {
  // The fused map differs from the blocks one by one only by the rounding of the summed offsets:
  // a few ulps of the largest magnitude involved (inputs and parameters are O(1) here).
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    const Chain c = random_chain(1 + i % 6, false);
    const OddMap m = fused(c);
    double last = -std::numeric_limits<double>::infinity();
    // The closed form alone agrees with the exact threshold to an ulp or so.
    OddMap closed;
    for (const OddMap& f : maps_of(c)) closed = closed.then(f);
    if (std::isfinite(m.z)) { ASSERT_NEAR(closed.z, m.z, 4e-16 * (1.0 + m.z)) << i; }
    std::vector<double> xs;
    for (int j = 0; j < 200; ++j) xs.push_back(test::uniform(-4.0, 4.0));
    std::sort(xs.begin(), xs.end());
    for (double x : xs) {
      ASSERT_NEAR(m(x), one_by_one(c, x), 4e-15) << "chain " << i << " x=" << x;
      ASSERT_EQ(m(-x), -m(x));  // odd
      ASSERT_GE(m(x), last);    // monotone
      last = m(x);
      ++compared;
    }
    ASSERT_EQ(m(0.0), 0.0);
  }
  EXPECT_EQ(compared, 400000);
}

TEST(ChainStream, FusedStepAgreesWithBlockByBlockAndWithTheExactPath) {
  const double dt = 0.01;
  for (int i = 0; i < 300; ++i) {
    const Chain chain = random_chain(1 + i % 7, true);
    ChainStream fast(chain, dt);
    ChainStream staged(chain, dt);
    ASSERT_EQ(staged.size(), chain.blocks().size());
    const auto [t, u] = test::random_staircase(600, 53, dt, 2.0);
    // Static blocks are pointwise, and one rate limiter's output is its exact ramp for the held
    // input sampled a step later (see the header): without a limiter the stream is the exact
    // output mid-sample, with one it is the exact output at t_k + dt. A second limiter sees
    // samples of a ramp instead of the ramp, so there only the two stream paths are compared.
    const PiecewiseLinear exact = exact_output(chain, PiecewiseLinear::from_samples(t, u, Interp::hold));
    int limiters = 0;
    for (const Block& b : chain.blocks()) limiters += std::holds_alternative<RateLimiter>(b);
    std::vector<double> out(chain.blocks().size());
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double y = fast.step(u[k]);
      const double z = staged.step(u[k], out.data());
      ASSERT_EQ(z, out.back());
      ASSERT_NEAR(y, z, 4e-15) << "chain " << i << " k=" << k;  // measured 6.7e-16
      if (limiters == 0) { ASSERT_NEAR(y, exact(t[k] + dt / 2), 4e-15) << "chain " << i << " k=" << k; }
      // (An inverse dead-zone after the limiter jumps where the ramp crosses zero; a sample that
      // lands on the crossing takes the value at it, the exact path the one just after.)
      const double te = t[k] + dt;
      const bool on_jump = std::abs(exact(te - 1e-9) - exact(te + 1e-9)) > 1e-6;
      // The limiter's ramp accumulates a rounding per sample: measured 2.3e-14 over 600 samples.
      if (limiters == 1 && !on_jump) { ASSERT_NEAR(y, exact(te), 1e-13) << "chain " << i << " k=" << k; }
    }
  }
}

TEST(ChainStream, ANanSampleHoldsEveryLimiterOnBothPaths) {
  for (const Chain& chain : {Chain({RateLimiter(1.0), RateLimiter(2.0)}), Chain({DeadZone(0.0), RateLimiter(1.0)}),
                             Chain({InverseDeadZone(0.1), RateLimiter(1.0), DeadZone(0.05)})}) {
    ChainStream fast(chain, 0.01);
    ChainStream staged(chain, 0.01);
    std::vector<double> out(chain.blocks().size());
    double before = 0.0;
    for (int k = 0; k < 10; ++k) before = fast.step(0.3), staged.step(0.3, out.data());
    // Mid-ramp (the first limiter at 0.10 of its way to 0.3+), the NaN sample leaves every limiter
    // where it was: the output stays the one before on both paths (a NaN taken as the last valid
    // input would move it on by 0.01), and the ramp to the next input goes on from there.
    EXPECT_EQ(fast.step(std::nan("")), before);
    EXPECT_EQ(staged.step(std::nan(""), out.data()), before);
    for (int k = 0; k < 5; ++k) {
      const double y = fast.step(1.0);
      ASSERT_NEAR(y, staged.step(1.0, out.data()), 1e-15);
      ASSERT_NEAR(y, before + 0.01 * (k + 1), 1e-12);  // the first limiter's ramp from where it was held
    }
  }
}

TEST(ChainStream, WidestDeadZonesNeverOverflowAndAgreeOnBothPaths) {
  // Fuzz finding K2 (tests/fuzz/README.md): an inverse dead-zone of 1e300 then a dead-zone of
  // 1e300 gave inf block by block at u = DBL_MAX and DBL_MAX fused. Widths are now at most
  // valid::max_width = 1e150, below half an ulp of DBL_MAX: a finite input stays finite through
  // any run of such blocks, and both paths agree.
  EXPECT_EQ(DeadZone::make(1e300).status(), Status::bad_deadzone_width);
  EXPECT_EQ(make_drive_chain({.inverse = 1e300, .deadzone = 1e300}).status(), Status::bad_inverse_width);
  EXPECT_TRUE(DeadZone::make(valid::max_width).ok());
  const double inf = std::numeric_limits<double>::infinity();
  const double max = std::numeric_limits<double>::max();
  const double w = valid::max_width;
  const std::vector<Chain> chains = {Chain({InverseDeadZone(w), DeadZone(w)}), Chain({DeadZone(w), InverseDeadZone(w)}),
                                     Chain({InverseDeadZone(w), InverseDeadZone(w), DeadZone(w)}),
                                     Chain({DeadZone(w), DeadZone(w), Saturation(max)})};
  for (const Chain& chain : chains) {
    ChainStream fast(chain, 0.01);
    ChainStream staged(chain, 0.01);
    double out[3];
    for (const double x : {-inf, -max, -1.7e308, -w, -0.5 * w, 0.0, 0.5 * w, w, 2.5 * w, 1.7e308, max, inf}) {
      const double a = fast.step(x);
      const double b = staged.step(x, out);
      if (std::isfinite(x)) {
        EXPECT_TRUE(std::isfinite(a) && std::isfinite(b)) << x << " -> " << a << ", " << b;
        EXPECT_NEAR(a, b, 4e-15 * std::max(std::abs(x), w)) << x;
      } else {
        EXPECT_EQ(a, b) << x;
      }
    }
  }
}

TEST(ChainStream, ResetStartsOverFromRest) {
  const Chain chain({InverseDeadZone(0.1), RateLimiter(2.0), DeadZone(0.05), RateLimiter(1.0), Saturation(0.8)});
  ChainStream a(chain, 0.01);
  ChainStream b(chain, 0.01);
  for (int k = 0; k < 500; ++k) a.step(std::sin(0.03 * k));
  a.reset();
  for (int k = 0; k < 500; ++k) ASSERT_EQ(a.step(std::cos(0.02 * k)), b.step(std::cos(0.02 * k))) << k;
  EXPECT_THROW(ChainStream(chain, 0.0), Error);
}

TEST(ChainStream, ProcessGivesStepsBitsForEveryPlanInPlaceOrNot) {
  // Every combination of the paper's parts (static maps before, a limiter, maps after), the
  // chains with more limiters or sign-keeping blocks (their loop of step()), NaN samples included.
  const std::vector<Chain> chains = {
      drive_chain({}),
      drive_chain({.deadzone = 0.2}),
      drive_chain({.rate_limit = 3.0}),
      drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0}),
      Chain({RateLimiter::make(2.0).value(), DeadZone::make(0.1).value()}),
      Chain({DeadZone::make(0.1).value(), RateLimiter::make(2.0).value(), Saturation::make(0.5).value()}),
      Chain({RateLimiter::make(2.0).value(), RateLimiter::make(5.0).value()}),
      drive_chain({.deadzone = 0.1, .rate_limit = 4.0, .deadzone_negative = 0.3}),
      drive_chain({.deadzone = 0.1, .backlash = 0.05})};
  std::vector<double> u(3000);
  for (std::size_t k = 0; k < u.size(); ++k)
    u[k] = k % 211 == 5 ? std::numeric_limits<double>::quiet_NaN() : std::sin(0.013 * static_cast<double>(k)) * 1.3;
  for (const Chain& chain : chains) {
    ChainStream by_step(chain, 1e-2), by_block(chain, 1e-2);
    std::vector<double> want(u.size()), got(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) want[k] = by_step.step(u[k]);
    by_block.process(u.data(), got.data(), 1000);  // in pieces: the state carries over
    std::copy(u.begin() + 1000, u.end(), got.begin() + 1000);
    by_block.process(got.data() + 1000, got.data() + 1000, u.size() - 1000);  // and in place
    for (std::size_t k = 0; k < u.size(); ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(want[k]), std::bit_cast<std::uint64_t>(got[k])) << k;
  }
}
