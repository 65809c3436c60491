// The block paths against the per-sample streams: ShaperStream::process_tiles and
// ChainStream::process give step()'s bits (every shaper family, every drive block and chains of
// them, block sizes 1, odd, a tile's edges, the whole command, NaN / inf / -0 included for the
// drive), PlantBlock and ChainBlock are within their stated bound of PlantStream and of the exact
// ZOH response (10^7 samples of the bench's command), and none of them allocates in process().
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/rt/chain_block.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/plant_block.hpp"
#include "posicast/rt/shaper_families.hpp"
#include "posicast/rt/shaper_stream.hpp"
#include "support.hpp"

#include "counting_new.hpp"  // this binary's allocations, counted

using namespace posicast;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Held levels (so a rate limiter comes to rest), short ramps and a little noise (so it moves),
// fixed seed; `hostile` adds NaN, +-inf, -0, +-1e300 and subnormals.
std::vector<double> staircase(std::size_t n, bool hostile) {
  std::vector<double> u(n);
  double level = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % 97 == 0) level = test::uniform(-1.5, 1.5);
    const bool ramp = k % 97 > 80;
    u[k] = level + (ramp ? 0.004 * static_cast<double>(k % 97 - 80) : 0.0) +
           (k % 389 < 20 ? 1e-4 * test::uniform(-1.0, 1.0) : 0.0);
  }
  if (hostile) {
    const double odd[] = {kNaN, kInf, -kInf, -0.0, 1e300, -1e300, 4.9e-324, -2.2e-308, kNaN};
    for (std::size_t i = 0; i < std::size(odd); ++i) u[(i * 977 + 300) % n] = odd[i];
  }
  return u;
}

// The block sizes a caller may use, in turn over the command: 1, odd, a chunk's and a tile's
// edges, and the rest at once.
// (An array: a static vector would allocate on first use, inside a test's count of allocations.)
constexpr std::array<std::size_t, 14> kSizes{1, 7, 15, 16, 17, 511, 512, 513, 2047, 2048, 2049, 4095, 4097, 1};
// Runs f(k, m) over [0, n) in the pieces kSizes gives, then the rest in one.
template <class F>
void in_pieces(std::size_t n, F&& f) {
  std::size_t k = 0;
  for (std::size_t m : kSizes) {
    if (k + m > n) break;
    f(k, m);
    k += m;
  }
  if (k < n) f(k, n - k);
}

// Chains of every drive block: each alone, the paper's drive, everything at once, an asymmetric
// dead-zone with a backlash, and two rate limiters with maps between (the plan's further stages).
std::vector<Chain> chains(double dt) {
  std::vector<Chain> c;
  c.push_back(Chain{});
  c.push_back(Chain({DeadZone(0.1)}));
  c.push_back(Chain({InverseDeadZone(0.05)}));
  c.push_back(Chain({Saturation(0.9)}));
  c.push_back(Chain({AsymmetricDeadZone(0.1, 0.2)}));
  c.push_back(Chain({RateLimiter(0.5 / dt * 0.01)}));
  c.push_back(Chain({Backlash(0.05)}));
  c.push_back(drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0}));
  c.push_back(drive_chain({.inverse = 0.05, .deadzone = 0.1, .rate_limit = 2.0, .saturation = 1.2, .backlash = 0.02}));
  c.push_back(Chain({AsymmetricDeadZone(0.05, 0.1), RateLimiter(1.5), Backlash(0.03)}));
  c.push_back(Chain({DeadZone(0.02), RateLimiter(4.0), InverseDeadZone(0.01), RateLimiter(2.5), Saturation(1.0)}));
  return c;
}

std::vector<Shaper> every_family(const Mode& m) {
  std::vector<Shaper> s;
  for (ShaperType type : designable_shaper_types())
    s.push_back(designed_shaper(type, m, {.band_low = 0.8, .band_high = 1.25}));  // the band: si's
  return s;
}

// f(shaper, chain, what) for every family at m and every chain of chains(dt); what names them.
template <class F>
void every_family_and_chain(const Mode& m, double dt, F&& f) {
  for (const Shaper& s : every_family(m)) {
    int chain_index = 0;
    for (const Chain& chain : chains(dt))
      f(s, chain, std::to_string(s.impulses().size()) + " impulses, chain " + std::to_string(chain_index++));
  }
}
}  // namespace

