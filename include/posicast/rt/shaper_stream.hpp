#pragma once
// Real-time shaping filter: one call per sample at a fixed dt.
// Contract: dt in s, > 0; the shaper's impulses are placed on the grid t = k dt (GridPlacement).
// Construction allocates the history (a power of two above the longest delay, twice), at most
// max_history_bytes (Status::history_too_long beyond, before anything is allocated); step(),
// process() and reset() are noexcept
// and allocation-free, O(taps) per sample. One stream per thread: no internal locking.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <utility>
#include <vector>

#include "posicast/rt/shaper.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace detail {
// sum_i g[i] w[-d[i]] over n delayed taps, in the one order that step() and the block FIR share,
// so that both give the same bits, as long as the caller's compiler does not fuse a * b + c into
// one rounding where the library's did not (GCC and Clang do whenever the target has FMA, in
// -std=c++NN too: build with -ffp-contract=off, or without FMA, to keep the promise).
// One tap alone; from 2 on, the even and the odd positions each in order, then even + odd: two
// independent chains, so a sample of a long shaper waits on half as many dependent additions.
// The positions are realize()'s order (Taps::sum_delay): each pair of adjacent delays (d, d + 1)
// first, at positions (2j, 2j + 1), so that step() can do a pair as one 2-wide multiply and add
// (paired_sum, lane by lane the same operations, hence the same bits).
// Called with a constant n, it unrolls: step() and the block FIR do that for 0 to kUnrolledTaps.
inline double delayed_sum(const double* w, const std::size_t* d, const double* g, std::size_t n) noexcept {
  const auto tap = [w, d, g](std::size_t i) { return g[i] * w[-static_cast<std::ptrdiff_t>(d[i])]; };
  if (n < 2) return n == 0 ? 0.0 : tap(0);
  double even = tap(0);
  double odd = tap(1);
  for (std::size_t i = 2; i + 1 < n; i += 2) {
    even += tap(i);
    odd += tap(i + 1);
  }
  if (n % 2 != 0) even += tap(n - 1);
  return even + odd;
}
// The delayed-tap counts that step() and the block FIR unroll (a 5-impulse shaper split on the
// grid has up to 10), and the pair counts that step() unrolls.
inline constexpr std::size_t kUnrolledTaps = 10;
inline constexpr std::size_t kUnrolledPairs = 5;

#if defined(__GNUC__)
#define POSICAST_PAIRED_TAPS 1
using Vec2 = double __attribute__((vector_size(16)));  // GCC/Clang vector extension: one SSE2 register
#else
#define POSICAST_PAIRED_TAPS 0
struct alignas(16) Vec2 {
  double lane[2];
};
#endif
// Positions 2j and 2j + 1 of the sum, delays d and d + 1, as one 16-byte load from w + offset
// (offset = -(d + 1)): {w[-(d + 1)], w[-d]}, so gain = {g[2j + 1], g[2j]}: lane 0 is the odd
// chain, lane 1 the even one.
struct TapPair {
  Vec2 gain;
  std::ptrdiff_t offset;
};

