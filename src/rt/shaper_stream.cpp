#include "posicast/rt/shaper_stream.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "posicast/rt/detail/shaper_kernels.hpp"
#include "posicast/rt/detail/unrolled.hpp"

namespace posicast {

namespace {
void set_lanes(detail::Vec2& v, double lane0, double lane1) noexcept {
#if POSICAST_PAIRED_TAPS
  v = detail::Vec2{lane0, lane1};
#else
  v.lane[0] = lane0;
  v.lane[1] = lane1;
#endif
}
}  // namespace

Expected<ShaperStream::Taps> ShaperStream::realize(const Shaper& shaper, double dt, GridPlacement placement) {
  Expected<Shaper> grid = shaper.on_grid(dt, placement);
  if (!grid) return {grid.status(), grid.got()};
  Taps taps{*std::move(grid), dt, 0.0, {}, {}, {}, {}, {}};
  for (const auto& p : taps.realized.impulses()) {
    const auto d = static_cast<std::size_t>(std::llround(p.t / dt));
    if (d == 0) {
      taps.lead += p.a;  // every impulse that lands on the first sample
    } else {
      taps.delay.push_back(d);
      taps.gain.push_back(p.a);
    }
  }
  const std::size_t longest = taps.delay.empty() ? 0 : taps.delay.back();
  if (2 * std::bit_ceil(longest + 1) * sizeof(double) > max_history_bytes) return {Status::history_too_long, dt};
  // The summation order (detail::delayed_sum): the adjacent pairs (d, d + 1), greedily from the
  // shortest delay (a run d, d + 1, d + 2 pairs its first two), then the single taps.
  const std::size_t n = taps.delay.size();
  std::vector<std::size_t> single;
  for (std::size_t i = 0; i < n; ++i) {
    if (i + 1 < n && taps.delay[i + 1] == taps.delay[i] + 1) {
      taps.sum_delay.insert(taps.sum_delay.end(), {taps.delay[i], taps.delay[i + 1]});
      taps.sum_gain.insert(taps.sum_gain.end(), {taps.gain[i], taps.gain[i + 1]});
      detail::TapPair p{};
      set_lanes(p.gain, taps.gain[i + 1], taps.gain[i]);
      p.offset = -static_cast<std::ptrdiff_t>(taps.delay[i + 1]);
      taps.pairs.push_back(p);
      ++i;
    } else {
      single.push_back(i);
    }
  }
  for (std::size_t i : single) {
    taps.sum_delay.push_back(taps.delay[i]);
    taps.sum_gain.push_back(taps.gain[i]);
  }
  return taps;
}

Expected<ShaperStream> ShaperStream::make(const Shaper& shaper, double dt, GridPlacement placement) {
  Expected<Taps> taps = realize(shaper, dt, placement);
  if (!taps) return {taps.status(), taps.got()};
  return ShaperStream(*std::move(taps));
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define POSICAST_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define POSICAST_CLONES
#endif

namespace {
// fir() for more than kUnrolledTaps taps: tap by tap over cache-sized chunks, the even taps
// accumulated into out and the odd ones into a scratch chunk, in delayed_sum's order. Inlined
// into fir()'s clones, so that it is compiled for each of their targets.
[[gnu::always_inline]] inline void fir_chunked(const double* in, double* out, std::size_t k0, std::size_t k1,
                                               double lead, const std::size_t* d, const double* g,
                                               std::size_t taps) noexcept {
  constexpr std::size_t chunk = 512;  // 4 KiB of scratch on the stack
  double odd[chunk];
  for (std::size_t c0 = k0; c0 < k1; c0 += chunk) {
    const std::size_t c1 = std::min(k1, c0 + chunk);
    const std::size_t m = c1 - c0;
    const double* x = in + c0;
    double* y = out + c0;
    const auto delayed = [x, d](std::size_t i) { return x - d[i]; };  // c0 >= every delay
    for (std::size_t k = 0; k < m; ++k) y[k] = g[0] * delayed(0)[k];
    for (std::size_t k = 0; k < m; ++k) odd[k] = g[1] * delayed(1)[k];
    for (std::size_t i = 2; i < taps; ++i) {
      double* acc = i % 2 == 0 ? y : odd;
      const double* xi = delayed(i);
      for (std::size_t k = 0; k < m; ++k) acc[k] += g[i] * xi[k];
    }
    for (std::size_t k = 0; k < m; ++k) y[k] = lead * x[k] + (y[k] + odd[k]);
  }
}
}  // namespace

// Up to kUnrolledTaps delayed taps, one pass of step()'s sum (detail::delayed_sum, over
// Taps::sum_delay) with the count a constant: each output written once. Cloned for AVX2 so that
// x86 machines that have it use it, chosen at run time.
POSICAST_CLONES
void detail::fir(const double* in, double* out, std::size_t k0, std::size_t k1, double lead, const std::size_t* d,
                 const double* g, std::size_t taps) noexcept {
  with_unrolled<kUnrolledTaps>(taps, [&](auto n) POSICAST_INLINE_LAMBDA {
    if constexpr (is_unrolled<decltype(n)>) {
      for (std::size_t k = k0; k < k1; ++k) out[k] = lead * in[k] + delayed_sum(in + k, d, g, n);
    } else {
      fir_chunked(in, out, k0, k1, lead, d, g, n);
    }
  });
}

// Block form: once the delays reach back inside the buffer, the filter runs as a plain FIR over
// the input (vectorized); the first max_delay samples and in-place calls go through step().
void ShaperStream::process(const double* in, double* out, std::size_t n) noexcept {
  detail::shape_buffer([this](double u) noexcept { return step(u); }, history_, in, out, n, delay_samples(), taps_.lead,
                       taps_.sum_delay.data(), taps_.sum_gain.data(), taps_.sum_delay.size());
}

void ShaperStream::reset() noexcept { history_.reset(); }

}  // namespace posicast
