#include "posicast/rt/chain_block.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

#include "cache_line.hpp"
#include "posicast/rt/detail/unrolled.hpp"
#include "slew8.hpp"

namespace posicast {

#if defined(POSICAST_SLEW_AVX512)
namespace {
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq")
using slew::M8;
using slew::V8;

// OddMap::operator() on 8 lanes: the same results, bit for bit, NaN included, in five operations:
// t = |x|; std::min(t + a, hi), which is (hi < t + a) ? hi : t + a, as vminpd(hi, t + a) gives it
// (its second operand where the first is not less, NaN included); then copysign onto x and the
// threshold's +0 in one vpternlogq (x's sign bit, the rest of the min's bits; zero where t <= z).
struct Map8 {
  V8 z, a, hi;
  explicit Map8(const OddMap& f) noexcept : z(slew::splat(f.z)), a(slew::splat(f.a)), hi(slew::splat(f.hi)) {}
  [[gnu::always_inline]] V8 operator()(V8 x) const noexcept {
    const M8 sign = M8{} + std::numeric_limits<long long>::min();
    const V8 t = reinterpret_cast<V8>(reinterpret_cast<M8>(x) & ~sign);
    const V8 g = __builtin_ia32_minpd512_mask(hi, t + a, hi, 0xFF, slew::kCurrentRounding);
    const auto above = __builtin_ia32_cmppd512_mask(t, z, slew::kNleUq, 0xFF, slew::kCurrentRounding);
    constexpr int kSelect = 0xCA;  // first ? second : third, bit by bit
    return reinterpret_cast<V8>(
        __builtin_ia32_pternlogq512_maskz(sign, reinterpret_cast<M8>(x), reinterpret_cast<M8>(g), kSelect, above));
  }
};

// ShaperStream's FIR with N delayed taps (its sum_delay, sum_gain order: detail::delayed_sum's
// even and odd chains), 8 samples at a time: the same operations lane by lane.
template <std::size_t N>
struct Fir8 {
  double lead;
  std::size_t d[N == 0 ? 1 : N];
  double g[N == 0 ? 1 : N];
  [[gnu::always_inline]] V8 operator()(const double* p) const noexcept {
    const auto tap = [&](std::size_t i) POSICAST_INLINE_LAMBDA { return g[i] * slew::load8(p - d[i]); };
    V8 r = V8{};
    if constexpr (N == 1) {
      r = tap(0);
    } else if constexpr (N >= 2) {
      V8 even = tap(0), odd = tap(1);
      for (std::size_t i = 2; i + 1 < N; i += 2) {
        even += tap(i);
        odd += tap(i + 1);
      }
      if constexpr (N % 2 != 0) even += tap(N - 1);
      r = even + odd;
    }
    return lead * slew::load8(p) + r;
  }
  double one(const double* p) const noexcept { return lead * *p + detail::delayed_sum(p, d, g, N); }
};

struct PaperDrive {  // a ChainStream plan of the paper's parts: head map, limiter, tail map, each if present
  const OddMap& head;
  const OddMap& tail;
  bool has_head, has_slew, has_tail;
  double step;
  double& y;  // the limiter's output
};

// One tile [in, in + m) through the shaper's FIR and the drive into x, each 8 samples through every
// stage in registers (step()'s bits: each stage's own operations in order), the next tile's
// command prefetched up to prefetch_end as it goes, and one join() of joins (if not null) before
// each part of kSegmentLength samples: the previous tile's joins, a chain of long double
// operations, run under this pass's vector work instead of stalling the plant's.
// HeadAndLimiter: the drive is a map and a limiter (the paper's inverse dead-zone and dead-zone
// before it), known at compile time; else f's flags say.
template <std::size_t N, bool HeadAndLimiter>
__attribute__((target("avx512f,avx512dq"))) void fused_pass(const Fir8<N>& taps, const PaperDrive& f, const double* in,
                                                            double* x, std::size_t m, const double* prefetch_end,
                                                            PlantBlock* joins) noexcept {
  // The plan copied into registers: x's stores may alias it, as far as the compiler knows.
  const Fir8<N> fir = taps;
  const Map8 head(f.head), tail(f.tail);
  const bool has_head = HeadAndLimiter || f.has_head, has_slew = HeadAndLimiter || f.has_slew;
  const bool has_tail = !HeadAndLimiter && f.has_tail;
  slew::Slew8 limiter(f.y, f.step);
  const auto fetch = [&](std::size_t i) POSICAST_INLINE_LAMBDA {
    // The next tile's command into L1, the one after into L2 (from memory it would not arrive in
    // time: whole chain 1.08 -> 1.05 ns, harness, best of 8).
    if (in + m + i < prefetch_end) __builtin_prefetch(in + m + i);
    if (in + m + ChainBlock::kTile + i < prefetch_end) __builtin_prefetch(in + m + ChainBlock::kTile + i, 0, 1);
  };
  const auto shaped = [&](std::size_t i) POSICAST_INLINE_LAMBDA { return has_head ? head(fir(in + i)) : fir(in + i); };
  const auto drive = [&](std::size_t i, V8 v) POSICAST_INLINE_LAMBDA {  // the limiter and the tail map, stored
    if (has_slew) {
      bool moved = false;
      v = limiter.run(v, x + i, moved);
    }
    slew::store8(x + i, has_tail ? tail(v) : v);
  };
  std::size_t k = 0;
  for (std::size_t part = 0; k + 8 <= m; part += PlantBlock::kSegmentLength) {
    if (joins != nullptr) joins->join();
    const std::size_t end = std::min(m, part + PlantBlock::kSegmentLength);
    for (; k + 16 <= end; k += 16) {  // two runs a step: at rest, one branch for both
      fetch(k), fetch(k + 8);
      const V8 v0 = shaped(k), v1 = shaped(k + 8);
      if (has_slew && limiter.rest2(v0, v1)) {
        slew::store8(x + k, has_tail ? tail(v0) : v0);
        slew::store8(x + k + 8, has_tail ? tail(v1) : v1);
        continue;
      }
      drive(k, v0);
      drive(k + 8, v1);
    }
    for (; k + 8 <= end; k += 8) fetch(k), drive(k, shaped(k));
  }
  double y = limiter.y();
  for (; k < m; ++k) {
    double u = fir.one(in + k);
    if (has_head) u = f.head(u);
    if (has_slew) slew::one(y, f.step, u);
    if (has_tail) u = f.tail(u);
    x[k] = u;
  }
  if (has_slew) f.y = y;
}
#pragma GCC pop_options
}  // namespace
#endif

bool ChainBlock::shape_and_drive_tile(const double* in, double* x, std::size_t m, const double* end,
                                      bool joins) noexcept {
#if defined(POSICAST_SLEW_AVX512)
  ChainStream::Plan& p = drive_.p_;
  const ShaperStream::Taps& t = shaper_.taps();
  if (!p.rest.empty() || !p.general.empty() || !slew::avx512()) return false;
  const PaperDrive f{p.head, p.tail, p.has_head, p.has_slew, p.has_tail, p.slew.max_step, p.slew.y};
  return detail::with_unrolled<detail::kUnrolledTaps>(t.sum_delay.size(), [&](auto n) POSICAST_INLINE_LAMBDA {
    if constexpr (detail::is_unrolled<decltype(n)>) {
      Fir8<n.value> fir{t.lead, {}, {}};
      for (std::size_t i = 0; i < n.value; ++i) fir.d[i] = t.sum_delay[i], fir.g[i] = t.sum_gain[i];
      PlantBlock* plant = joins ? &plant_ : nullptr;
      if (f.has_head && f.has_slew && !f.has_tail) fused_pass<n.value, true>(fir, f, in, x, m, end, plant);
      else fused_pass<n.value, false>(fir, f, in, x, m, end, plant);
      return true;
    } else {
      return false;
    }
  });
#else
  (void)in, (void)x, (void)m, (void)end, (void)joins;
  return false;
#endif
}

Expected<ChainBlock> ChainBlock::make(const Shaper& shaper, const Chain& drive, const SecondOrderPlant& plant,
                                      double dt, GridPlacement placement) {
  Expected<ShaperStream> s = ShaperStream::make(shaper, dt, placement);
  if (!s) return {s.status(), s.got()};
  Expected<ChainStream> c = ChainStream::make(drive, dt);
  if (!c) return {c.status(), c.got()};
  Expected<PlantBlock> p = PlantBlock::make(plant, dt);
  if (!p) return {p.status(), p.got()};
  return ChainBlock(*std::move(s), *std::move(c), *std::move(p));
}

void ChainBlock::process(const double* in, double* out, std::size_t n) noexcept {
  // An output past the cache is streamed (PlantBlock's non-temporal rows: no read for ownership of
  // the output's lines), from its first 64-byte boundary on; the samples before it go first as a
  // block of their own.
  const auto address = reinterpret_cast<std::uintptr_t>(out);
  if (n < kStreamFrom || in == out || address % sizeof(double) != 0) return run(in, out, n, Plant::stored);
  const std::size_t head = (64 - address % 64) % 64 / sizeof(double);
  run(in, out, head, Plant::stored);
  run(in + head, out + head, n - head, Plant::streamed);
}

void ChainBlock::shape_and_drive(const double* in, double* out, std::size_t n) noexcept {
  run(in, out, n, Plant::none);
}

void ChainBlock::run(const double* in, double* out, std::size_t n, Plant plant) noexcept {
  double* x = cache_line::aligned(scratch_.data());
  const bool streamed = plant == Plant::streamed;
  bool fused = false;         // whether the tile was shaped and driven in one pass (shape_and_drive_tile)
  double* pending = nullptr;  // where the plant's tile in flight (started, not finished) goes
  const auto own_fir = [&](std::size_t k, std::size_t m) noexcept {
    return fused = shape_and_drive_tile(in + k, x, m, in + n, pending != nullptr);
  };
  const auto drive_and_plant = [&](std::size_t k, std::size_t m) noexcept {
#if defined(__GNUC__)
    // A line of each 4 KiB page of the next tile's output fetched into L2, so that the page's
    // address translation is cached by the time its rows are streamed there: an output of 4 KiB
    // pages missed the TLB at every page's first non-temporal store (whole chain 1.057 -> 0.910
    // ns/sample, harness, best of 8; 2 tiles ahead 0.974).
    if (streamed)
      for (std::size_t j = k + m; j < std::min(n, k + 2 * m); j += 4096 / sizeof(double))
        __builtin_prefetch(out + j, 0, 1);
#endif
    // The next tile's command is fetched while this one is driven, so the shaper's pass over it
    // runs from cache (the hardware prefetcher alone left it waiting on memory: 2.12 -> 1.92 ns),
    // a part of it before each part of the drive (all of it at once stalled the drive while the
    // misses queued: 1.55 -> 1.40 ns). The fused pass prefetches as it goes.
    constexpr std::size_t part = 256;
    for (std::size_t c = 0; c < m && !fused; c += part) {
#if defined(__GNUC__)
      for (std::size_t j = k + m + c; j < std::min(n, k + m + c + part); j += 8) __builtin_prefetch(in + j);
#endif
      drive_.process(x + c, x + c, std::min(part, m - c));
    }
    if (pending != nullptr) plant_.finish(pending, streamed);  // its joins ran under the fused pass
    pending = nullptr;
    if (plant == Plant::none) {
      std::copy(x, x + m, out + k);
    } else if (fused && m == kTile) {  // the next fused pass runs this tile's joins
      plant_.start(x);
      pending = out + k;
    } else {
      plant_.process(x, out + k, m, streamed);
    }
    fused = false;
  };
  if (in != out) {
    shaper_.process_tiles(in, n, x, kTile, own_fir, drive_and_plant);
  } else {
    for (std::size_t k = 0; k < n; k += kTile) {  // each tile's input is gone once its output is written
      const std::size_t m = std::min(kTile, n - k);
      shaper_.process(in + k, x, m);
      drive_and_plant(k, m);
    }
  }
  if (pending != nullptr) plant_.finish(pending, streamed);
  if (streamed) PlantBlock::end_streaming();
}

void ChainBlock::reset() noexcept {
  shaper_.reset();
  drive_.reset();
  plant_.reset();
}

}  // namespace posicast