#if POSICAST_PAIRED_TAPS
inline Vec2 load2(const double* p) noexcept {  // unaligned: the history is 8-byte aligned
  Vec2 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
// delayed_sum over np pairs (np >= 1) then s single taps at delays d, gains g (positions 2 np
// on): the pairs in a 2-wide accumulator {odd, even}, the singles continuing the two chains.
inline Vec2 pair_sum(const double* w, const TapPair* p, std::size_t np) noexcept {
  Vec2 acc = p[0].gain * load2(w + p[0].offset);
  for (std::size_t j = 1; j < np; ++j) acc += p[j].gain * load2(w + p[j].offset);
  return acc;
}
inline double paired_sum(const double* w, const TapPair* p, std::size_t np, const std::size_t* d, const double* g,
                         std::size_t s) noexcept {
  const Vec2 acc = pair_sum(w, p, np);
  double even = acc[1];
  double odd = acc[0];
  const auto tap = [w, d, g](std::size_t i) { return g[i] * w[-static_cast<std::ptrdiff_t>(d[i])]; };
  for (std::size_t i = 0; i + 1 < s; i += 2) {
    even += tap(i);
    odd += tap(i + 1);
  }
  if (s % 2 != 0) even += tap(s - 1);
  return even + odd;
}
// Only pairs (the usual split placement: every impulse off the grid): even + odd.
inline double paired_sum(const double* w, const TapPair* p, std::size_t np) noexcept {
  const Vec2 acc = pair_sum(w, p, np);
  return acc[1] + acc[0];
}
#endif

// The history of a shaper stream: u_k stored twice, at head and head + size (a power of two above
// the longest delay), so that the last size samples are always one contiguous window: push()
// returns w with w[-d] = u_{k-d} for 0 <= d < size, no wrap-around masks. Construction allocates
// 2 size doubles (zeros); push() and reset() are noexcept and allocation-free.
class History {
 public:
  explicit History(std::size_t longest_delay) : size_(std::bit_ceil(longest_delay + 1)), h_(2 * size_, 0.0) {}
  POSICAST_SAMPLE_INLINE const double* push(double u) noexcept {
    double* h = h_.data();
    h[head_] = u;
    h[head_ + size_] = u;
    const double* w = h + head_ + size_;
    head_ = (head_ + 1) & (size_ - 1);
    return w;
  }
  void reset() noexcept {
    for (double& x : h_) x = 0.0;
    head_ = 0;
  }

 private:
  std::size_t size_;
  std::vector<double> h_;
  std::size_t head_ = 0;
};

// out[k] = lead in[k] + delayed_sum(in + k, d, g, taps) for k in [k0, k1), every k - d[i] >= 0:
// the block FIR of the streams' process() (vectorized; an AVX2 clone chosen at run time on x86).
void fir(const double* in, double* out, std::size_t k0, std::size_t k1, double lead, const std::size_t* d,
         const double* g, std::size_t taps) noexcept;

// A shaper stream's process(): the first max_delay samples (and every sample of an in-place
// call) through its step(), the rest as fir() over the input, then the history refilled with the
// last inputs as step() would have left it. The same bits as a loop of step(); in may be out.
template <class Step>
void shape_buffer(Step&& step, History& history, const double* in, double* out, std::size_t n, std::size_t max_delay,
                  double lead, const std::size_t* d, const double* g, std::size_t taps) noexcept {
  if (in == out || n <= max_delay) {
    for (std::size_t k = 0; k < n; ++k) out[k] = step(in[k]);
    return;
  }
  for (std::size_t k = 0; k < max_delay; ++k) out[k] = step(in[k]);
  fir(in, out, max_delay, n, lead, d, g, taps);
  for (std::size_t k = n - std::min(n - max_delay, max_delay + 1); k < n; ++k) history.push(in[k]);
}
}  // namespace detail

class ShaperStream {
 public:
  // The shaper realized on the grid of step dt: y_k = lead u_k + sum_i gain[i] u_{k - delay[i]}.
  struct Taps {
    Shaper realized;
    double dt = 0.0;
    double lead = 0.0;               // the gain of the undelayed tap (0 if there is none)
    std::vector<std::size_t> delay;  // the delayed taps, in samples (>= 1), increasing
    std::vector<double> gain;
    // The same taps in the order step() and process() sum them (detail::delayed_sum): each pair
    // of adjacent delays (d, d + 1) first, taken from the shortest delay up, then the others,
    // increasing; and the pairs (the first 2 pairs.size() positions) as step() loads them.
    std::vector<std::size_t> sum_delay;
    std::vector<double> sum_gain;
    std::vector<detail::TapPair> pairs;
  };
  static constexpr std::size_t max_history_bytes = std::size_t{256} << 20;  // 2^24 samples of delay
  // Status::bad_dt, or history_too_long when the history would exceed max_history_bytes.
  static Expected<Taps> realize(const Shaper& shaper, double dt, GridPlacement placement);

  // The non-throwing factory: the stream, or why not.
  static Expected<ShaperStream> make(const Shaper& shaper, double dt, GridPlacement placement = GridPlacement::split);
#if defined(__cpp_exceptions)
  // Throws Error where make() gives a Status.
  ShaperStream(const Shaper& shaper, double dt, GridPlacement placement = GridPlacement::split)
      : ShaperStream(realize(shaper, dt, placement).value()) {}
#endif

