// fuzz_streams: the real-time streams, sample by sample, on fuzzed configurations and samples.
//
// From the bytes: a mode, a shaper (design_shaper for every designable family, or custom impulses
// through Shaper::make), a grid placement, a dt, a chain (make_drive_chain with any of its six
// fields, or any sequence of up to 8 blocks: dead-zone, inverse dead-zone, saturation, asymmetric
// dead-zone, backlash, rate limiter, each through its make()),
// a plant, and up to 1024 samples (moderate values, or NaN, +-inf, +-0, subnormal, huge and raw
// bits), cut into chunks for ShaperStream::process. Everything is built with the non-throwing
// make() factories; a Status is an accepted outcome (the stage is then skipped).
//
// Two regimes, by the first byte: wild (odd): every parameter is Bytes::any() (edge cases, raw
// doubles); moderate (even): wn in [0.1, 100] rad/s, zeta in [0, 0.9], dt in [1e-4, 0.1] s,
// widths in [0, 2], limits in [0.05, 2], rates in [0.1, 100] /s, custom impulses t in [0, 2] s,
// a in [-2, 2]. In both the samples may be NaN or infinite.
//
// Checks:
//  - ShaperStream::process over the chunks (in place for some inputs) gives, bit for bit (NaN:
//    any NaN), what step() gives sample by sample on a second stream;
//  - ChainStream::step(u) against step(u, stage_out) on a second stream: both NaN or neither;
//    an infinity on either side must be the same infinity on the other; otherwise
//    |difference| <= 4e-15 max(1, |u|, |every stage output|), the maximum over this and every
//    earlier sample (a rate limiter holds its state, and the rounding of the largest value it
//    held): a few roundings of the largest magnitude involved, the promise of
//    tests/rt/test_chain_stream.cpp. Also
//    stage_out[last] == the returned value. The chain runs on the shaped samples. (Finding K2,
//    fixed: widths are at most 1e150, so no block overflows; tests/rt/test_chain_stream.cpp.)
//  - ChainStream::process over the chunks, in place, gives step(u)'s bits;
//  - the streams of fixed structure: FixedShaperStream<N> (for the realized count N <= 12) and,
//    where make() accepts the chain, LimiterChainStream give ShaperStream's and ChainStream's bits,
//    by step() and by process() over the chunks (the shaper in place where ShaperStream's is, else
//    out of place, through the block FIR); a refused chain is not_a_limiter_chain;
//  - ShaperStreamMulti, ChainStreamMulti, PlantStreamMulti (3 channels), the first two with a
//    shaper, a chain per channel, and PipelineMulti of the three: channel 0 gives the single
//    streams' bits;
//  - PlantStream (moderate regime, finite samples): each step equals SecondOrderPlant::advance
//    over dt from the stream's previous state, to 1e-12 of max(1, |x1| wn^2, |x2| wn, |u|);
//  - reset(): every stream, reset, gives its first outputs again bit for bit;
//  - no heap allocation from the first sample to the end of the reset check (this target
//    replaces the global operator new/delete with counting ones, as tests/rt/test_stream.cpp).
// Shapers whose longest delay exceeds 4096 samples (4x the longest input) are only realize()d,
// not streamed: a longer history is legal (up to 256 MiB), but zeroing it would dominate each run,
// and no sample would ever reach its delayed taps.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "counting_new.hpp"  // tests/: counts this thread's allocations
#include "fuzz_support.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/fixed_shaper_stream.hpp"
#include "posicast/rt/limiter_chain_stream.hpp"
#include "posicast/rt/mode.hpp"
#include "posicast/rt/multi_stream.hpp"
#include "posicast/rt/pipeline_multi.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/shaper_stream.hpp"

using namespace posicast;

