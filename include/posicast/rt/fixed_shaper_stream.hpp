#pragma once
// Real-time shaping filter whose number of delayed taps is fixed at compile time: ShaperStream
// without the per-sample dispatch on the form of its taps, for a controller that knows its shaper
// (a ZV split onto the grid has 2 delayed taps, 1 where its delay falls on the grid; a ZVD 4, ...:
// ShaperStream::realize(shaper, dt, placement)->delay.size() tells).
// Contract: as ShaperStream (dt in s, > 0; the impulses placed on the grid t = k dt), and
// make() refuses with Status::tap_count_mismatch a shaper whose realization on this grid has
// other than N delayed taps. Construction allocates the history; step(), process() and reset()
// are noexcept and allocation-free, O(N) per sample, and give the bits of ShaperStream's for the
// same shaper, dt and placement (the one summation, detail::delayed_sum), as long as the caller's
// compiler does not fuse a * b + c into one rounding (GCC and Clang do where the target has FMA:
// build with -ffp-contract=off to keep the promise; with -march=native a review's random runs
// found samples 1 ulp apart, as ShaperStream's paired and scalar sums then contract differently).
// A moved-from stream may only be destroyed or assigned. One stream per thread: no locking.
#include <array>
#include <cstddef>
#include <utility>

#include "posicast/rt/detail/shaper_kernels.hpp"
#include "posicast/rt/shaper_stream.hpp"

namespace posicast {

template <std::size_t N>
class FixedShaperStream {
  static_assert(N >= 1, "a shaper without delayed taps is a gain");

 public:
  static constexpr std::size_t delayed_taps = N;

  // The non-throwing factory: Status::bad_dt, history_too_long (as ShaperStream), or
  // tap_count_mismatch (with the realized count as the offending value).
  static Expected<FixedShaperStream> make(const Shaper& shaper, double dt,
                                          GridPlacement placement = GridPlacement::split) {
    Expected<ShaperStream::Taps> taps = ShaperStream::realize(shaper, dt, placement);
    if (!taps) return {taps.status(), taps.got()};
    if (taps->delay.size() != N) return {Status::tap_count_mismatch, static_cast<double>(taps->delay.size())};
    return FixedShaperStream(*std::move(taps));
  }
#if defined(__cpp_exceptions)
  FixedShaperStream(const Shaper& shaper, double dt, GridPlacement placement = GridPlacement::split)
      : FixedShaperStream(make(shaper, dt, placement).value()) {}  // throws Error
#endif

  // Feeds u_k (held over [t_k, t_k + dt)) and returns y_k = lead u_k + sum_i gain[i] u_{k - delay[i]}.
  POSICAST_SAMPLE_INLINE double step(double u) noexcept {  // it runs once per sample
    const double* w = history_.push(u);
    return taps_.lead * u + detail::delayed_sum(w, delay_.data(), gain_.data(), N);
  }
  // A loop of step() over a whole buffer, the same bits; in and out may be the same buffer.
  void process(const double* in, double* out, std::size_t n) noexcept {
    detail::shape_buffer([this](double u) noexcept { return step(u); }, history_, in, out, n, delay_samples(),
                         taps_.lead, delay_.data(), gain_.data(), N);
  }
  void reset() noexcept { history_.reset(); }

  const Shaper& realized() const noexcept { return taps_.realized; }
  double dt() const noexcept { return taps_.dt; }
  std::size_t delay_samples() const noexcept { return taps_.delay.back(); }  // the longest delay
  const ShaperStream::Taps& taps() const noexcept { return taps_; }

 private:
  // Copies the taps in summation order into the stream itself (no pointer to chase per sample).
  explicit FixedShaperStream(ShaperStream::Taps taps) : taps_(std::move(taps)), history_(taps_.delay.back()) {
    for (std::size_t i = 0; i < N; ++i) {
      delay_[i] = taps_.sum_delay[i];
      gain_[i] = taps_.sum_gain[i];
    }
  }

  ShaperStream::Taps taps_;
  detail::History history_;
  std::array<std::size_t, N> delay_{};  // Taps::sum_delay
  std::array<double, N> gain_{};        // Taps::sum_gain
};

}  // namespace posicast
