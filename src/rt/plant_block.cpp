#include "posicast/rt/plant_block.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>

#include "cache_line.hpp"
#include "multi_clones.hpp"
#include "posicast/rt/detail/unrolled.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define POSICAST_PLANT_STREAM 1
#endif

namespace posicast {

namespace {
constexpr std::size_t S = PlantBlock::kSegments;
constexpr std::size_t W = 8;            // lanes of one vector: one AVX-512 register, two AVX2, four SSE2
constexpr std::size_t kChains = S / W;  // vectors side by side: independent chains, to hide the latency
static_assert(S % W == 0);
#if defined(__GNUC__)
// One lane per segment (GCC/Clang vector extension).
using Lanes = double __attribute__((vector_size(W * sizeof(double))));
#if defined(__clang__) || __GNUC__ >= 12
#define POSICAST_SHUFFLE(a, b, ...) __builtin_shufflevector(a, b, __VA_ARGS__)
#else
using Index = long long __attribute__((vector_size(W * sizeof(long long))));
#define POSICAST_SHUFFLE(a, b, ...) __builtin_shuffle(a, b, Index{__VA_ARGS__})
#endif
#else
struct Lanes {  // the same operations lane by lane
  double v[W];
  double& operator[](std::size_t i) noexcept { return v[i]; }
  double operator[](std::size_t i) const noexcept { return v[i]; }
  friend Lanes operator+(Lanes a, const Lanes& b) noexcept {
    for (std::size_t i = 0; i < W; ++i) a.v[i] += b.v[i];
    return a;
  }
  friend Lanes operator-(Lanes a, const Lanes& b) noexcept {
    for (std::size_t i = 0; i < W; ++i) a.v[i] -= b.v[i];
    return a;
  }
  friend Lanes operator*(double c, Lanes a) noexcept {
    for (std::size_t i = 0; i < W; ++i) a.v[i] *= c;
    return a;
  }
};
#endif

[[gnu::always_inline]] inline void load(Lanes& v, const double* p) noexcept { std::memcpy(&v, p, sizeof v); }
[[gnu::always_inline]] inline void store(double* p, const Lanes& v) noexcept { std::memcpy(p, &v, sizeof v); }

// r[i][s] <- r[s][i]: eight rows of eight samples become eight columns, in three rounds of
// shuffles (24 for 64 samples) instead of a load or store of each sample by itself.
[[gnu::always_inline]] inline void transpose(Lanes (&r)[W]) noexcept {
#if defined(__GNUC__)
  Lanes t[W], u[W];
  for (std::size_t i = 0; i < W; i += 2) {
    t[i] = POSICAST_SHUFFLE(r[i], r[i + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    t[i + 1] = POSICAST_SHUFFLE(r[i], r[i + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  for (std::size_t i = 0; i < W; i += 4)
    for (std::size_t h = 0; h < 2; ++h) {
      u[i + h] = POSICAST_SHUFFLE(t[i + h], t[i + h + 2], 0, 1, 8, 9, 4, 5, 12, 13);
      u[i + h + 2] = POSICAST_SHUFFLE(t[i + h], t[i + h + 2], 2, 3, 10, 11, 6, 7, 14, 15);
    }
  for (std::size_t i = 0; i < 4; ++i) {
    r[i] = POSICAST_SHUFFLE(u[i], u[i + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    r[i + 4] = POSICAST_SHUFFLE(u[i], u[i + 4], 4, 5, 6, 7, 12, 13, 14, 15);
  }
#else
  for (std::size_t i = 0; i < W; ++i)
    for (std::size_t s = i + 1; s < W; ++s) std::swap(r[i][s], r[s][i]);
#endif
}

// Phase 1 of a tile: the recurrence from rest in each of the S segments of `length` samples
// (segment s is in[s length, (s + 1) length)), side by side in the lanes. Writes each sample's z1
// from rest to rest[j S + s] (before the sample advances it, as step() returns y) and leaves each
// segment's state from rest after its last sample in end1, end2.
// The segments' own responses carry none of the stream's bits (the joins make them PlantBlock's,
// within its bound): a * b + c may fuse here (the AVX-512 clone's FMA), fewer operations and a
// shorter chain per step.
#if defined(__GNUC__) && !defined(__clang__)  // clang (the browser's build) has no optimize pragma
#pragma GCC push_options
#pragma GCC optimize("fp-contract=fast")
#endif
POSICAST_MULTI_CLONES void from_rest(const PlantStream::Recurrence& k, const double* in, std::size_t length,
                                     double* __restrict rest, double* __restrict end1,
                                     double* __restrict end2) noexcept {
  Lanes z1[kChains]{}, z2[kChains]{};
  const double sign = k.sign, diagonal = k.sign + k.tr, det = k.det, g1 = k.g1, g2 = k.g2;
  const auto advance = [&](std::size_t v, const Lanes& u, double* r) POSICAST_INLINE_LAMBDA {
    store(r + v * W, z1[v]);
    // PlantStream::Recurrence::advance's step with its diagonal sign + tr rounded once (the
    // stream keeps tr apart so that its state does not drift over 10^9 samples; a segment runs
    // kSegmentLength from rest, and the joins carry the state): z2's chain one fused multiply-add per
    // sample, not a product, a multiply-add and a sum.
    // The products with the state written first: GCC fuses each with the sum it feeds, so the
    // inputs' products (g u) stay off the state's chains, which are then sign z1 + g1 u + z2 (a
    // multiply-add and a sum) and diag z2 + (g2 u - det z1) (two multiply-adds).
    const Lanes sz = sign * z1[v], dz = det * z1[v];
    const Lanes n1 = (sz + g1 * u) + z2[v];
    z2[v] = diagonal * z2[v] + (g2 * u - dz);
    z1[v] = n1;
  };
  std::size_t j = 0;
  for (; j + W <= length; j += W) {  // W samples of each segment, transposed into W vectors of lanes
    Lanes u[kChains][W];
    for (std::size_t v = 0; v < kChains; ++v) {
      for (std::size_t s = 0; s < W; ++s) load(u[v][s], in + (v * W + s) * length + j);
      transpose(u[v]);
    }
    for (std::size_t i = 0; i < W; ++i)
      for (std::size_t v = 0; v < kChains; ++v) advance(v, u[v][i], rest + (j + i) * S);
  }
  for (; j < length; ++j)
    for (std::size_t v = 0; v < kChains; ++v) {
      Lanes u;
      for (std::size_t s = 0; s < W; ++s) u[s] = in[(v * W + s) * length + j];
      advance(v, u, rest + j * S);
    }
  for (std::size_t v = 0; v < kChains; ++v) store(end1 + v * W, z1[v]), store(end2 + v * W, z2[v]);
}

// Phase 3: y = out (z1 from rest + the free response of the segment's start state (a1, a2)), each
// row of W samples of a segment written by put(address, row).
template <class Put>
[[gnu::always_inline]] inline void add_free_rows(const double* rest, const double* free, const double* a1,
                                                 const double* a2, double out_scale, std::size_t length, double* out,
                                                 Put&& put) noexcept {
  Lanes b1[kChains], b2[kChains];
  for (std::size_t v = 0; v < kChains; ++v) load(b1[v], a1 + v * W), load(b2[v], a2 + v * W);
  const auto y = [&](Lanes& c, std::size_t v, std::size_t j) POSICAST_INLINE_LAMBDA {
    load(c, rest + j * S + v * W);
    c = out_scale * (c + (free[2 * j] * b1[v] + free[2 * j + 1] * b2[v]));
  };
  std::size_t j = 0;
  for (; j + W <= length; j += W)  // W samples of the lanes, transposed into W samples of each segment
    for (std::size_t v = 0; v < kChains; ++v) {
      Lanes c[W];
      for (std::size_t i = 0; i < W; ++i) y(c[i], v, j + i);
      transpose(c);
      for (std::size_t s = 0; s < W; ++s) put(out + (v * W + s) * length + j, c[s]);
    }
  for (; j < length; ++j)
    for (std::size_t v = 0; v < kChains; ++v) {
      Lanes c;
      y(c, v, j);
      for (std::size_t s = 0; s < W; ++s) out[(v * W + s) * length + j] = c[s];
    }
}

POSICAST_MULTI_CLONES void add_free(const double* rest, const double* free, const double* a1, const double* a2,
                                    double out_scale, std::size_t length, double* out) noexcept {
  add_free_rows(rest, free, a1, a2, out_scale, length, out,
                [](double* p, const Lanes& c) POSICAST_INLINE_LAMBDA { store(p, c); });
}

#if defined(POSICAST_PLANT_STREAM)
// add_free with each row (one whole cache line: out 64-byte aligned, length a multiple of W) stored
// past the cache (AVX-512's non-temporal store): an output much larger than the cache is not read
// for ownership first, nor does it evict the tiles' working set.
// (asm, outside the target: a function of the target would not inline into the rows' template)
struct StreamRow {
  [[gnu::always_inline]] void operator()(double* p, const Lanes& c) const noexcept {
    asm("vmovntpd %1, %0" : "=m"(*reinterpret_cast<Lanes*>(p)) : "v"(c));
  }
};
#pragma GCC push_options
#pragma GCC target("avx512f")
void add_free_streaming(const double* rest, const double* free, const double* a1, const double* a2, double out_scale,
                        std::size_t length, double* out) noexcept {
  add_free_rows(rest, free, a1, a2, out_scale, length, out, StreamRow{});
}
#pragma GCC pop_options
#endif
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif
}  // namespace

Expected<PlantBlock> PlantBlock::make(const SecondOrderPlant& plant, double dt) {
  const Expected<PlantStream::Recurrence> k = PlantStream::recurrence(plant, dt);
  if (!k) return {k.status(), k.got()};
  return PlantBlock(tables(*k));
}

// A, the transition of (z1, z2) in Recurrence::advance, from its double coefficients: the powers
// are those of the recurrence PlantStream runs, not of the exact plant.
PlantBlock::Tables PlantBlock::tables(const PlantStream::Recurrence& k) {
  using ld = long double;
  const ld a[4] = {k.sign, 1.0L, -static_cast<ld>(k.det), static_cast<ld>(k.sign) + static_cast<ld>(k.tr)};
  Tables t{k, std::vector<ld>(4 * (kSegmentLength + 1)), std::vector<double>(2 * kSegmentLength)};
  ld* p = t.power.data();
  p[0] = p[3] = 1.0L;
  for (std::size_t j = 1; j <= kSegmentLength; ++j, p += 4) {  // A^j = A^{j-1} A
    p[4] = p[0] * a[0] + p[1] * a[2];
    p[5] = p[0] * a[1] + p[1] * a[3];
    p[6] = p[2] * a[0] + p[3] * a[2];
    p[7] = p[2] * a[1] + p[3] * a[3];
  }
  for (std::size_t j = 0; j < kSegmentLength; ++j) {
    t.free[2 * j] = static_cast<double>(t.power[4 * j]);
    t.free[2 * j + 1] = static_cast<double>(t.power[4 * j + 1]);
  }
  return t;
}

void PlantBlock::begin(const double* in, std::size_t length) noexcept {
  from_rest(t_.k, in, length, cache_line::aligned(rest_.data()), end1_, end2_);
  length_ = length;
  joined_ = 0;
}

void PlantBlock::finish(double* out, bool stream_out) noexcept {
  while (joined_ < S) join();
  const double* rest = cache_line::aligned(rest_.data());
#if defined(POSICAST_PLANT_STREAM)
  if (stream_out && reinterpret_cast<std::uintptr_t>(out) % 64 == 0 && length_ % W == 0 &&
      __builtin_cpu_supports("avx512f"))
    return add_free_streaming(rest, t_.free.data(), a1_, a2_, t_.k.out, length_, out);
#else
  (void)stream_out;
#endif
  add_free(rest, t_.free.data(), a1_, a2_, t_.k.out, length_, out);
}

void PlantBlock::end_streaming() noexcept {
#if defined(POSICAST_PLANT_STREAM)
  __builtin_ia32_sfence();
#endif
}

void PlantBlock::tile(const double* in, double* out, std::size_t length, bool stream_out) noexcept {
  begin(in, length);
  finish(out, stream_out);
}

void PlantBlock::sample_by_sample(const double* in, double* out, std::size_t n) noexcept {
  if (n == 0) return;  // the carried state keeps its long double bits: a call that ends on a tile is the whole one's
  auto z1 = static_cast<double>(z1_), z2 = static_cast<double>(z2_);
  for (std::size_t i = 0; i < n; ++i) out[i] = t_.k.advance(z1, z2, in[i]);
  z1_ = z1;
  z2_ = z2;
}

void PlantBlock::process(const double* in, double* out, std::size_t n, bool stream_out) noexcept {
  // Segments shorter than this cost more in their joins than they save: sample by sample.
  constexpr std::size_t shortest = 16;
  std::size_t k = 0;
  for (; n - k >= S * kSegmentLength; k += S * kSegmentLength) tile(in + k, out + k, kSegmentLength, stream_out);
  if (const std::size_t length = (n - k) / S; length >= shortest) {
    tile(in + k, out + k, length, stream_out);
    k += S * length;
  }
  sample_by_sample(in + k, out + k, n - k);
  if (stream_out) end_streaming();
}

}  // namespace posicast
