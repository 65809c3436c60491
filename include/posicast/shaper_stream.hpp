#pragma once
// Real-time shaping filter: one call per sample at a fixed dt, state preallocated at
// construction, no allocation and no exception per sample.
#include <cstddef>
#include <vector>

#include "posicast/shaper.hpp"

namespace posicast {

class ShaperStream {
 public:
  // Realizes the shaper on the grid of step dt (see GridPlacement). Throws Error on bad dt.
  ShaperStream(const Shaper& shaper, double dt, GridPlacement placement = GridPlacement::split);

  // Feeds sample u_k (held over [t_k, t_k + dt)) and returns the shaped sample y_k.
  double step(double u) noexcept {  // inline: it runs once per sample
    history_[head_] = u;
    double y = 0.0;
    for (std::size_t i = 0; i < delay_.size(); ++i) y += gain_[i] * history_[(head_ - delay_[i]) & mask_];
    head_ = (head_ + 1) & mask_;
    return y;
  }
  // Shapes a whole buffer in place of a loop of step(); in and out may be the same buffer.
  void process(const double* in, double* out, std::size_t n) noexcept;
  void reset() noexcept;

  // The impulses actually applied; residual_vibration(realized(), mode) is what the grid leaves.
  const Shaper& realized() const noexcept { return realized_; }
  double dt() const noexcept { return dt_; }
  std::size_t delay_samples() const noexcept { return max_delay_; }

 private:
  Shaper realized_;
  double dt_;
  std::size_t max_delay_;
  std::vector<std::size_t> delay_;  // per tap, in samples
  std::vector<double> gain_;        // per tap
  std::vector<double> history_;     // circular buffer, power-of-two length
  std::size_t mask_;
  std::size_t head_ = 0;
};

}  // namespace posicast