namespace {
// ChainStream::process of the chain over u, in kSizes' pieces and in place, against step(): bit
// for bit (what names the case).
void expect_process_is_step_bits(const Chain& chain, double dt, const std::vector<double>& u, const std::string& what) {
  ChainStream by_step(chain, dt), by_block(chain, dt), in_place(chain, dt);
  std::vector<double> block(u.size()), same = u;
  in_pieces(u.size(), [&](std::size_t k, std::size_t m) {
    by_block.process(u.data() + k, block.data() + k, m);
    in_place.process(same.data() + k, same.data() + k, m);
  });
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double want = by_step.step(u[k]);
    ASSERT_EQ(bits(block[k]), bits(want)) << what << ", k = " << k;
    ASSERT_EQ(bits(same[k]), bits(want)) << what << " in place, k = " << k;
  }
}
}  // namespace

TEST(ChainStream, ProcessIsStepBitForBitForEveryChainAndBlockSize) {
  const double dt = 1e-2;
  const std::vector<double> u = staircase(20000, true);
  int chain_index = 0;
  for (const Chain& chain : chains(dt))
    expect_process_is_step_bits(chain, dt, u, "chain " + std::to_string(chain_index++));
}

// The limiter's ramps written from a vectorized check (ChainStream::process): step()'s bits where
// the steps round unevenly, a step of 1.5 or 0.5 ulps of 1 (ties, broken by the parity of the
// output: the increments alternate or stall), ramps through zero (a binade every few samples), to
// +-1e300 and from there by a step too small to move it, and long full-step ramps between levels.
TEST(ChainStream, RateLimiterRampsAreStepBitForBit) {
  const double dt = 1.0, ulp1 = std::ldexp(1.0, -52);
  const double steps[] = {1.5 * ulp1, 0.5 * ulp1, 3.0 * ulp1, 1e-3, 0.1, 1e290};
  std::vector<double> u(20000);
  for (std::size_t k = 0; k < u.size(); ++k) {
    const std::size_t level = k / 2500;
    u[k] = level % 4 == 0 ? 2.0 : level % 4 == 1 ? -3.0 : level % 4 == 2 ? 1e300 : -1e-300;
  }
  for (double s : steps) {
    ChainStream by_step(Chain({RateLimiter(s / dt)}), dt), by_block(Chain({RateLimiter(s / dt)}), dt);
    std::vector<double> block(u.size());
    by_block.process(u.data(), block.data(), u.size());
    std::size_t moved = 0;
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double want = by_step.step(u[k]);
      ASSERT_EQ(bits(block[k]), bits(want)) << "step " << s << ", k = " << k;
      moved += k > 0 && block[k] != block[k - 1];
    }
    EXPECT_GT(moved, u.size() / 2) << "step " << s;  // mostly ramps, not rests
  }
}

// The limiter's runs of 8 that are neither all at rest nor all a full-step ramp: a ramp that ends
// inside a run then rests, a rest then a ramp that starts inside one, a ramp that turns back, at
// every offset within a run, through ChainStream::process in blocks and in place; and a -0 output
// left by a run taken sample by sample, then held by NaN samples (its sign kept).
TEST(ChainStream, RateLimiterRunsThatRampAndRestInsideARunAreStepBitForBit) {
  const double s = 0.1;
  std::vector<double> u;
  for (std::size_t offset = 0; offset < 16; ++offset) {
    for (double steps : {2.5, 3.0, 7.25, 9.0, 17.5}) {
      u.insert(u.end(), 24 + offset, u.empty() ? 0.0 : u.back());  // at rest
      const double level = (u.back() > 0.0 ? -1.0 : 1.0) * steps * s;
      u.insert(u.end(), 40, level);  // a ramp to it, then at rest
      u.insert(u.end(), offset % 5, level + 0.5 * s);
      u.insert(u.end(), 3, -level);  // a turn back within a run
      u.insert(u.end(), 30, level);
    }
  }
  const double tail[] = {1.0,  -1.0, -0.0, -0.0, -0.0, -0.0, -0.0, -0.0, kNaN, kNaN, kNaN, kNaN,
                         kNaN, kNaN, kNaN, kNaN, kNaN, 0.05, -0.0, kNaN, -0.0, -0.0, -0.0, -0.0};
  for (std::size_t offset = 0; offset < 8; ++offset) {
    u.insert(u.end(), 8 + offset, 0.0);
    u.insert(u.end(), std::begin(tail), std::end(tail));
  }
  expect_process_is_step_bits(Chain({RateLimiter(s)}), 1.0, u, "limiter");
}

