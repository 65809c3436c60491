#include "posicast/closed_form.hpp"

#include <cmath>
#include <complex>
#include <numbers>

#include "posicast/error.hpp"

namespace posicast::closed_form {

namespace {
constexpr double pi = std::numbers::pi;
using cplx = std::complex<double>;
const cplx j{0.0, 1.0};

// e^{-pi zeta/sqrt(1-zeta^2)} = e^{-sigma t2}: the decay over the ZV shaper's duration.
double zv_decay(double zeta) {
  require(check::damping_ratio(zeta), "zeta");
  return std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta));
}
double zv_a1(double zeta) { return 1.0 / (1.0 + zv_decay(zeta)); }  // eq. (2) rewritten

void check_step(double H, double d) {
  require(check::positive(H), "H");
  require(check::non_negative(d), "d");
}
void check_K(double K) { require(check::positive(K), "K"); }
}  // namespace

double zv_step_deadzone(double H, double d, double zeta) {  // eq. (12)
  check_step(H, d);
  const double a1 = zv_a1(zeta);
  if (d < a1 * H) return d * zv_decay(zeta);
  if (d < H) return H - d;
  return 0.0;
}

double step_deadzone(double H, double d) {  // eq. (14)
  check_step(H, d);
  return d < H ? H - d : 0.0;
}

double rate_limited_step(double H, double K) {  // eq. (18)
  check_step(H, 0.0);
  check_K(K);
  return std::abs(K * H / (2.0 * pi * j) * (1.0 - std::exp(2.0 * pi * j / K)));
}

double rate_limited_zv_step_deadzone(double H, double d, double K) {  // eqs. (20)-(23)
  check_step(H, d);
  check_K(K);
  if (K < 1.0) throw Error("K must be >= 1 for eq. (20): the two ramps would overlap");
  if (d >= H) return 0.0;
  const cplx c = K * H / (2.0 * pi * j);
  if (d < 0.5 * H) {
    const double ta = 2.0 * pi / K * (0.5 - d / H);  // eq. (21)
    const double tb = pi / K * (1.0 + K);            // eq. (22)
    return std::abs(c * (std::exp(j * ta) + std::exp(j * tb)));
  }
  const double tc = pi / K * (2.0 - 2.0 * d / H + K);  // eq. (23), with d/H for the printed d
  return std::abs(c * (1.0 + std::exp(j * tc)));
}

double rate_limit_ratio(double H, double d, double K) {  // eq. (16) = (20)/(18)
  const double unit = rate_limited_step(H, K);
  if (!(unit > 1e-12 * H))
    throw Error("the rate-limited unit step leaves no vibration at this K: eq. (16) is undefined");
  return rate_limited_zv_step_deadzone(H, d, K) / unit;
}

double zv_step_inverse_deadzone_abs(double H, double D, double zeta) {  // eqs. (28)-(29)
  require(check::positive(H), "H");
  require(check::finite(D), "D");
  const double a1 = zv_a1(zeta);
  if (D <= -H) return 0.0;
  if (D <= -a1 * H) return std::abs(H + D);
  return std::abs(D) * zv_decay(zeta);
}

double zv_step_inverse_deadzone(double H, double d, double E, double zeta) {  // eqs. (26)-(27)
  check_step(H, d);
  require(check::finite(E), "E");
  if (E < -1.0) throw Error("E must be >= -1 (d_m = d (1 + E) cannot be negative)");
  const double dm = d * (1.0 + E);
  const double a1 = zv_a1(zeta);
  if (d < a1 * H + dm) return std::abs(d * E) * zv_decay(zeta);
  if (d < H + dm) return std::abs(H + d * E);
  return 0.0;
}

}  // namespace posicast::closed_form
