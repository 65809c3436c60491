#pragma once
// Actuator nonlinearities (the NP block of Fig. 6) and chains of them. Each block works
// exactly on piecewise-linear commands and sample by sample (noexcept, allocation-free).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <variant>
#include <vector>

#include "posicast/piecewise_linear.hpp"
#include "posicast/static_map.hpp"

namespace posicast {

// Dead-zone of half-width d (Fig. 2): 0 inside [-d, d], x - sgn(x) d outside.
struct DeadZone {
  double d = 0.0;
  explicit DeadZone(double width);
  double operator()(double x) const noexcept { return x - std::clamp(x, -d, d); }  // branch-free
  StaticMap static_map() const;
};

// Inverse dead-zone, eq. (25): x + sgn(x) d_m, with 0 -> 0.
struct InverseDeadZone {
  double d_m = 0.0;
  explicit InverseDeadZone(double modeled_width);
  double operator()(double x) const noexcept { return x == 0.0 ? 0.0 : x + std::copysign(d_m, x); }
  StaticMap static_map() const;
};

// Symmetric saturation at +-limit.
struct Saturation {
  double limit = 0.0;
  explicit Saturation(double lim);
  double operator()(double x) const noexcept { return std::clamp(x, -limit, limit); }
  StaticMap static_map() const;
};

// Rate (slew) limiter: the output follows the input with |dy/dt| <= rate (units/s).
struct RateLimiter {
  double rate = 0.0;
  explicit RateLimiter(double slew_rate);
  // Exact: adds the ramps the limiter creates and finds where it catches up with the input.
  PiecewiseLinear apply(const PiecewiseLinear& x) const;
};

using Block = std::variant<DeadZone, InverseDeadZone, Saturation, RateLimiter>;

std::string block_name(const Block& block);
PiecewiseLinear apply(const Block& block, const PiecewiseLinear& x);

// Blocks applied in order; the paper's crane drive is {DeadZone{d}, RateLimiter{r}}.
class Chain {
 public:
  Chain() = default;
  explicit Chain(std::vector<Block> blocks) : blocks_(std::move(blocks)) {}
  Chain& then(Block block) { blocks_.push_back(std::move(block)); return *this; }
  const std::vector<Block>& blocks() const noexcept { return blocks_; }
  PiecewiseLinear apply(const PiecewiseLinear& x) const;
  // The output of every block in turn (stages[i] is the output of blocks()[i]).
  std::vector<PiecewiseLinear> stages(const PiecewiseLinear& x) const;

 private:
  std::vector<Block> blocks_;
};

// Sample-by-sample chain at step dt. A rate limiter moves at most rate*dt per sample, which is
// the exact continuous limiter sampled at t_k for a held input.
class ChainStream {
 public:
  ChainStream(const Chain& chain, double dt);
  double step(double u) noexcept { return step(u, nullptr); }
  // Like step, and writes the output of every block into stage_out[0..size()).
  double step(double u, double* stage_out) noexcept {  // inline: it runs once per sample
    for (std::size_t i = 0; i < blocks_.size(); ++i) {
      u = apply_block(blocks_[i], u);
      if (stage_out != nullptr) stage_out[i] = u;
    }
    return u;
  }
  void reset() noexcept;
  std::size_t size() const noexcept { return blocks_.size(); }

 private:
  struct Slew {
    double max_step;
    double y = 0.0;
    double operator()(double x) noexcept {
      // clamp(x, y - step, y + step): the two bounds do not wait on each other, so a sample
      // waits on the previous one for less time than y += clamp(x - y, ...) would take.
      y = std::min(std::max(x, y - max_step), y + max_step);
      return y;
    }
  };
  using StreamBlock = std::variant<DeadZone, InverseDeadZone, Saturation, Slew>;
  // One block on one sample: a switch on the index (a jump table), cheaper per sample than
  // std::visit, which must also handle a valueless variant.
  static double apply_block(StreamBlock& block, double u) noexcept {
    switch (block.index()) {
      case 0: return (*std::get_if<0>(&block))(u);
      case 1: return (*std::get_if<1>(&block))(u);
      case 2: return (*std::get_if<2>(&block))(u);
      default: return (*std::get_if<3>(&block))(u);
    }
  }
  static_assert(std::variant_size_v<StreamBlock> == 4, "apply_block handles four kinds");
  std::vector<StreamBlock> blocks_;
};

}  // namespace posicast
