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

#include "posicast/rt/drive_blocks.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace detail {
// The one parameter of a block, checked once against its entry in drive_blocks: make() gives the
// block, or the entry's Status with the rejected value. The blocks derive from it and name the parameter.
template <class Block, BlockKind block_kind>
class Parameter {
 public:
  static constexpr BlockKind kind = block_kind;
  static Expected<Block> make(double x) noexcept {
    constexpr const BlockParameter& p = drive_block(kind).parameters[0];
    if (!p.valid(x)) return {p.invalid, x};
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
class DeadZone : public detail::Parameter<DeadZone, BlockKind::deadzone> {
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
class InverseDeadZone : public detail::Parameter<InverseDeadZone, BlockKind::inverse_deadzone> {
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
class Saturation : public detail::Parameter<Saturation, BlockKind::saturation> {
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
class RateLimiter : public detail::Parameter<RateLimiter, BlockKind::rate_limit> {
 public:
#if defined(__cpp_exceptions)
  explicit RateLimiter(double rate) : RateLimiter(make(rate).value()) {}
#endif
  double rate() const noexcept { return value_; }

 private:
  friend Parameter;
  RateLimiter() noexcept = default;
};

// Asymmetric dead-zone (beyond the paper: a drive whose breakaway differs by direction):
// 0 inside [-d_neg, d_pos], x - d_pos above it, x + d_neg below it, i.e. x - clamp(x, -d_neg, d_pos)
// (a zero comes out as +0, a NaN passes). DeadZone(d) is the case d_pos = d_neg = d, kept as its
// own type so that the paper's chains, their odd fused maps and their closed forms stay as they
// are. It is monotone and keeps the sign of its input but is not odd: ChainStream fuses it with
// its neighbours one sign at a time (SignMap, rt/chain_stream.hpp).
// make(d_pos, d_neg): Status::bad_deadzone_positive / bad_deadzone_negative unless each width is
// in [0, 1e150] (valid::width). Its block_parameter() is d_pos; d_neg is the block's own.
class AsymmetricDeadZone {
 public:
  static constexpr BlockKind kind = BlockKind::asymmetric_deadzone;
  static Expected<AsymmetricDeadZone> make(double d_pos, double d_neg) noexcept {
    constexpr const auto& p = drive_block(kind).parameters;
    if (!p[0].valid(d_pos)) return {p[0].invalid, d_pos};
    if (!p[1].valid(d_neg)) return {p[1].invalid, d_neg};
    AsymmetricDeadZone b;
    b.d_pos_ = d_pos;
    b.d_neg_ = d_neg;
    return b;
  }
#if defined(__cpp_exceptions)
  AsymmetricDeadZone(double d_pos, double d_neg) : AsymmetricDeadZone(make(d_pos, d_neg).value()) {}
#endif
  double d_pos() const noexcept { return d_pos_; }
  double d_neg() const noexcept { return d_neg_; }
  double parameter() const noexcept { return d_pos_; }
  double operator()(double x) const noexcept { return x - std::clamp(x, -d_neg_, d_pos_); }

 private:
  AsymmetricDeadZone() noexcept = default;
  double d_pos_ = 0.0;
  double d_neg_ = 0.0;
};

// Backlash (play) of width b (beyond the paper): a gap between the drive and the load. The output
// y holds while the input x moves inside the gap and is pushed along once x reaches either side of
// it; exactly, y(t) = clamp(y(t-), x(t) - b, x(t) + b) at every instant, the play operator, so
// |x - y| <= b always. Initial state: y = 0 with the input at rest at 0 (the gap centred), so a
// first move of H from rest ends at sgn(H) max(|H| - b, 0), like a dead-zone of width b, and a
// reversal holds the output while the input travels 2b (the full play). b is the half-width, so that it is measured
// like a dead-zone's d; b = 0 is the identity. Stateful, like the rate limiter: no pointwise call; ChainStream runs it
// per sample (a NaN sample holds the output, which never turns NaN), analysis/exact_chain.hpp exactly on
// piecewise-linear commands (knots where contact starts and ends). It is rate-independent, so the per-sample form is
// the exact one at the samples of any input that is monotone between samples. make(b): Status::bad_backlash_width
// unless 0 <= b <= 1e150 (valid::width).
class Backlash : public detail::Parameter<Backlash, BlockKind::backlash> {
 public:
#if defined(__cpp_exceptions)
  explicit Backlash(double b) : Backlash(make(b).value()) {}
#endif
  double b() const noexcept { return value_; }
  // One step of the play operator from output y for input x (NaN: y holds).
  double next(double y, double x) const noexcept { return x == x ? std::min(std::max(y, x - value_), x + value_) : y; }

 private:
  friend Parameter;
  Backlash() noexcept = default;
};

// The blocks in the order of BlockKind and drive_blocks (static_asserted below).
using Block = std::variant<DeadZone, InverseDeadZone, Saturation, RateLimiter, AsymmetricDeadZone, Backlash>;
static_assert([]<std::size_t... I>(std::index_sequence<I...>) {
  return sizeof...(I) == drive_blocks.size() &&
         ((static_cast<std::size_t>(std::variant_alternative_t<I, Block>::kind) == I) && ...);
}(std::make_index_sequence<std::variant_size_v<Block>>{}));

constexpr BlockKind block_kind(const Block& block) noexcept { return static_cast<BlockKind>(block.index()); }
// drive_block(kind).name: "deadzone", "inverse_deadzone", "saturation", "rate_limit",
// "asymmetric_deadzone", "backlash" (the CLI's column names).
constexpr std::string_view block_name(const Block& block) noexcept { return drive_block(block_kind(block)).name; }
// The block's parameter (d, d_m, limit, rate, d_pos or b), e.g. to describe a chain. The
// asymmetric dead-zone has two: this is d_pos, std::get<AsymmetricDeadZone>(block).d_neg() the other.
double block_parameter(const Block& block) noexcept;

// Blocks applied in order; the paper's crane drive is {DeadZone{d}, RateLimiter{r}}.
class Chain {
 public:
  Chain() = default;
  explicit Chain(std::vector<Block> blocks) : blocks_(std::move(blocks)) {}
  Chain& then(Block block) {
    blocks_.push_back(std::move(block));
    return *this;
  }
  const std::vector<Block>& blocks() const noexcept { return blocks_; }

 private:
  std::vector<Block> blocks_;
};

// The one place where the drive becomes blocks, always in this order:
// inverse dead-zone -> dead-zone -> saturation -> rate limiter -> backlash.
// Why there: the command is the drive's speed reference (the crane's trolley velocity, eq. 15).
// The controller's inverse compensates the motor's dead-zone, so it comes first; the speed limit
// bounds the speed the motor reaches, so it acts on the dead-zone's output (a speed of at most
// `saturation`, not saturation - d) and before the rate (acceleration) limiter, as a drive clamps
// its reference before its ramp generator, so the limiter never ramps towards a speed it cannot
// reach and leaves the limit at once on the way back; backlash is the play between the drive and
// the load, so it is last. The dead-zone is DeadZone(d) unless deadzone_negative is given and
// differs from d, then AsymmetricDeadZone(d_pos = deadzone or 0, d_neg = deadzone_negative).
// Status of the first invalid parameter in that order.
Expected<Chain> make_drive_chain(const Drive& drive);
#if defined(__cpp_exceptions)
inline Chain drive_chain(const Drive& drive) { return make_drive_chain(drive).value(); }
#endif

// The drive as a user gives it: the blocks, with the rate limit either as Drive::rate_limit or as
// K = T/t_r (eq. 19), which needs the command's height H and the mode's period T (not both).
struct DriveRequest : Drive {
  std::optional<double> K = std::nullopt;
};
// The Drive of the request: K, if given, becomes rate_limit = |H| K / T by rate_limit_for_K (its
// Status: bad_K, bad_height for H = 0 or not finite, bad_period, bad_rate_limit when the rate
// over- or underflows, with its got(); K_with_rate_limit for both). The blocks' parameters are make_drive_chain's to
// check.
Expected<Drive> resolve_drive(const DriveRequest& request, double H, double period) noexcept;

// Eq. (19): K = T/t_r, where t_r = H/rate is the time the rate limit takes to move a step of H
// and T = 2 pi/wn the period: rate = |H| K/T. Status::bad_K, bad_height (H = 0 or not
// finite), bad_period, or bad_rate_limit when the result over- or underflows.
Expected<double> rate_limit_for_K(double K, double H, double period) noexcept;
// The inverse: K = T rate/|H| (Status::bad_rate_limit, bad_height, bad_period, bad_K).
Expected<double> K_for_rate_limit(double rate, double H, double period) noexcept;

}  // namespace posicast
