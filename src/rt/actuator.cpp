#include "posicast/rt/actuator.hpp"

namespace posicast {

std::string_view block_name(const Block& block) noexcept {
  constexpr std::string_view names[] = {"deadzone", "inverse_deadzone", "saturation", "rate_limit"};
  static_assert(std::size(names) == std::variant_size_v<Block>);
  return names[block.index()];
}

namespace {
// Appends B::make(x) to the chain; false (with the status) if x is invalid.
template <class B>
bool append(Chain& chain, double x, Status& status, double& got) {
  Expected<B> b = B::make(x);
  if (!b) {
    status = b.status();
    got = b.got();
    return false;
  }
  chain.then(*b);
  return true;
}
}  // namespace

Expected<Chain> make_drive_chain(const Drive& drive) {
  Chain chain;
  Status status = Status::ok;
  double got = 0.0;
  if (drive.inverse && !append<InverseDeadZone>(chain, *drive.inverse, status, got)) return {status, got};
  if (drive.deadzone && !append<DeadZone>(chain, *drive.deadzone, status, got)) return {status, got};
  if (drive.rate_limit && !append<RateLimiter>(chain, *drive.rate_limit, status, got)) return {status, got};
  return chain;
}

Expected<double> rate_limit_for_K(double K, double H, double period) noexcept {  // eq. (19)
  if (!valid::positive(K)) return {Status::bad_K, K};
  if (!valid::finite(H) || H == 0.0) return {Status::bad_height, H};
  return std::abs(H) * K / period;
}

Expected<double> K_for_rate_limit(double rate, double H, double period) noexcept {  // eq. (19)
  if (!valid::positive(rate)) return {Status::bad_rate_limit, rate};
  if (!valid::finite(H) || H == 0.0) return {Status::bad_height, H};
  return period * rate / std::abs(H);
}

}  // namespace posicast
