#include "posicast/analysis/closed_form.hpp"

#include <cmath>
#include <numbers>

#include "posicast/analysis/check.hpp"

namespace posicast::closed_form {

namespace {
constexpr double pi = std::numbers::pi;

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

// A ramp of height x at the rate H K / T, undamped: |(KH/2 pi j)(e^{2 pi j x/(KH)} - 1)|, written
// as a sine so that it keeps full precision for large K (the exponential form cancels).
double ramp_r(double x, double H, double K) { return K * H / pi * std::abs(std::sin(pi * x / (K * H))); }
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
  return ramp_r(H, H, K);
}

bool rate_limited_zv_step_deadzone_applies(double H, double d, double K) {
  return d >= 0.5 * H || K >= 1.0 - 2.0 * d / H;
}

double rate_limited_zv_step_deadzone(double H, double d, double K) {  // eqs. (20)-(23)
  check_step(H, d);
  check_K(K);
  if (!rate_limited_zv_step_deadzone_applies(H, d, K))
    throw Error("eq. (20) needs K >= 1 - 2d/H: the two ramps would overlap");
  if (d >= H) return 0.0;
  // Eq. (20) with t_a, t_b of (21)-(22): e^{j t_a} + e^{j t_b} = e^{j pi/K}(e^{-2 pi j d/(KH)} - 1),
  // so |R| = ramp_r(d). With t_c of (23) (d/H for the printed d): 1 + e^{j t_c} gives ramp_r(H - d).
  return d < 0.5 * H ? ramp_r(d, H, K) : ramp_r(H - d, H, K);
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
