#pragma once
// The paper's closed-form R-values. H > 0 is the step height, d >= 0 the dead-zone width,
// K = T/t_r (eq. 19) the rate-limit severity. Results are |R| in command units.
// Each function is derived again in docs/theory.md, where the printed typos are listed.
// Contract: O(1), pure; throws Error on H <= 0, d < 0, K <= 0, zeta outside [0, 1) or outside
// an equation's domain (named in each comment).

namespace posicast::closed_form {

// Eq. (12), ZV-shaped step through a dead-zone, any zeta:
// d e^{-pi zeta/sqrt(1-zeta^2)} for d < A1 H; H - d for A1 H <= d < H; 0 beyond.
// (The printed exponent -pi zeta sqrt(1-zeta^2) is a typo.)
double zv_step_deadzone(double H, double d, double zeta);

// Eq. (14), unshaped step through a dead-zone: |H - d| for d < H, else 0.
double step_deadzone(double H, double d);

// Eq. (18), undamped, rate-limited step of height H reaching H in t_r = T/K:
// |K H/(2 pi j) (1 - e^{2 pi j/K})| = (K H/pi) |sin(pi/K)|.
double rate_limited_step(double H, double K);

// Eqs. (20)-(23), undamped ZV-shaped step through a dead-zone then a rate limit of H K/T.
// Valid when the two ramps do not overlap: K >= 1 - 2d/H, or d >= H/2 (one ramp). t_c of eq. (23)
// reads (pi/K)(2 - 2d/H + K): the printed form drops the 1/H. Evaluated in the equivalent form
// (KH/pi)|sin(pi x/(KH))|, x = d or H - d, which keeps full precision at large K.
double rate_limited_zv_step_deadzone(double H, double d, double K);
bool rate_limited_zv_step_deadzone_applies(double H, double d, double K);

// Eq. (16) with (20)/(18): P^_ynp / (H P^_unit), the surface of Fig. 9.
double rate_limit_ratio(double H, double d, double K);

// Eqs. (26)-(27): ZV-shaped step, inverse dead-zone with d_m = d (1 + E), then dead-zone d.
double zv_step_inverse_deadzone(double H, double d, double E, double zeta);

// Eqs. (28)-(29): the same in terms of the absolute error D = d_m - d.
double zv_step_inverse_deadzone_abs(double H, double D, double zeta);

}  // namespace posicast::closed_form