TEST(ShaperStream, ProcessTilesIsStepBitForBitForEveryFamily) {
  const Mode m(3.0, 0.05);
  const double dt = 0.01;
  const std::vector<double> u = staircase(12000, true);
  for (const Shaper& s : every_family(m)) {
    ShaperStream by_step(s, dt), by_tiles(s, dt);
    std::vector<double> got(u.size()), tile(300);
    in_pieces(u.size(), [&](std::size_t k, std::size_t m_) {
      by_tiles.process_tiles(u.data() + k, m_, tile.data(), tile.size(), [&](std::size_t i, std::size_t len) {
        std::copy(tile.begin(), tile.begin() + static_cast<std::ptrdiff_t>(len),
                  got.begin() + static_cast<std::ptrdiff_t>(k + i));
      });
    });
    for (std::size_t k = 0; k < u.size(); ++k)
      ASSERT_EQ(bits(got[k]), bits(by_step.step(u[k]))) << s.impulses().size() << " impulses, k = " << k;
  }
}

namespace {
// The exact ZOH response of the plant to the held samples u, in long double and in increment form
// (x <- x + (D x + Gamma u), D = Phi - I evaluated without cancellation), written here from the
// matrix exponential e^{A dt} = e^{-sigma dt} [cos(wd dt) I + sin(wd dt)/wd (A + sigma I)].
std::vector<double> exact_response(const Mode& m, double b1, double b0, double dt, const std::vector<double>& u) {
  using ld = long double;
  const ld sg = m.sigma(), wd = m.wd(), w2 = static_cast<ld>(m.wn()) * m.wn(), h = dt;
  const ld th = wd * h, e = std::exp(-sg * h), s = e * std::sin(th) / wd;
  const ld cm1 = std::expm1(-sg * h) * std::cos(th) - 2 * std::sin(th / 2) * std::sin(th / 2);  // e cos - 1
  const ld d00 = cm1 + s * sg, d01 = s, d10 = -s * w2, d11 = cm1 - s * sg;
  const ld g0 = -(cm1 + s * sg) / w2, g1 = s;  // Gamma = A^{-1} (Phi - I) [0; 1]
  std::vector<double> y(u.size());
  ld x1 = 0, x2 = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    y[k] = static_cast<double>(b0 * x1 + b1 * x2);
    const ld n1 = x1 + (d00 * x1 + d01 * x2 + g0 * u[k]);
    x2 = x2 + (d10 * x1 + d11 * x2 + g1 * u[k]);
    x1 = n1;
  }
  return y;
}

// max |a - b| / max |b|.
double relative_gap(const std::vector<double>& a, const std::vector<double>& b) {
  double gap = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    gap = std::max(gap, std::abs(a[k] - b[k]));
    scale = std::max(scale, std::abs(b[k]));
  }
  return gap / scale;
}

// The bench's command (bench/bench_main.cpp): levels in [-1, 1] each held 1..2000 samples.
std::vector<double> bench_command(std::size_t n) {
  std::vector<double> v;
  v.reserve(n);
  while (v.size() < n) {
    const double level = test::uniform(-1.0, 1.0);
    v.insert(v.end(), std::min(static_cast<std::size_t>(test::uniform(1.0, 2001.0)), n - v.size()), level);
  }
  return v;
}
}  // namespace

TEST(PlantBlock, Over1e7SamplesWithin1e12OfPlantStreamAndOfTheExactResponse) {
  // The bench's chain (ZV, inverse dead-zone, dead-zone, rate limiter) feeding its plant (eq. 15's
  // crane at 0.5 Hz, zeta 0.05) and the same plant undamped (zeta 0, where errors never decay).
  const double dt = 1e-3;
  const std::size_t n = 10'000'000;
  const Mode bench_mode = Mode::from_hz(0.5, 0.05);
  std::vector<double> drive = bench_command(n);
  ChainStream(drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0}), dt)
      .process(drive.data(), drive.data(), n);
  for (const Mode& m : {bench_mode, Mode::from_hz(0.5, 0.0)}) {
    const SecondOrderPlant g = SecondOrderPlant::crane_payload(m);
    PlantStream stream(g, dt);
    std::vector<double> by_step(n), by_block(n);
    for (std::size_t k = 0; k < n; ++k) by_step[k] = stream.step(drive[k]);
    PlantBlock block(g, dt);
    block.process(drive.data(), by_block.data(), n);
    const std::vector<double> exact = exact_response(m, 2.0 * m.sigma(), m.wn() * m.wn(), dt, drive);
    const double vs_stream = relative_gap(by_block, by_step), vs_exact = relative_gap(by_block, exact);
    std::printf("zeta %g: block vs stream %.2g, block vs exact %.2g, stream vs exact %.2g\n", m.zeta(), vs_stream,
                vs_exact, relative_gap(by_step, exact));
    EXPECT_LE(vs_stream, 1e-12);
    EXPECT_LE(vs_exact, 1e-12);
  }
}

