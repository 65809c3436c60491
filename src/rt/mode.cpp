#include "posicast/rt/mode.hpp"

#include <cmath>
#include <numbers>

namespace posicast {

Expected<Mode> Mode::make(double wn, double zeta) noexcept {
  if (!valid::natural_frequency(wn)) return {Status::bad_wn, wn};
  if (!valid::damping_ratio(zeta)) return {Status::bad_zeta, zeta};
  return Mode(wn, zeta, wn * std::sqrt(1.0 - zeta * zeta));
}

Expected<Mode> Mode::make_hz(double freq_hz, double zeta) noexcept {
  if (!valid::positive(freq_hz)) return {Status::bad_frequency, freq_hz};
  return make(2.0 * std::numbers::pi * freq_hz, zeta);
}

double Mode::freq_hz() const noexcept { return wn_ / (2.0 * std::numbers::pi); }
double Mode::period() const noexcept { return 2.0 * std::numbers::pi / wn_; }
double Mode::damped_period() const noexcept { return 2.0 * std::numbers::pi / wd_; }

}  // namespace posicast
