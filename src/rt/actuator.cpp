#include "posicast/rt/actuator.hpp"

namespace posicast {

double block_parameter(const Block& block) noexcept {
  return std::visit([](const auto& b) noexcept { return b.parameter(); }, block);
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
  if (drive_has(drive, BlockKind::asymmetric_deadzone)) {
    const Expected<AsymmetricDeadZone> b =
        AsymmetricDeadZone::make(drive.deadzone.value_or(0.0), *drive.deadzone_negative);
    if (!b) return {b.status(), b.got()};
    chain.then(*b);
  } else if (drive_has(drive, BlockKind::deadzone) &&  // deadzone_negative alone: the same width on both sides
             !append<DeadZone>(chain, drive.deadzone.value_or(*drive.deadzone_negative), status, got)) {
    return {status, got};
  }
  if (drive.saturation && !append<Saturation>(chain, *drive.saturation, status, got)) return {status, got};
  if (drive.rate_limit && !append<RateLimiter>(chain, *drive.rate_limit, status, got)) return {status, got};
  if (drive.backlash && !append<Backlash>(chain, *drive.backlash, status, got)) return {status, got};
  return chain;
}

namespace {
// Eq. (19) either way, y = x |H| / T (rate from K) or y = x T / |H| (K from a rate): checks the
// arguments and that y is a usable K or rate.
Expected<double> eq19(double x, Status bad_x, double H, double period, bool from_K) noexcept {
  if (!valid::positive(x)) return {bad_x, x};
  if (!valid::finite(H) || H == 0.0) return {Status::bad_height, H};
  if (!valid::positive(period)) return {Status::bad_period, period};
  const double y = from_K ? x * std::abs(H) / period : x * period / std::abs(H);
  if (!valid::positive(y)) return {from_K ? Status::bad_rate_limit : Status::bad_K, y};  // over- or underflow
  return y;
}
}  // namespace

Expected<double> rate_limit_for_K(double K, double H, double period) noexcept {
  return eq19(K, Status::bad_K, H, period, true);
}

Expected<Drive> resolve_drive(const DriveRequest& request, double H, double period) noexcept {
  Drive drive = request;
  if (request.K && request.rate_limit) return Status::K_with_rate_limit;
  if (request.K) {
    const Expected<double> rate = rate_limit_for_K(*request.K, H, period);
    if (!rate) return {rate.status(), rate.got()};
    drive.rate_limit = *rate;
  }
  return drive;
}

Expected<double> K_for_rate_limit(double rate, double H, double period) noexcept {
  return eq19(rate, Status::bad_rate_limit, H, period, false);
}

}  // namespace posicast
