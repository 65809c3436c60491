#pragma once
// A lightly damped vibration mode: natural frequency wn (rad/s) and damping ratio zeta.
// Contract: wn in [1e-9, 1e9] rad/s, zeta in [0, 1); a Mode that exists satisfies both.
// Real-time safety: value type, all accessors noexcept; make() neither allocates nor throws.
#include <complex>

#include "posicast/rt/status.hpp"

namespace posicast {

class Mode {
 public:
  // Status::bad_wn or bad_zeta when out of range.
  static Expected<Mode> make(double wn, double zeta = 0.0) noexcept;
  // From a frequency in Hz: Status::bad_frequency unless finite and > 0, then as make().
  static Expected<Mode> make_hz(double freq_hz, double zeta = 0.0) noexcept;
#if defined(__cpp_exceptions)
  explicit Mode(double wn, double zeta = 0.0) : Mode(make(wn, zeta).value()) {}  // throws Error
  static Mode from_hz(double freq_hz, double zeta = 0.0) { return make_hz(freq_hz, zeta).value(); }
#endif

  double wn() const noexcept { return wn_; }
  double zeta() const noexcept { return zeta_; }
  double freq_hz() const noexcept;
  double wd() const noexcept { return wd_; }             // damped frequency wn*sqrt(1 - zeta^2)
  double sigma() const noexcept { return zeta_ * wn_; }  // decay rate zeta*wn
  double period() const noexcept;                        // T = 2*pi/wn, the T of eq. (19)
  double damped_period() const noexcept;                 // 2*pi/wd
  // sigma + i*wd: the exponent of eq. (7); R weighs dy(t) by exp(lambda*t).
  std::complex<double> lambda() const noexcept { return {sigma(), wd_}; }

 private:
  Mode(double wn, double zeta, double wd) noexcept : wn_(wn), zeta_(zeta), wd_(wd) {}
  double wn_;
  double zeta_;
  double wd_;
};

}  // namespace posicast