namespace {

constexpr std::size_t kMaxSamples = 1024;
constexpr std::size_t kMaxDelay = 4 * kMaxSamples;

double sample(fuzz::Bytes& in, double prev) {
  const std::uint8_t sel = in.u8();
  if (sel < 160) return in.in(-3.0, 3.0);
  if (sel < 200) return prev;  // held: the common case of a command
  using L = std::numeric_limits<double>;
  switch (sel % 12) {
    case 0: return L::quiet_NaN();
    case 1: return L::infinity();
    case 2: return -L::infinity();
    case 3: return 0.0;
    case 4: return -0.0;
    case 5: return L::denorm_min();
    case 6: return L::max();
    case 7: return -L::max();
    case 8: return 1e150;
    case 9: return -1e-300;
    default: return in.raw();
  }
}

struct Config {
  bool wild = false;
  GridPlacement placement = GridPlacement::split;
  bool in_place = false;
  std::optional<Mode> mode;
  std::optional<Shaper> shaper;
  double dt = 0.01;
  std::optional<Chain> chain;
  std::optional<SecondOrderPlant> plant;
  std::vector<double> u;
  std::vector<std::size_t> chunks;
};

template <class B>
void add_block(Chain& c, double x) {
  if (Expected<B> b = B::make(x)) c.then(*b);
}

Config decode(fuzz::Bytes& in) {
  Config c;
  const std::uint8_t flags = in.u8();
  c.wild = flags & 1;
  c.placement = (flags & 2) ? GridPlacement::nearest : GridPlacement::split;
  c.in_place = flags & 4;
  const bool drive = flags & 8;
  const auto num = [&](double lo, double hi) { return c.wild ? in.any() : in.in(lo, hi); };
  const auto lnum = [&](double lo, double hi) { return c.wild ? in.any() : in.log_in(lo, hi); };

  const double wn = lnum(0.1, 100.0);
  const double zeta = num(0.0, 0.9);
  if (Expected<Mode> m = Mode::make(wn, zeta)) c.mode = *m;

  const auto types = designable_shaper_types();
  const std::size_t pick = in.u8() % (types.size() + 1);
  if (pick < types.size()) {
    if (c.mode)
      if (Expected<Shaper> s = design_shaper(types[pick], *c.mode)) c.shaper = *s;
  } else {
    std::vector<Impulse> imp;
    const int m = 1 + in.u8() % 8;
    for (int i = 0; i < m; ++i) {
      const double t = num(0.0, 2.0);
      imp.push_back({t, num(-2.0, 2.0)});
    }
    if (Expected<Shaper> s = Shaper::make(imp)) c.shaper = *s;
  }
  c.dt = lnum(1e-4, 0.1);

  if (drive) {
    const std::uint8_t which = in.u8();
    Drive d;
    if (which & 1) d.inverse = num(0.0, 2.0);
    if (which & 2) d.deadzone = num(0.0, 2.0);
    if (which & 4) d.rate_limit = lnum(0.1, 100.0);
    if (which & 8) d.saturation = num(0.05, 2.0);
    if (which & 16) d.deadzone_negative = num(0.0, 2.0);
    if (which & 32) d.backlash = num(0.0, 2.0);
    if (Expected<Chain> ch = make_drive_chain(d)) c.chain = *ch;
  } else {
    Chain ch;
    const int n = in.u8() % 9;
    for (int i = 0; i < n; ++i) {
      switch (in.u8() % 6) {
        case 0: add_block<DeadZone>(ch, num(0.0, 2.0)); break;
        case 1: add_block<InverseDeadZone>(ch, num(0.0, 2.0)); break;
        case 2: add_block<Saturation>(ch, num(0.05, 2.0)); break;
        case 3: {
          const double d_pos = num(0.0, 2.0);
          if (Expected<AsymmetricDeadZone> b = AsymmetricDeadZone::make(d_pos, num(0.0, 2.0))) ch.then(*b);
          break;
        }
        case 4: add_block<Backlash>(ch, num(0.0, 2.0)); break;
        default: add_block<RateLimiter>(ch, lnum(0.1, 100.0)); break;
      }
    }
    c.chain = ch;
  }

  const std::uint8_t pk = in.u8();
  if (c.mode) {
    if (pk % 3 == 0) c.plant = SecondOrderPlant::crane_payload(*c.mode);
    else if (pk % 3 == 1) c.plant = SecondOrderPlant::oscillator(*c.mode);
    else if (Expected<SecondOrderPlant> p = SecondOrderPlant::make(*c.mode, num(-2.0, 2.0), num(-2.0, 2.0)))
      c.plant = *p;
  }

  // Chunks for process(): sizes 1..256 (0: the rest), then the samples.
  const std::size_t n = std::min<std::size_t>(in.u16() % (kMaxSamples + 1), kMaxSamples);
  std::size_t covered = 0;
  while (covered < n) {
    std::size_t k = in.u8();
    if (k == 0 || covered + k > n) k = n - covered;
    c.chunks.push_back(k);
    covered += k;
  }
  double prev = 0.0;
  for (std::size_t k = 0; k < n; ++k) c.u.push_back(prev = sample(in, prev));
  return c;
}

void describe(const Config& c) {
  std::fprintf(stderr, "%s regime, placement %s%s, dt %.17g\n", c.wild ? "wild" : "moderate",
               c.placement == GridPlacement::split ? "split" : "nearest", c.in_place ? ", in place" : "", c.dt);
  if (c.mode) std::fprintf(stderr, "  mode wn %.17g zeta %.17g\n", c.mode->wn(), c.mode->zeta());
  if (c.shaper)
    for (const Impulse& p : c.shaper->impulses()) std::fprintf(stderr, "  impulse t %.17g a %.17g\n", p.t, p.a);
  if (c.chain) {
    for (const Block& b : c.chain->blocks()) {
      if (const AsymmetricDeadZone* a = std::get_if<AsymmetricDeadZone>(&b))
        std::fprintf(stderr, "  block %s %.17g %.17g\n", std::string(block_name(b)).c_str(), a->d_pos(), a->d_neg());
      else std::fprintf(stderr, "  block %s %.17g\n", std::string(block_name(b)).c_str(), block_parameter(b));
    }
  }
  for (std::size_t k = 0; k < c.u.size(); ++k) std::fprintf(stderr, "  u[%zu] = %a\n", k, c.u[k]);
}

// FixedShaperStream<N> for the N known at run time (1 .. kMaxFixedTaps; none beyond).
constexpr std::size_t kMaxFixedTaps = 12;
template <class Seq>
struct FixedStreams;
template <std::size_t... I>
struct FixedStreams<std::index_sequence<I...>> {
  using type = std::variant<std::monostate, FixedShaperStream<I + 1>...>;
  static type make(const Shaper& shaper, double dt, GridPlacement placement, std::size_t taps) {
    type v;
    (void)((taps == I + 1
                ? (v.template emplace<I + 1>(FixedShaperStream<I + 1>::make(shaper, dt, placement).value()), true)
                : false) ||
           ...);
    return v;
  }
};
using AnyFixedShaperStream = FixedStreams<std::make_index_sequence<kMaxFixedTaps>>;

fuzz::Margin chain_margin("ChainStream step(u) vs step(u, stage_out)"), plant_margin("PlantStream vs advance()");

// scale: the largest finite magnitude met so far (inputs and every stage output): a rate limiter
// carries its state, and with it the rounding of the largest value it held.
void check_chain_pair(double u, double y, double z, const double* stages, std::size_t nstages, std::size_t k,
                      double& scale) {
  FUZZ_CHECK(nstages == 0 || fuzz::same_bits(stages[nstages - 1], z),
             "sample %zu: step(u, stage_out) returned %a, its last stage %a", k, z, stages[nstages - 1]);
  if (std::isfinite(u)) scale = std::max(scale, std::abs(u));
  for (std::size_t i = 0; i < nstages; ++i)
    if (std::isfinite(stages[i])) scale = std::max(scale, std::abs(stages[i]));
  FUZZ_CHECK(std::isnan(y) == std::isnan(z),
             "sample %zu: u = %a: step(u) = %a, step(u, stage_out) = %a (NaN on one side)", k, u, y, z);
  if (std::isnan(y)) return;
  if (std::isinf(y) || std::isinf(z)) {
    FUZZ_CHECK(y == z, "sample %zu: u = %a: step(u) = %a, step(u, stage_out) = %a (an infinity on one side)", k, u, y,
               z);
    return;
  }
  chain_margin.record(std::abs(y - z), 4e-15 * scale);
  FUZZ_CHECK(std::abs(y - z) <= 4e-15 * scale,
             "sample %zu: u = %a: step(u) = %.17g, step(u, stage_out) = %.17g, diff %.3g > 4e-15 * %.3g", k, u, y, z,
             std::abs(y - z), scale);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  const Config c = decode(in);
  if (fuzz::verbose()) describe(c);
  const std::size_t n = c.u.size();

  // Construction may allocate: all of it before the counted loops.
  std::optional<ShaperStream> by_block, by_sample;
  if (c.shaper) {
    const Expected<ShaperStream::Taps> taps = ShaperStream::realize(*c.shaper, c.dt, c.placement);
    if (taps && (taps->delay.empty() || taps->delay.back() <= kMaxDelay)) {
      Expected<ShaperStream> a = ShaperStream::make(*c.shaper, c.dt, c.placement);
      Expected<ShaperStream> b = ShaperStream::make(*c.shaper, c.dt, c.placement);
      FUZZ_CHECK(a && b, "realize() accepted what make() refuses: %s", message(a ? b.status() : a.status()));
      by_block.emplace(*std::move(a));
      by_sample.emplace(*std::move(b));
    }
  }
  AnyFixedShaperStream::type fixed;
  if (by_sample) fixed = AnyFixedShaperStream::make(*c.shaper, c.dt, c.placement, by_sample->taps().delay.size());
  std::optional<ChainStream> fused, staged, chain_block;
  if (c.chain) {
    Expected<ChainStream> a = ChainStream::make(*c.chain, c.dt);
    Expected<ChainStream> b = ChainStream::make(*c.chain, c.dt);
    Expected<ChainStream> p = ChainStream::make(*c.chain, c.dt);
    if (a && b && p) {
      fused.emplace(*std::move(a));
      staged.emplace(*std::move(b));
      chain_block.emplace(*std::move(p));
      FUZZ_CHECK(staged->size() == c.chain->blocks().size(), "ChainStream size %zu, chain of %zu blocks",
                 staged->size(), c.chain->blocks().size());
    }
  }
  std::optional<LimiterChainStream> limiter;
  if (fused) {
    Expected<LimiterChainStream> a = LimiterChainStream::make(*c.chain, c.dt);
    FUZZ_CHECK(a || a.status() == Status::not_a_limiter_chain, "LimiterChainStream::make: %s", message(a.status()));
    if (a) limiter.emplace(*std::move(a));
  }
  std::optional<PlantStream> plant;
  if (c.plant)
    if (Expected<PlantStream> p = PlantStream::make(*c.plant, c.dt)) plant.emplace(*p);

  // The multi-channel streams, 3 channels: channel 0 carries the samples the single streams see,
  // the others different ones, so that a lane mixing into another shows in channel 0.
  constexpr std::size_t kLanes = 3;
  std::optional<ShaperStreamMulti> shaper_multi;
  if (by_block)
    if (Expected<ShaperStreamMulti> s = ShaperStreamMulti::make(*c.shaper, c.dt, kLanes, c.placement))
      shaper_multi.emplace(*std::move(s));
  std::optional<ChainStreamMulti> chain_multi;
  if (fused)
    if (Expected<ChainStreamMulti> s = ChainStreamMulti::make(*c.chain, c.dt, kLanes))
      chain_multi.emplace(*std::move(s));
  std::optional<PlantStreamMulti> plant_multi;
  if (plant)
    if (Expected<PlantStreamMulti> s = PlantStreamMulti::make(*c.plant, c.dt, kLanes))
      plant_multi.emplace(*std::move(s));
  // And one shaper, one chain per channel: channel 0 the fuzzed one, the others other kinds.
  std::optional<ShaperStreamMulti> shaper_own;
  if (by_block) {
    const Expected<Shaper> two = Shaper::make({{0.0, 0.5}, {3.0 * c.dt, 0.5}});  // refused for a dt near DBL_MAX
    const Shaper others[] = {*c.shaper, Shaper(), two ? *two : Shaper()};
    if (Expected<ShaperStreamMulti> s = ShaperStreamMulti::make(others, c.dt, c.placement))
      shaper_own.emplace(*std::move(s));
  }
  std::optional<ChainStreamMulti> chain_own;
  if (fused) {
    const Chain others[] = {*c.chain, Chain(), *c.chain};
    if (Expected<ChainStreamMulti> s = ChainStreamMulti::make(others, c.dt)) chain_own.emplace(*std::move(s));
  }
  // And the three composed, fused where they can be (PipelineMulti): channel 0 the plant's output
  // of the chain's of the shaper's, or the chain's without a plant.
  std::optional<PipelineMulti> pipeline;
  if (by_block && fused) {
    Expected<ShaperStreamMulti> s = ShaperStreamMulti::make(*c.shaper, c.dt, kLanes, c.placement);
    Expected<ChainStreamMulti> d = ChainStreamMulti::make(*c.chain, c.dt, kLanes);
    std::optional<PlantStreamMulti> g;
    if (plant)
      if (Expected<PlantStreamMulti> p = PlantStreamMulti::make(*c.plant, c.dt, kLanes)) g.emplace(*std::move(p));
    if (s && d && (!plant || g))
      if (Expected<PipelineMulti> p = PipelineMulti::make(*std::move(s), *std::move(d), std::move(g)))
        pipeline.emplace(*std::move(p));
  }
  std::vector<double> lanes(kLanes * n);

  std::vector<double> buf(c.u), shaped(n), driven(n), out(n);
  std::vector<double> stages(std::max<std::size_t>(1, c.chain ? c.chain->blocks().size() : 0));
  const bool check_plant = !c.wild && plant.has_value();

  const long before = posicast::test::allocations();

  // Shaper: process() over the chunks against step().
  if (by_block) {
    std::size_t k0 = 0;
    for (const std::size_t len : c.chunks) {
      if (c.in_place) {
        by_block->process(buf.data() + k0, buf.data() + k0, len);
      } else {
        by_block->process(c.u.data() + k0, buf.data() + k0, len);
      }
      k0 += len;
    }
    for (std::size_t k = 0; k < n; ++k) {
      shaped[k] = by_sample->step(c.u[k]);
      FUZZ_CHECK(fuzz::same_bits(buf[k], shaped[k]), "sample %zu: process() gives %a, step() %a (u = %a)", k, buf[k],
                 shaped[k], c.u[k]);
    }
  } else {
    std::copy(c.u.begin(), c.u.end(), shaped.begin());
  }

  // Chain: the fused path against the blocks one by one.
  if (fused) {
    double scale = 1.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double y = fused->step(shaped[k]);
      const double z = staged->step(shaped[k], stages.data());
      check_chain_pair(shaped[k], y, z, stages.data(), staged->size(), k, scale);
      driven[k] = y;
    }
  } else {
    std::copy(shaped.begin(), shaped.end(), driven.begin());
  }

