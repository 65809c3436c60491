#pragma once
// The paper's closed-form R-values. H > 0 is the step height, d >= 0 the dead-zone width,
// K = T/t_r (eq. 19) the rate-limit severity. Results are |R| in command units.
// Each function is derived again in docs/theory.md, where the printed typos are listed.
// Contract: O(1), pure; throws Error on H <= 0, d < 0, K <= 0, zeta outside [0, 1) or outside
// an equation's domain (named in each comment). The generalized forms at the end are O(impulses).
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/mode.hpp"
#include "posicast/rt/shaper.hpp"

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

// Eqs. (11)-(12), (14), (26) and (28) generalized to any shaper (docs/theory.md, "Any shaper
// through the dead-zone"). The step H*1(t) shaped by the impulses (a_i, t_i) is the staircase of
// levels L_k = sum_{i<=k} H a_i on [t_k, t_{k+1}); a static map f with f(0) = 0 turns it into the
// staircase f(L_k) with the same times, so with jumps D_k = f(L_k) - f(L_{k-1}) (L_0 = 0):
//   R = sum_k D_k e^{sigma (t_k - t_f)} e^{i wd t_k},   t_f = the last t_k with D_k != 0,
// the R-value of eq. (7) and t_f of eq. (6) in the convention of analysis/r_value.hpp (R = 0 and
// t_f = the first impulse's time if nothing passes). Exact for every shaper (any signs and any
// gain, so also UM-ZV or a custom mixed-sign sequence) and any step H (either sign, 0 gives 0):
// the maps are applied level by level exactly as the blocks of rt/actuator.hpp define them, with
// the levels summed in impulse order as shape() does, so a level on a block's threshold (or a
// mixed-sign level of exactly 0, which the inverse dead-zone keeps at 0) is treated alike.
// Evaluated in double precision: error ~ 1e-16 (sum |D_k|) plus the rounding of wd t_k.
// The mode is the plant's: the shaper may be designed for any other (or none). Throws Error on
// non-finite H, d or d_m outside [0, 1e150] (the blocks' own range), or a result that overflows.

// Eq. (12) generalized: f = the dead-zone of width d (d = 0: the shaper's linear residual H R_shaper).
RValue shaped_step_deadzone(const Shaper& shaper, const Mode& mode, double H, double d);

// Eqs. (26)/(28) generalized: f = dead-zone(d) after inverse dead-zone(d_m), the order of Fig. 12.
// For L > 0, f(L) = max(L + d_m - d, 0) (with the blocks' rounding), f(0) = 0, f odd.
RValue shaped_step_inverse_deadzone(const Shaper& shaper, const Mode& mode, double H, double d, double d_m);

// The same staircase through the drive beyond the paper, without a rate limiter (docs/theory.md,
// "The drive beyond the paper"): the levels L_k go one after the other through the blocks of
// make_drive_chain(drive), as rt/actuator.hpp defines them: the inverse dead-zone, the dead-zone
// (symmetric, or asymmetric with d_neg = drive.deadzone_negative), the saturation, and the
// backlash, which keeps its output from level to level (y_k = clamp(y_{k-1}, f(L_k) -+ b)) and so
// still gives a staircase on the same times. H of either sign: an asymmetric dead-zone is not odd.
// Throws Error if the drive has a rate limit or an invalid parameter (its Status message).
RValue shaped_step_drive(const Shaper& shaper, const Mode& mode, double H, const Drive& drive);

}  // namespace posicast::closed_form
