#pragma once
// A lightly damped vibration mode: natural frequency wn (rad/s) and damping ratio zeta.
#include <complex>

namespace posicast {

class Mode {
 public:
  // Throws posicast::Error unless wn is finite and > 0 and zeta is in [0, 1).
  explicit Mode(double wn, double zeta = 0.0);
  static Mode from_hz(double freq_hz, double zeta = 0.0);

  double wn() const noexcept { return wn_; }
  double zeta() const noexcept { return zeta_; }
  double freq_hz() const noexcept;
  double wd() const noexcept { return wd_; }        // damped frequency wn*sqrt(1 - zeta^2)
  double sigma() const noexcept { return zeta_ * wn_; }  // decay rate zeta*wn
  double period() const noexcept;                   // T = 2*pi/wn, the T of eq. (19)
  double damped_period() const noexcept;            // 2*pi/wd
  // sigma + i*wd: the exponent of eq. (7); R weighs dy(t) by exp(lambda*t).
  std::complex<double> lambda() const noexcept { return {sigma(), wd_}; }

 private:
  double wn_;
  double zeta_;
  double wd_;
};

}  // namespace posicast