TEST(PlantBlock, OneSampleAtATimeIsPlantStreamsBitsAndAnySplitIsWithinTheBound) {
  const double dt = 1e-3;
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(Mode::from_hz(2.0, 0.02));
  const std::vector<double> u = staircase(30000, false);
  PlantStream stream(g, dt);
  PlantBlock single(g, dt), pieces(g, dt), whole(g, dt);
  std::vector<double> want(u.size()), got(u.size()), all(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    want[k] = stream.step(u[k]);
    single.process(&u[k], &got[k], 1);
    ASSERT_EQ(bits(got[k]), bits(want[k])) << k;
  }
  in_pieces(u.size(), [&](std::size_t k, std::size_t m) { pieces.process(u.data() + k, got.data() + k, m); });
  whole.process(u.data(), all.data(), u.size());
  EXPECT_LE(relative_gap(got, want), 1e-14);
  EXPECT_LE(relative_gap(all, want), 1e-14);
  // Calls that end on a tile's edge carry the state in long double, as one call does: its bits.
  PlantBlock tiles(g, dt);
  std::vector<double> by_tiles(u.size());
  constexpr std::size_t tile = PlantBlock::kSegments * PlantBlock::kSegmentLength;
  for (std::size_t k = 0; k < u.size(); k += tile)
    tiles.process(u.data() + k, by_tiles.data() + k, std::min(tile, u.size() - k));
  EXPECT_EQ(by_tiles, all);
  std::vector<double> same = u;  // in place
  whole.reset();
  whole.process(same.data(), same.data(), same.size());
  EXPECT_EQ(same, all);
}

// For every family and chain, at every block size, in place and in one call: the shaper and drive
// (one fused pass over each tile where the drive is of the paper's parts, else stage by stage)
// give the streams' bits, NaN / inf / -0 included; the whole chain is within the plant's bound of
// the streams. Then the same on the bench's command and chain, and there process() is
// PlantBlock::process of the driven samples, bit for bit.
TEST(ChainBlock, EveryFamilyAndChainIsTheStreamsBitsToThePlantAndWithinItsBoundAtEveryBlockSize) {
  const Mode m(3.0, 0.05);
  const double dt = 0.01;
  const std::vector<double> u = staircase(12000, false), hostile = staircase(12000, true);
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(m);
  every_family_and_chain(m, dt, [&](const Shaper& s, const Chain& chain, const std::string& what) {
    ShaperStream ss(s, dt);
    ChainStream cs(chain, dt);
    PlantStream ps(g, dt);
    std::vector<double> want(u.size()), got(u.size()), same = u, driven(u.size()), driven_same = hostile;
    ChainBlock by_block(s, chain, g, dt), in_place(s, chain, g, dt), drive(s, chain, g, dt),
        drive_same(s, chain, g, dt);
    in_pieces(u.size(), [&](std::size_t k, std::size_t n) {
      by_block.process(u.data() + k, got.data() + k, n);
      in_place.process(same.data() + k, same.data() + k, n);
      drive.shape_and_drive(hostile.data() + k, driven.data() + k, n);
      drive_same.shape_and_drive(driven_same.data() + k, driven_same.data() + k, n);
    });
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double d = cs.step(ss.step(hostile[k]));
      ASSERT_EQ(bits(driven[k]), bits(d)) << what << ", k " << k;
      ASSERT_EQ(bits(driven_same[k]), bits(d)) << what << " in place, k " << k;
    }
    drive.reset();
    drive.shape_and_drive(hostile.data(), driven_same.data(), u.size());
    for (std::size_t k = 0; k < u.size(); ++k)
      ASSERT_EQ(bits(driven_same[k]), bits(driven[k])) << what << " in one call";
    ss.reset();
    cs.reset();
    for (std::size_t k = 0; k < u.size(); ++k) want[k] = ps.step(cs.step(ss.step(u[k])));
    ASSERT_LE(relative_gap(got, want), 1e-13) << what;
    ASSERT_LE(relative_gap(same, want), 1e-13) << what;
    by_block.reset();
    by_block.process(u.data(), got.data(), u.size());  // from rest again, in one call
    ASSERT_LE(relative_gap(got, want), 1e-13) << what;
  });
  const Mode bench_mode = Mode::from_hz(0.5, 0.05);
  const Chain drive = drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0});
  const std::vector<double> c = bench_command(400000);
  ShaperStream ss(zv_shaper(bench_mode), 1e-3);
  ChainStream cs(drive, 1e-3);
  ChainBlock block(zv_shaper(bench_mode), drive, SecondOrderPlant::crane_payload(bench_mode), 1e-3);
  std::vector<double> got(c.size());
  block.shape_and_drive(c.data(), got.data(), c.size());
  for (std::size_t k = 0; k < c.size(); ++k) ASSERT_EQ(bits(got[k]), bits(cs.step(ss.step(c[k])))) << "bench, k " << k;
  // And process() is PlantBlock::process over those samples, bit for bit (the same tiles: the
  // plant's joins run under the next tile's pass, the same operations).
  std::vector<double> y(c.size()), want(c.size());
  PlantBlock(SecondOrderPlant::crane_payload(bench_mode), 1e-3).process(got.data(), want.data(), got.size());
  block.reset();
  block.process(c.data(), y.data(), c.size());
  for (std::size_t k = 0; k < c.size(); ++k) ASSERT_EQ(bits(y[k]), bits(want[k])) << "bench's plant, k " << k;
}

