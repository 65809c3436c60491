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

// Dead-zone of width d (Fig. 2): 0 inside [-d, d], x - sgn(x) d outside.
class DeadZone {
 public:
  static Expected<DeadZone> make(double d) noexcept;  // Status::bad_deadzone_width unless d >= 0
#if defined(__cpp_exceptions)
  explicit DeadZone(double d) : DeadZone(make(d).value()) {}
#endif
  double d() const noexcept { return d_; }
  double operator()(double x) const noexcept { return x - std::clamp(x, -d_, d_); }  // branch-free

 private:
  struct Valid {};
  DeadZone(Valid, double d) noexcept : d_(d) {}
  double d_;
};

// Inverse dead-zone, eq. (25): x + sgn(x) d_m, with 0 -> 0.
class InverseDeadZone {
 public:
  static Expected<InverseDeadZone> make(double d_m) noexcept;  // Status::bad_inverse_width unless d_m >= 0
#if defined(__cpp_exceptions)
  explicit InverseDeadZone(double d_m) : InverseDeadZone(make(d_m).value()) {}
#endif
  double d_m() const noexcept { return d_m_; }
  double operator()(double x) const noexcept { return x == 0.0 ? 0.0 : x + std::copysign(d_m_, x); }

 private:
  struct Valid {};
  InverseDeadZone(Valid, double d_m) noexcept : d_m_(d_m) {}
  double d_m_;
};

// Symmetric saturation at +-limit.
class Saturation {
 public:
  static Expected<Saturation> make(double limit) noexcept;  // Status::bad_saturation_limit unless > 0
#if defined(__cpp_exceptions)
  explicit Saturation(double limit) : Saturation(make(limit).value()) {}
#endif
  double limit() const noexcept { return limit_; }
  double operator()(double x) const noexcept { return std::clamp(x, -limit_, limit_); }

 private:
  struct Valid {};
  Saturation(Valid, double limit) noexcept : limit_(limit) {}
  double limit_;
};

// Rate (slew) limiter: the output follows the input with |dy/dt| <= rate (units/s). It has
// state, so it has no pointwise call: ChainStream runs it sample by sample, exact_chain.hpp on
// piecewise-linear commands.
class RateLimiter {
 public:
  static Expected<RateLimiter> make(double rate) noexcept;  // Status::bad_rate_limit unless > 0
#if defined(__cpp_exceptions)
  explicit RateLimiter(double rate) : RateLimiter(make(rate).value()) {}
#endif
  double rate() const noexcept { return rate_; }

 private:
  struct Valid {};
  RateLimiter(Valid, double rate) noexcept : rate_(rate) {}
  double rate_;
};

using Block = std::variant<DeadZone, InverseDeadZone, Saturation, RateLimiter>;

// "deadzone", "inverse_deadzone", "saturation", "rate_limit" (the CLI's column names).
std::string_view block_name(const Block& block) noexcept;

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
// and T = 2 pi/wn the period: rate = |H| K/T. Status::bad_K, bad_height (H = 0 or not finite).
Expected<double> rate_limit_for_K(double K, double H, double period) noexcept;
// The inverse: K = T rate/|H| (Status::bad_rate_limit, bad_height).
Expected<double> K_for_rate_limit(double rate, double H, double period) noexcept;

}  // namespace posicast
