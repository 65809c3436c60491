#pragma once
// Real-time shaping filter: one call per sample at a fixed dt.
// Contract: dt in s, > 0; the shaper's impulses are placed on the grid t = k dt (GridPlacement).
// Construction allocates the history (a power of two above the longest delay, twice), at most
// max_history_bytes (Status::history_too_long beyond, before anything is allocated); step(),
// process() and reset() are noexcept
// and allocation-free, O(taps) per sample. One stream per thread: no internal locking.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "posicast/rt/detail/shaper_kernels.hpp"
#include "posicast/rt/detail/unrolled.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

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
    // Loaded before the jump, so that a sample loop keeps them in registers (loaded in each case,
    // GCC reloads them from the stack every sample: docs/performance.md).
    const std::size_t* d = taps_.sum_delay.data();
    const double* g = taps_.sum_gain.data();
    const std::size_t n = taps_.sum_delay.size();
    // one jump to the form of this stream's taps, chosen at construction
    const double r = detail::with_unrolled<kLastUnrolledForm>(
        form_, [&](auto form) POSICAST_INLINE_LAMBDA { return sum(form, w, d, g, n); });
    return taps_.lead * u + r;
  }
  // Shapes a whole buffer in place of a loop of step(); in and out may be the same buffer.
  void process(const double* in, double* out, std::size_t n) noexcept;
  // process() of in[0..n) a tile at a time, for a caller that runs further stages on each tile
  // while it is in cache: shapes samples [k, k + m) into tile_out[0..m) (m <= tile, tile_out not
  // in in), then calls done(k, m). Past the first delay_samples() the delayed taps are read from
  // in itself, the history only carries across calls; the same bits as process().
  template <class Done>
  void process_tiles(const double* in, std::size_t n, double* tile_out, std::size_t tile, Done&& done) noexcept {
    process_tiles(
        in, n, tile_out, tile, [](std::size_t, std::size_t) noexcept { return false; }, done);
  }
  // The same, and for each tile past the first delay_samples() (all its taps in in) first
  // own_fir(k, m): true if it shaped the tile into tile_out itself (taps()' sum, in + k), false to
  // leave it to process_tiles.
  template <class OwnFir, class Done>
  void process_tiles(const double* in, std::size_t n, double* tile_out, std::size_t tile, OwnFir&& own_fir,
                     Done&& done) noexcept {
    const std::size_t head = std::min(n, delay_samples());
    for (std::size_t k = 0; k < n; k += tile) {
      const std::size_t m = std::min(tile, n - k);
      const std::size_t by_step = k < head ? std::min(m, head - k) : 0;  // the taps still reach into the history
      for (std::size_t i = 0; i < by_step; ++i) tile_out[i] = step(in[k + i]);
      if (by_step < m && (by_step > 0 || !own_fir(k, m)))
        detail::fir(in + k, tile_out, by_step, m, taps_.lead, taps_.sum_delay.data(), taps_.sum_gain.data(),
                    taps_.sum_delay.size());
      done(k, m);
    }
    // As process() leaves it: the last samples in the history (those before head went in by step()).
    for (std::size_t k = n - std::min(n - head, head + 1); k < n; ++k) history_.push(in[k]);
  }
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
      : taps_(std::move(taps)), history_(delay_samples()), form_(form_of(taps_.sum_delay.size(), taps_.pairs.size())) {}
  // step()'s forms of the sum (form_), numbered for with_unrolled: n <= kUnrolledTaps single taps
  // (n); p pairs alone, 2 <= p <= kUnrolledPairs (kUnrolledTaps + p - 1); pairs and single taps,
  // any number (kMixedForm); beyond kLastUnrolledForm, the loop over single taps.
  static constexpr std::size_t kMixedForm = detail::kUnrolledTaps + detail::kUnrolledPairs;
  static constexpr std::size_t kLastUnrolledForm = POSICAST_PAIRED_TAPS ? kMixedForm : detail::kUnrolledTaps;
  static constexpr std::size_t form_of(std::size_t n, std::size_t pairs) noexcept {
    if (pairs == 1 && n == 2) return 2;  // a ZV: the same two products and one addition, scalar is faster
    if (!POSICAST_PAIRED_TAPS || pairs == 0) return n <= detail::kUnrolledTaps ? n : kLastUnrolledForm + 1;
    return 2 * pairs == n && pairs <= detail::kUnrolledPairs ? detail::kUnrolledTaps + pairs - 1 : kMixedForm;
  }
  // The sum of the delayed taps (w, d, g, n: delayed_sum's) in the form Form: a detail::Count,
  // form_of()'s number, or std::size_t, the loop.
  template <class Form>
  POSICAST_SAMPLE_INLINE double sum(Form, const double* w, const std::size_t* d, const double* g,
                                    std::size_t n) const noexcept {
    if constexpr (!detail::is_unrolled<Form>) {
      return detail::delayed_sum(w, d, g, n);
    } else if constexpr (Form::value <= detail::kUnrolledTaps) {
      return detail::delayed_sum(w, d, g, Form::value);  // only single taps: the common sizes unrolled
#if POSICAST_PAIRED_TAPS
      // Each pair of adjacent delays as one 16-byte load and one 2-wide multiply and add: half
      // the loads and FP operations of two scalar taps (the gains and offsets are reloaded every
      // sample: the history stores may alias them, as far as the compiler knows).
    } else if constexpr (Form::value < kMixedForm) {
      return detail::paired_sum(w, taps_.pairs.data(), Form::value - detail::kUnrolledTaps + 1);
    } else {
      const std::size_t np = taps_.pairs.size();
      return detail::paired_sum(w, taps_.pairs.data(), np, d + 2 * np, g + 2 * np, n - 2 * np);
#endif
    }
  }
  Taps taps_;
  detail::History history_;
  std::size_t form_;  // form_of(): step()'s form of the sum
};

}  // namespace posicast