// Past ChainBlock::kStreamFrom samples the output is streamed (non-temporal stores from its first
// 64-byte boundary): the same values as stored ones (PlantBlock's rows, bit for bit, at every
// alignment of out), and ChainBlock within the plant's bound of the streams at every alignment.
TEST(ChainBlock, LongBlocksStreamTheOutputWithTheSameValues) {
  const double dt = 1e-3;
  const Mode m = Mode::from_hz(0.5, 0.05);
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(m);
  const Chain drive = drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0});
  const std::size_t n = ChainBlock::kStreamFrom + 4099;
  const std::vector<double> u = bench_command(n);
  std::vector<double> want(n), driven(n);
  {
    ShaperStream ss(zv_shaper(m), dt);
    ChainStream cs(drive, dt);
    PlantStream ps(g, dt);
    for (std::size_t k = 0; k < n; ++k) {
      driven[k] = cs.step(ss.step(u[k]));
      want[k] = ps.step(driven[k]);
    }
  }
  std::vector<double> buffer(n + 16), stored(n);
  for (std::size_t offset : {0, 1, 3, 7, 8}) {
    double* out = buffer.data() + offset;
    PlantBlock streamed(g, dt), plain(g, dt);
    streamed.process(driven.data(), out, n, true);
    plain.process(driven.data(), stored.data(), n, false);
    for (std::size_t k = 0; k < n; ++k)
      ASSERT_EQ(bits(out[k]), bits(stored[k])) << "offset " << offset << ", k = " << k;
    ChainBlock block(zv_shaper(m), drive, g, dt);
    block.process(u.data(), out, n);
    EXPECT_LE(relative_gap(std::vector<double>(out, out + n), want), 1e-13) << "offset " << offset;
  }
}

TEST(ChainBlock, RefusesWhatItsStagesRefuse) {
  const Mode m(3.0, 0.05);
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(m);
  EXPECT_EQ(ChainBlock::make(zv_shaper(m), Chain{}, g, 0.0).status(), Status::bad_dt);
  EXPECT_EQ(ChainBlock::make(zv_shaper(m), Chain{}, g, 1e-12).status(), Status::history_too_long);
  EXPECT_EQ(PlantBlock::make(g, -1.0).status(), Status::bad_dt);
  EXPECT_THROW(ChainBlock(zv_shaper(m), Chain{}, g, kNaN), Error);
}

TEST(ChainBlock, ProcessAllocatesNothing) {
  const Mode m = Mode::from_hz(0.5, 0.05);
  const double dt = 1e-3;
  const std::vector<double> u = staircase(50000, false);
  std::vector<double> y(u.size()), same = u;
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(m);
  for (const Chain& chain : chains(dt)) {
    ChainBlock block(designed_shaper(ShaperType::zvd, m), chain, g, dt);
    ChainStream drive(chain, dt);
    PlantBlock plant(g, dt);
    const long before = test::allocations();
    in_pieces(u.size(), [&](std::size_t k, std::size_t n) { block.process(u.data() + k, y.data() + k, n); });
    block.process(same.data(), same.data(), same.size());
    block.shape_and_drive(u.data(), y.data(), u.size());
    drive.process(u.data(), y.data(), u.size());
    plant.process(u.data(), y.data(), u.size());
    block.reset();
    EXPECT_EQ(test::allocations(), before);
  }
}