  // Feeds sample u_k (held over [t_k, t_k + dt)) and returns the shaped sample y_k. The new
  // sample enters through lead alone, so its path to the output is one multiply and one add.
  POSICAST_SAMPLE_INLINE double step(double u) noexcept {  // it runs once per sample
    const double* w = history_.push(u);
    const std::size_t* d = taps_.sum_delay.data();
    const double* g = taps_.sum_gain.data();
    const std::size_t n = taps_.sum_delay.size();
    double r;
    switch (kind_) {  // one jump to the form of this stream's taps, chosen at construction
      case 0: r = detail::delayed_sum(w, d, g, 0); break;  // only single taps: the common sizes unrolled
      case 1: r = detail::delayed_sum(w, d, g, 1); break;
      case 2: r = detail::delayed_sum(w, d, g, 2); break;
      case 3: r = detail::delayed_sum(w, d, g, 3); break;
      case 4: r = detail::delayed_sum(w, d, g, 4); break;
      case 5: r = detail::delayed_sum(w, d, g, 5); break;
      case 6: r = detail::delayed_sum(w, d, g, 6); break;
      case 7: r = detail::delayed_sum(w, d, g, 7); break;
      case 8: r = detail::delayed_sum(w, d, g, 8); break;
      case 9: r = detail::delayed_sum(w, d, g, 9); break;
      case 10: r = detail::delayed_sum(w, d, g, 10); break;
#if POSICAST_PAIRED_TAPS
      // Each pair of adjacent delays as one 16-byte load and one 2-wide multiply and add: half
      // the loads and FP operations of two scalar taps (the gains and offsets are reloaded every
      // sample: the history stores may alias them, as far as the compiler knows).
      case 12:
        r = detail::paired_sum(w, taps_.pairs.data(), 2);
        break;  // only pairs: 2 to 5 unrolled (one alone: case 2)
      case 13: r = detail::paired_sum(w, taps_.pairs.data(), 3); break;
      case 14: r = detail::paired_sum(w, taps_.pairs.data(), 4); break;
      case 15: r = detail::paired_sum(w, taps_.pairs.data(), 5); break;
      case 16: {  // pairs and single taps, any number
        const std::size_t np = taps_.pairs.size();
        r = detail::paired_sum(w, taps_.pairs.data(), np, d + 2 * np, g + 2 * np, n - 2 * np);
        break;
      }
#endif
      default: r = detail::delayed_sum(w, d, g, n); break;
    }
    return taps_.lead * u + r;
  }
  // Shapes a whole buffer in place of a loop of step(); in and out may be the same buffer.
  void process(const double* in, double* out, std::size_t n) noexcept;
  void reset() noexcept;

  // The impulses actually applied; residual_vibration(realized(), mode) is what the grid leaves.
  const Shaper& realized() const noexcept { return taps_.realized; }
  double dt() const noexcept { return taps_.dt; }
  std::size_t delay_samples() const noexcept { return taps_.delay.empty() ? 0 : taps_.delay.back(); }
  // The taps step() applies (lead, delay, gain): what a PLC table holds (the C interface reads them).
  const Taps& taps() const noexcept { return taps_; }

 private:
  // Only copies and allocates (the taps come from the compiled realize()), so no address of the
  // stream escapes and a local ShaperStream's index can live in a register in a sample loop.
  explicit ShaperStream(Taps taps)
      : taps_(std::move(taps)), history_(delay_samples()), kind_(kind_of(taps_.sum_delay.size(), taps_.pairs.size())) {}
  // step()'s case: n <= kUnrolledTaps single taps, or one pair alone (n); 2 to kUnrolledPairs
  // pairs and nothing else (kUnrolledTaps + pairs); pairs and single taps, any number
  // (kUnrolledTaps + kUnrolledPairs + 1); else the loop over single taps (one more).
  static constexpr std::size_t kind_of(std::size_t n, std::size_t pairs) noexcept {
    constexpr std::size_t only_pairs = detail::kUnrolledTaps, mixed = only_pairs + detail::kUnrolledPairs + 1;
    if (pairs == 1 && n == 2) return 2;  // a ZV: the same two products and one addition, scalar is faster
    if (!POSICAST_PAIRED_TAPS || pairs == 0) return n <= detail::kUnrolledTaps ? n : mixed + 1;
    return 2 * pairs == n && pairs <= detail::kUnrolledPairs ? only_pairs + pairs : mixed;
  }
  static_assert(detail::kUnrolledTaps == 10 && detail::kUnrolledPairs == 5,
                "step() unrolls 0 to 10 taps, 2 to 5 pairs");
  Taps taps_;
  detail::History history_;
  std::size_t kind_;  // kind_of(): which case of step()
};

}  // namespace posicast
