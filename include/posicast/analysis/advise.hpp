#pragma once
// Sec. 4.1 of the paper as a computation: given a mode, a shaper, a step of height H and a
// dead-zone whose width d is only known to lie in [lo, hi], which inverse dead-zone width d_m
// (eq. 25) minimizes the worst-case residual vibration over that range, and is it better than no
// inverse at all?
//
// |R|(d_m, d) is the magnitude of predict()'s exact R-value (eq. 7, t_f the settle time) of the
// step through shaper -> inverse dead-zone d_m -> dead-zone d (no rate limit), in command units
// (divide by |H| for the paper's normalized axes). Dead-zone and inverse are odd, so a step of -H
// gives the |R| of +H; |H| is used.
//
// Method (exact up to rounding, no sampling):
// - The two blocks compose to x -> sgn(x) max(|x| - c, 0), c = d - d_m, so |R| depends on c only:
//   |R| = g(d - d_m). The shaped step is a staircase of levels s_k; on each interval of c between
//   consecutive |s_k| the set of levels the dead-zone swallows is fixed, R is affine in c with a
//   fixed t_f, and g = |affine| is convex. So the worst case over d in [lo, hi] for a fixed d_m
//   (the sup of g over the window [lo - d_m, hi - d_m]) is the largest of g at the window's ends,
//   at the breakpoints inside and g's one-sided limits there (g can jump only when a level change
//   vanishes at t_f): evaluated exactly.
// - The worst case as a function of p = lo - d_m is convex between the events where a window end
//   crosses a breakpoint; each such interval is minimized by golden section to a bracket of
//   1e-13 S, S = max(max_k |s_k|, hi) (the interval beyond the last event is bracketed by
//   doubling), and every event point is evaluated too. The minimum is global over d_m in
//   [0, 1e150].
// Accuracy: mitigated.value is the exact worst case of the d_m returned (to rounding, ~1e-15 S)
// and exceeds the true minimax by at most n 1e-13 S (n impulses: g's slope in c is at most
// sum |a_k| e^0 <= n for a positive unity-gain shaper); d_m is within 1e-13 S of a minimizer when
// the minimizer is unique (ZV: the midpoint (lo + hi)/2 of the range, tests). When d_m = 0 is as
// good as the best found within 1e-12 S, d_m = 0 is returned and mitigate is false.
// Cost: O(n^2) per evaluation, O(n^3) evaluations of ~70 steps: microseconds for the paper's
// shapers.
// Contract: throws ArgumentError ("step") for H not finite or 0, ("deadzone_range") for lo or hi
// not in [0, 1e150] or lo > hi, and the
// shaper's own errors (design_shaper). lo == hi (a known width) is allowed: d_m = d, worst 0 for a
// positive shaper.
#include <complex>

#include "posicast/rt/mode.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

struct WorstCase {
  double value = 0.0;  // sup over d in [lo, hi] of |R|(d_m, d), command units
  double d = 0.0;      // where it occurs (a one-sided limit there, if g jumps at that d)
};

struct DeadzoneAdvice {
  double d_m = 0.0;       // inverse dead-zone width to use (0: no inverse)
  WorstCase mitigated;    // the worst case over the range with d_m
  WorstCase unmitigated;  // the worst case with no inverse (d_m = 0)
  bool mitigate = false;  // mitigated.value < unmitigated.value
};

// |R| of the step H through shaper, inverse dead-zone d_m, dead-zone d, at `mode` (the fast
// evaluation the search uses; equal to predict()'s to rounding, tests/analysis/test_advise.cpp).
double step_deadzone_vibration(const Shaper& shaper, const Mode& mode, double H, double d_m, double d);

// The worst case over d in [lo, hi] for a fixed d_m >= 0.
WorstCase worst_case_over_deadzone(const Shaper& shaper, const Mode& mode, double H, double d_m, double lo, double hi);

// The minimax inverse dead-zone width for d in [lo, hi]. `spec` is designed for `mode` unless its
// modes say otherwise (as in predict).
DeadzoneAdvice advise_inverse_deadzone(const Mode& mode, const ShaperSpec& spec, double H, double lo, double hi);
DeadzoneAdvice advise_inverse_deadzone(const Shaper& shaper, const Mode& mode, double H, double lo, double hi);

}  // namespace posicast
