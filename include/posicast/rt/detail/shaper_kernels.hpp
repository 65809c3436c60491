#pragma once
// The summation kernels and the history shared by the shaper streams (ShaperStream,
// FixedShaperStream, ShaperStreamMulti): one order of the sum of delayed taps, so that every
// stream and its block form give the same bits. Private to posicast (namespace detail): not an
// interface; the public headers include it. Contract: every function here is noexcept and
// allocation-free but History's constructor (2 bit_ceil(longest delay + 1) doubles).
#include <algorithm>
#include <bit>
#include <cstddef>
#include <vector>

#include "posicast/rt/status.hpp"  // POSICAST_SAMPLE_INLINE

namespace posicast::detail {

// sum_i g[i] w[-d[i]] over n delayed taps, in the one order that step() and the block FIR share,
// so that both give the same bits, as long as the caller's compiler does not fuse a * b + c into
// one rounding where the library's did not (GCC and Clang do whenever the target has FMA, in
// -std=c++NN too: build with -ffp-contract=off, or without FMA, to keep the promise).
// One tap alone; from 2 on, the even and the odd positions each in order, then even + odd: two
// independent chains, so a sample of a long shaper waits on half as many dependent additions.
// The positions are realize()'s order (Taps::sum_delay): each pair of adjacent delays (d, d + 1)
// first, at positions (2j, 2j + 1), so that step() can do a pair as one 2-wide multiply and add
// (paired_sum, lane by lane the same operations, hence the same bits).
// Called with a constant n (with_unrolled's Count), it unrolls: step(), the block FIR and
// ShaperStreamMulti's own-taps channels do that for 0 to kUnrolledTaps.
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
// The delayed-tap counts that the streams unroll (a 5-impulse shaper split on the grid has up to
// 10), and the pair counts that ShaperStream::step() unrolls.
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

}  // namespace posicast::detail
