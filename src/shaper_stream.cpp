#include "posicast/shaper_stream.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "posicast/error.hpp"

namespace posicast {

ShaperStream::ShaperStream(const Shaper& shaper, double dt, GridPlacement placement)
    : realized_(shaper.on_grid(dt, placement)), dt_(dt) {
  for (const auto& p : realized_.impulses()) {
    delay_.push_back(static_cast<std::size_t>(std::llround(p.t / dt)));
    gain_.push_back(p.a);
  }
  max_delay_ = delay_.back();
  const std::size_t size = std::bit_ceil(max_delay_ + 1);
  history_.assign(size, 0.0);
  mask_ = size - 1;
}

double ShaperStream::step(double u) noexcept {
  history_[head_] = u;
  double y = 0.0;
  for (std::size_t i = 0; i < delay_.size(); ++i) y += gain_[i] * history_[(head_ - delay_[i]) & mask_];
  head_ = (head_ + 1) & mask_;
  return y;
}

// Block form: once the delays reach back inside the buffer, y[k] = sum_i a_i in[k - n_i] is
// accumulated tap by tap over chunks that stay in cache, which the compiler vectorizes; the
// first max_delay samples and in-place calls go through step().
void ShaperStream::process(const double* in, double* out, std::size_t n) noexcept {
  const std::size_t head = std::min(n, max_delay_);
  if (in == out || n <= max_delay_) {
    for (std::size_t k = 0; k < n; ++k) out[k] = step(in[k]);
    return;
  }
  for (std::size_t k = 0; k < head; ++k) out[k] = step(in[k]);
  constexpr std::size_t chunk = 2048;
  for (std::size_t c0 = head; c0 < n; c0 += chunk) {
    const std::size_t c1 = std::min(n, c0 + chunk);
    const std::size_t d0 = delay_[0];
    const double g0 = gain_[0];
    for (std::size_t k = c0; k < c1; ++k) out[k] = g0 * in[k - d0];
    for (std::size_t i = 1; i < delay_.size(); ++i) {
      const std::size_t d = delay_[i];
      const double g = gain_[i];
      for (std::size_t k = c0; k < c1; ++k) out[k] += g * in[k - d];
    }
  }
  // Leave the history as step() would have: the last max_delay inputs, head_ after the last.
  const std::size_t keep = std::min(n - head, max_delay_ + 1);
  for (std::size_t k = n - keep; k < n; ++k) {
    history_[head_] = in[k];
    head_ = (head_ + 1) & mask_;
  }
}

void ShaperStream::reset() noexcept {
  std::fill(history_.begin(), history_.end(), 0.0);
  head_ = 0;
}

}  // namespace posicast
