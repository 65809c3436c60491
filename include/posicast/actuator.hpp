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

}  // namespace posicast
