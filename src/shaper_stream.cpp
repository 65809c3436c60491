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

void ShaperStream::process(const double* in, double* out, std::size_t n) noexcept {
  for (std::size_t k = 0; k < n; ++k) out[k] = step(in[k]);
}

void ShaperStream::reset() noexcept {
  std::fill(history_.begin(), history_.end(), 0.0);
  head_ = 0;
}

}  // namespace posicast