  // Plant: each step against the exact propagation from the stream's own previous state.
  if (plant) {
    const double wn = c.plant->mode().wn();
    // state() is x = to_x z: its rounding grows with the condition number of z = T x, measured
    // in the units of the check below (x1 wn^2, x2 wn): about 1/(wn dt) when sampling fast,
    // e^{sigma dt} when Phi is near 0. The bound is 1e-12 or 128 eps kappa, whichever is larger,
    // times the largest of the state before and after the step and the input: the step's roundings
    // (its terms up to 4 |z| where Phi + I is used) and the two conversions, each amplified by up
    // to kappa, relative to the state the step starts from (over the corpus at most 5e-5 of the
    // bound since the previous state counts; a det(M) off by 1e-9 or a to_x entry off by 1e-7 is
    // caught). Past kappa = 1e3 (state() documented as that ill-conditioned) it is not checked.
    const PlantStream::Recurrence r = PlantStream::recurrence(*c.plant, c.dt).value();
    const double sx[2] = {wn * wn, wn};  // x^ = S x
    double a[2][2];                      // S to_x: z -> x^
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) a[i][j] = sx[i] * r.to_x[i][j];
    const double det_a = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    const auto norm1 = [](double p, double q, double u, double v) {
      return std::max(std::abs(p) + std::abs(u), std::abs(q) + std::abs(v));
    };
    const double kappa =
        norm1(a[0][0], a[0][1], a[1][0], a[1][1]) * norm1(a[1][1], -a[0][1], -a[1][0], a[0][0]) / std::abs(det_a);
    const double rel = std::max(1e-12, 128 * std::numeric_limits<double>::epsilon() * kappa);
    const bool conditioned = kappa <= 1e3;
    bool finite = true;
    for (std::size_t k = 0; k < n; ++k) {
      const PlantState x0 = plant->state();
      out[k] = plant->step(driven[k]);
      finite = finite && std::isfinite(driven[k]) && std::abs(driven[k]) < 1e6;
      if (!check_plant || !finite || !conditioned) continue;
      const PlantState want = c.plant->advance(x0, c.dt, driven[k], 0.0);
      const PlantState got = plant->state();
      // The step rounds relative to the state it starts from (z = T x0), and a heavily damped
      // plant can leave x1 far smaller than x0 (fuzz finding: x0 from an input of -8588, then 0).
      const double scale = std::max({1.0, std::abs(want.x1) * wn * wn, std::abs(want.x2) * wn,
                                     std::abs(x0.x1) * wn * wn, std::abs(x0.x2) * wn, std::abs(driven[k])});
      const double err = std::max(std::abs(got.x1 - want.x1) * wn * wn, std::abs(got.x2 - want.x2) * wn);
      plant_margin.record(err, rel * scale);
      FUZZ_CHECK(err <= rel * scale,
                 "sample %zu: PlantStream state (%.17g, %.17g), advance() (%.17g, %.17g): %.3g > %.3g * %.3g", k,
                 got.x1, got.x2, want.x1, want.x2, err, rel, scale);
    }
  }

  // Multi-channel: channel 0 gives the single streams' bits.
  const auto through = [&](auto& multi, const std::vector<double>& x, const std::vector<double>& want,
                           const char* what) {
    for (std::size_t k = 0; k < n; ++k) {
      lanes[k * kLanes] = x[k];
      lanes[k * kLanes + 1] = -x[k];
      lanes[k * kLanes + 2] = x[n - 1 - k];
    }
    multi.process(lanes.data(), lanes.data(), n);
    for (std::size_t k = 0; k < n; ++k)
      FUZZ_CHECK(fuzz::same_bits(lanes[k * kLanes], want[k]),
                 "%s, sample %zu: channel 0 gives %a, the single stream %a", what, k, lanes[k * kLanes], want[k]);
  };
  if (shaper_multi) through(*shaper_multi, c.u, shaped, "ShaperStreamMulti");
  if (chain_multi) through(*chain_multi, shaped, driven, "ChainStreamMulti");
  if (shaper_own) through(*shaper_own, c.u, shaped, "ShaperStreamMulti, a shaper per channel");
  if (chain_own) through(*chain_own, shaped, driven, "ChainStreamMulti, a chain per channel");
  if (chain_block) {                 // ChainStream::process over the chunks gives step()'s bits
    std::vector<double>& y = lanes;  // scratch: n <= lanes.size()
    std::size_t k0 = 0;
    for (const std::size_t len : c.chunks) {
      std::copy(shaped.begin() + static_cast<std::ptrdiff_t>(k0),
                shaped.begin() + static_cast<std::ptrdiff_t>(k0 + len), y.begin() + static_cast<std::ptrdiff_t>(k0));
      chain_block->process(y.data() + k0, y.data() + k0, len);  // in place
      k0 += len;
    }
    for (std::size_t k = 0; k < k0; ++k)
      FUZZ_CHECK(fuzz::same_bits(y[k], driven[k]), "ChainStream::process, sample %zu: %a, step() %a", k, y[k],
                 driven[k]);
  }
  // The streams of fixed structure: the general streams' bits, by step() and by process().
  const auto same_by_step_and_process = [&](auto& stream, const std::vector<double>& x, const std::vector<double>& want,
                                            bool in_place, const char* what) {
    for (std::size_t k = 0; k < n; ++k)
      FUZZ_CHECK(fuzz::same_bits(stream.step(x[k]), want[k]),
                 "%s, sample %zu: step() differs from the general stream's %a", what, k, want[k]);
    stream.reset();
    std::vector<double>& y = lanes;  // scratch: n <= lanes.size()
    std::copy(x.begin(), x.end(), y.begin());
    std::size_t k0 = 0;
    for (const std::size_t len : c.chunks) {
      stream.process((in_place ? y.data() : x.data()) + k0, y.data() + k0, len);  // out of place: the block FIR
      k0 += len;
    }
    for (std::size_t k = 0; k < k0; ++k)
      FUZZ_CHECK(fuzz::same_bits(y[k], want[k]), "%s::process, sample %zu: %a, the general stream %a", what, k, y[k],
                 want[k]);
  };
  std::visit(
      [&](auto& s) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(s)>, std::monostate>)
          same_by_step_and_process(s, c.u, shaped, c.in_place, "FixedShaperStream");
      },
      fixed);
  if (limiter) same_by_step_and_process(*limiter, shaped, driven, true, "LimiterChainStream");
  if (plant_multi) through(*plant_multi, driven, out, "PlantStreamMulti");
  if (pipeline)
    through(*pipeline, c.u, plant ? out : driven, pipeline->fused() ? "PipelineMulti, fused" : "PipelineMulti");

  // reset(): the first outputs again.
  const std::size_t m = std::min<std::size_t>(n, 64);
  if (by_sample) {
    by_sample->reset();
    for (std::size_t k = 0; k < m; ++k) {
      const double y = by_sample->step(c.u[k]);
      FUZZ_CHECK(fuzz::same_bits(y, shaped[k]), "after reset, shaper sample %zu: %a, first run %a", k, y, shaped[k]);
    }
  }
  if (fused) {
    fused->reset();
    staged->reset();
    for (std::size_t k = 0; k < m; ++k) {
      const double y = fused->step(shaped[k]);
      FUZZ_CHECK(fuzz::same_bits(y, driven[k]), "after reset, chain sample %zu: %a, first run %a", k, y, driven[k]);
      (void)staged->step(shaped[k], stages.data());
    }
  }
  if (plant) {
    plant->reset();
    for (std::size_t k = 0; k < m; ++k) {
      const double y = plant->step(driven[k]);
      FUZZ_CHECK(fuzz::same_bits(y, out[k]), "after reset, plant sample %zu: %a, first run %a", k, y, out[k]);
    }
  }

  const long after = posicast::test::allocations();
  FUZZ_CHECK(after == before, "%ld heap allocations in the sample loops (must be none)", after - before);
  return 0;
}
