#include "posicast/mode.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "posicast/error.hpp"

namespace posicast {

namespace check {
std::string finite(double x) {
  return std::isfinite(x) ? std::string{} : fmt::format("must be a finite number, got {}", x);
}
std::string positive(double x) {
  if (!std::isfinite(x) || x <= 0.0) return fmt::format("must be a finite number > 0, got {}", x);
  return {};
}
std::string non_negative(double x) {
  if (!std::isfinite(x) || x < 0.0) return fmt::format("must be a finite number >= 0, got {}", x);
  return {};
}
std::string natural_frequency(double wn) {
  if (!std::isfinite(wn) || wn < 1e-9 || wn > 1e9)
    return fmt::format("must be a finite number in [1e-9, 1e9] rad/s, got {}", wn);
  return {};
}
std::string damping_ratio(double zeta) {
  if (!std::isfinite(zeta) || zeta < 0.0 || zeta >= 1.0)
    return fmt::format("must be in [0, 1), got {}", zeta);
  return {};
}
}  // namespace check

void require(const std::string& problem, const char* name) {
  if (!problem.empty()) throw Error(fmt::format("{} {}", name, problem));
}

Mode::Mode(double wn, double zeta) : wn_(wn), zeta_(zeta) {
  require(check::natural_frequency(wn), "wn");
  require(check::damping_ratio(zeta), "zeta");
  wd_ = wn * std::sqrt(1.0 - zeta * zeta);
}

Mode Mode::from_hz(double freq_hz, double zeta) {
  require(check::positive(freq_hz), "frequency");
  return Mode(2.0 * std::numbers::pi * freq_hz, zeta);
}

double Mode::freq_hz() const noexcept { return wn_ / (2.0 * std::numbers::pi); }
double Mode::period() const noexcept { return 2.0 * std::numbers::pi / wn_; }
double Mode::damped_period() const noexcept { return 2.0 * std::numbers::pi / wd_; }

}  // namespace posicast
