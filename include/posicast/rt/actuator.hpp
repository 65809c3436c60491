#pragma once
// Actuator nonlinearities (the NP block of Fig. 6), chains of them, and the drive of the paper.
// Contract: widths and limits in command units, rates in command units per second; a block that
// exists holds a valid parameter (the fields are private; make() checks them). Every pointwise
// call is noexcept and allocation-free; a Chain allocates its block list on construction.
// The exact action on piecewise-linear commands is analysis/exact_chain.hpp; sampled, it is
// ChainStream (rt/chain_stream.hpp).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "posicast/rt/status.hpp"

namespace posicast {

namespace detail {
// The one parameter of a block, checked once: make() gives the block, or the Status `invalid`
// with the rejected value. The blocks derive from it and name the parameter.
template <class Block, Status invalid, bool (*ok)(double) noexcept>
class Parameter {
 public:
  static Expected<Block> make(double x) noexcept {
    if (!ok(x)) return {invalid, x};
    Block b;
    b.value_ = x;
    return b;
  }
  double parameter() const noexcept { return value_; }  // d, d_m, limit or rate, as the block names it

 protected:
  Parameter() noexcept = default;
  double value_ = 0.0;
};
}  // namespace detail

// Dead-zone of width d (Fig. 2): 0 inside [-d, d], x - sgn(x) d outside.
// make(d): Status::bad_deadzone_width unless 0 <= d <= 1e150 (valid::width).
class DeadZone : public detail::Parameter<DeadZone, Status::bad_deadzone_width, valid::width> {
 public:
#if defined(__cpp_exceptions)
  explicit DeadZone(double d) : DeadZone(make(d).value()) {}
#endif
  double d() const noexcept { return value_; }
  double operator()(double x) const noexcept { return x - std::clamp(x, -value_, value_); }  // branch-free

 private:
  friend Parameter;
  DeadZone() noexcept = default;
};

// Inverse dead-zone, eq. (25): x + sgn(x) d_m, with 0 -> 0.
// make(d_m): Status::bad_inverse_width unless 0 <= d_m <= 1e150 (valid::width).
class InverseDeadZone : public detail::Parameter<InverseDeadZone, Status::bad_inverse_width, valid::width> {
 public:
#if defined(__cpp_exceptions)
  explicit InverseDeadZone(double d_m) : InverseDeadZone(make(d_m).value()) {}
#endif
  double d_m() const noexcept { return value_; }
  double operator()(double x) const noexcept { return x == 0.0 ? 0.0 : x + std::copysign(value_, x); }

 private:
  friend Parameter;
  InverseDeadZone() noexcept = default;
};

// Symmetric saturation at +-limit. make(limit): Status::bad_saturation_limit unless limit > 0.
class Saturation : public detail::Parameter<Saturation, Status::bad_saturation_limit, valid::positive> {
 public:
#if defined(__cpp_exceptions)
  explicit Saturation(double limit) : Saturation(make(limit).value()) {}
#endif
  double limit() const noexcept { return value_; }
  double operator()(double x) const noexcept { return std::clamp(x, -value_, value_); }

 private:
  friend Parameter;
  Saturation() noexcept = default;
};

// Rate (slew) limiter: the output follows the input with |dy/dt| <= rate (units/s). It has
// state, so it has no pointwise call: ChainStream runs it sample by sample, exact_chain.hpp on
// piecewise-linear commands. make(rate): Status::bad_rate_limit unless rate > 0.
class RateLimiter : public detail::Parameter<RateLimiter, Status::bad_rate_limit, valid::positive> {
 public:
#if defined(__cpp_exceptions)
  explicit RateLimiter(double rate) : RateLimiter(make(rate).value()) {}
#endif
  double rate() const noexcept { return value_; }

 private:
  friend Parameter;
  RateLimiter() noexcept = default;
};

using Block = std::variant<DeadZone, InverseDeadZone, Saturation, RateLimiter>;

// "deadzone", "inverse_deadzone", "saturation", "rate_limit" (the CLI's column names).
std::string_view block_name(const Block& block) noexcept;
// The block's one parameter (d, d_m, limit or rate), e.g. to describe a chain.
double block_parameter(const Block& block) noexcept;

// Blocks applied in order; the paper's crane drive is {DeadZone{d}, RateLimiter{r}}.
class Chain {
 public:
  Chain() = default;
  explicit Chain(std::vector<Block> blocks) : blocks_(std::move(blocks)) {}
  Chain& then(Block block) { blocks_.push_back(std::move(block)); return *this; }
  const std::vector<Block>& blocks() const noexcept { return blocks_; }

 private:
  std::vector<Block> blocks_;
};

// The drive between shaper and plant, each block optional: the controller's inverse dead-zone
// (d_m, eq. 25), the motor's dead-zone (d), its rate limit (units/s). Plain input struct.
struct Drive {
  std::optional<double> inverse;
  std::optional<double> deadzone;
  std::optional<double> rate_limit;
};

// The one place where the drive becomes blocks, always in this order:
// inverse dead-zone -> dead-zone -> rate limiter. Status of the first invalid parameter.
Expected<Chain> make_drive_chain(const Drive& drive);
#if defined(__cpp_exceptions)
inline Chain drive_chain(const Drive& drive) { return make_drive_chain(drive).value(); }
#endif

// Eq. (19): K = T/t_r, where t_r = H/rate is the time the rate limit takes to move a step of H
// and T = 2 pi/wn the period: rate = |H| K/T. Status::bad_K, bad_height (H = 0 or not
// finite), bad_period, or bad_rate_limit when the result over- or underflows.
Expected<double> rate_limit_for_K(double K, double H, double period) noexcept;
// The inverse: K = T rate/|H| (Status::bad_rate_limit, bad_height, bad_period, bad_K).
Expected<double> K_for_rate_limit(double rate, double H, double period) noexcept;

}  // namespace posicast
