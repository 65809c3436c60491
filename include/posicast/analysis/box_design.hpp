#pragma once
// Design for everything uncertain at once, through the actual drive: a box of natural frequencies
// (or cable lengths), damping ratios and dead-zone widths, a drive with its fixed blocks (rate
// limit, saturation, backlash), and the move. Sec. 4.1 of the paper (the inverse dead-zone d_m,
// eq. 25, for a width known to lie in a range) generalized to the whole box and to any drive; the
// shaper chosen jointly with d_m (docs/theory.md, "Design over a box").
//
// The residual of a design is |R|/H, eq. (7)-(8): R of the drive's exact output (eq. 7, t_f its
// own settle time) over H, the command's largest |value| (a step's height, a move's speed).
//
// The worst over the box, worst_over_box (method and bound in docs/theory.md):
// - R is written as sum_k (J_k + S_k / lambda) e^{lambda (t_k - t_f)} over the output's knots t_k
//   (J_k its jump there, S_k its change of slope, lambda = wn (zeta + i sqrt(1 - zeta^2))), so its
//   second derivatives in wn and zeta have explicit bounds M_w = sum w_k (t_f - t_k)^2 (w_k the
//   knot's |J_k|, or |slope| integrated over a ramp) and M_z = wn^2 M_w / (1 - zeta^2) + wn
//   sum w_k (t_f - t_k) / (1 - zeta^2)^{3/2}; on a grid of steps h_w, h_z the largest |R| in a
//   cell is at most its corners' largest plus (h_w^2 M_w + h_z^2 M_z) / 8 (bilinear interpolation
//   of a complex function; |the interpolant| <= its corners').
// - The dead-zone widths move the drive's output by at most their change (every block is
//   1-Lipschitz in the sup norm), so |R| moves by at most (1 + wn t_f) times it (integration by
//   parts): between width samples h_d apart the bound adds (1 + wn_hi t_f) h_d / 2, and the
//   factor e^{sigma_max (t_f,max - t_f,min)} over the cell's corners covers the settle time moving
//   with the width (taken to stay within its corners' between them).
// - The search: every grid point, then golden section around the largest local maxima in wn,
//   zeta and the width (the widths also at each staircase level, where a dead-zone swallows a
//   level and |R| can jump). `value` is the largest |R|/H found (a lower bound, attained);
//   `bound` (BoxSearch::certified) the verified upper bound; their gap is the search's accuracy.
// Contract: throws ArgumentError naming "freq_range", "zeta_range", "deadzone_range" or "step"
// for an empty or invalid box, and what make_drive_chain refuses. O(grid x knots).
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/mode.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

struct Interval {
  double lo = 0.0, hi = 0.0;  // lo <= hi; lo == hi: a known value
  double mid() const noexcept { return 0.5 * (lo + hi); }
  bool known() const noexcept { return lo == hi; }
};

struct UncertainBox {
  Interval wn{1.0, 1.0};                      // rad/s, 0 < lo
  Interval zeta{0.0, 0.0};                    // in [0, 0.9]
  Interval deadzone{0.0, 0.0};                // the dead-zone's width d (its positive side's, if asymmetric)
  std::optional<Interval> deadzone_negative;  // an asymmetric dead-zone's negative side
  Drive drive;  // the fixed blocks: rate_limit, saturation, backlash (its dead-zone and inverse are ignored)
  PiecewiseLinear command = PiecewiseLinear::step(1.0);  // the move: a step H, or a velocity profile
};

// Where in the box.
struct BoxPoint {
  double wn = 0.0, zeta = 0.0, d = 0.0;
  double d_negative = 0.0;  // = d unless the dead-zone is asymmetric
};

enum class BoxSearch : unsigned char {
  coarse,     // ~12 points per oscillation of |R| in wn, few widths: for searches
  fine,       // 4x finer, refined by golden section around the largest maxima
  certified,  // fine, plus the grids the bound needs to come within ~5e-3 H of the value (measured;
              // 1e-2 with an asymmetric dead-zone, whose two widths' grid is capped at 120 per side;
              // far more in a damped box whose settle time moves with the width: docs/theory.md)
};

struct BoxWorst {
  double value = 0.0;  // the largest |R|/H found (attained at `at`)
  BoxPoint at;
  double sway = 0.0;  // the largest |R| / w_d found (for a velocity command: a pendulum's sway, position units)
  std::optional<double> bound;  // certified: no point of the box exceeds it
};

// The worst |R|/H of `command` through shaper -> inverse dead-zone d_m (0: none) -> the box's drive,
// its dead-zone widths searched on `threads` threads (0: std::thread::hardware_concurrency()); the
// result is the same, bit for bit, for any count.
BoxWorst worst_over_box(const Shaper& shaper, double d_m, const UncertainBox& box,
                        BoxSearch search = BoxSearch::certified, unsigned threads = 1);
// About how many knot terms of R worst_over_box(filter, ., box, search) evaluates (a few ns each; it
// grows with the box's frequency span, its widths' span and the shaped command's knots): what a
// caller checks against its limit before the work.
double box_evaluation_cost(const Shaper& filter, const UncertainBox& box, BoxSearch search = BoxSearch::certified);
// The worst V of the shaper alone over the box's frequencies and damping (no drive, a unit step).
BoxWorst worst_linear_over_box(const Shaper& shaper, const UncertainBox& box, BoxSearch search = BoxSearch::fine);

// Sec. 4.1 over the box: the inverse dead-zone width d_m in [0, 1.5 d_hi] that minimizes the worst
// residual over the box (a scan of 13 widths, then golden section around the best: the worst is
// not convex in d_m once a rate limit acts). d_m = 0 and mitigate false when no width does better.
struct BoxAdvice {
  double d_m = 0.0;
  BoxWorst mitigated, unmitigated;
  bool mitigate = false;
};
BoxAdvice advise_over_box(const Shaper& shaper, const UncertainBox& box, unsigned threads = 1);  // as worst_over_box

// What "best" means among the candidates that meet vtol: the shortest, or the least smoothing
// (Klipper's, analysis/smoothing.hpp, at the printer's accel and square-corner velocity).
enum class BoxObjective : unsigned char { duration, smoothing };

struct PrinterMotion {
  double accel = 5000.0;  // mm/s^2 (Klipper's default)
  double scv = 5.0;       // mm/s
};

struct BoxOptions {
  double vtol = 0.05;                  // on V (linear) and on |R|/H through the drive, over the box
  bool compensate = false;             // choose d_m jointly with the shaper
  std::optional<double> max_duration;  // s
  bool within_max_duration(double duration) const noexcept { return !max_duration || duration <= *max_duration; }
  std::vector<ShaperType> families;  // empty: every designable family but none
  BoxObjective objective = BoxObjective::duration;
  std::optional<PrinterMotion> printer;  // smoothing and max_accel per candidate (needed by smoothing)
  // Also each family's trade-off: front_points design frequencies log-spaced over the scan's range
  // (BoxCandidate::front; 0: none), for the Pareto plot of duration against the worst.
  int front_points = 0;
  // Refuse a box whose search would evaluate more knot terms of R than this (LimitError naming a
  // range and max_evaluations), estimated before any work.
  std::size_t max_evaluations = 1'000'000'000;
  // The families are designed on this many threads (0: std::thread::hardware_concurrency()); the
  // design is the same, bit for bit, for any count.
  unsigned threads = 1;
};

struct BoxCandidate {
  ShaperType type = ShaperType::zv;
  Mode design{1.0};  // the design mode: its frequency searched, its damping the box's middle
  Shaper shaper;
  double d_m = 0.0;
  BoxWorst linear;        // V over wn x zeta
  BoxWorst residual;      // |R|/H through the drive over the whole box (certified)
  bool feasible = false;  // linear and residual (found, not the bound) <= vtol (1 + 1e-6), duration <= max_duration
  // Feasible, and the verified bounds of linear and residual (the certified search's) <= vtol: no
  // point of the box exceeds vtol. False where feasible holds only for the worst found.
  bool certified = false;
  std::optional<double> smoothing, max_accel;  // with BoxOptions::printer: mm, mm/s^2
  struct FrontPoint {
    double design_wn, duration, d_m, linear, residual;  // residual: the fine search's worst |R|/H
  };
  std::vector<FrontPoint> front;  // with BoxOptions::front_points, by rising design frequency
  // A banded family's (si, um_si) design: its band of ratios of design.wn() and the vtol it keeps
  // over it, the box's range widened and vtol tightened until the box meets vtol (design_for_box).
  struct Band {
    double low, high, vtol;
  };
  std::optional<Band> band;
  // The vtol the family was designed for, where it takes one: a banded family's band->vtol; an EI
  // family's (unity-magnitude or not) vtol tightened by 2^(-k/4) until the box meets vtol at the
  // highest design frequency (design_for_box).
  std::optional<double> design_vtol;
};

struct BoxDesign {
  std::vector<BoxCandidate> candidates;  // one per family that designs here
  std::vector<std::string> skipped;      // "family: why"
  std::size_t chosen = 0;                // the best feasible (objective), else the lowest worst
  bool feasible = false;                 // whether the chosen one meets vtol
  bool certified = false;                // whether the chosen one is certified to (BoxCandidate::certified)
};

// Each family's shortest design whose worst over the box meets vtol: its design frequency (the
// design damping held at the box's middle) scanned from the box's lowest / 1.25 up to 1.25x its
// highest (or to where the box's lowest frequency meets the lower edge of the family's band), then
// the largest that meets vtol found by bisection (the duration falls as the design frequency
// rises), and islands of feasible frequencies narrower than the scan's step sought above it; a
// family that takes vtol (the EI families) also at design vtols tightened by 2^(-k/4)
// (BoxCandidate::design_vtol); with `compensate` d_m chosen for each (advise_over_box). A banded
// family (si, um_si) is designed at the box's middle frequency for the box's frequencies and vtol;
// when the box's damping range, dead-zones or drive leave more than vtol, its band widened and its
// design vtol tightened, the shortest design on that grid's feasible boundary (at most 26 designs;
// box_banded.cpp). When none meets vtol, the design of the lowest worst (of those within
// max_duration, if any is; each family's fallback too, where one of its designs is that short).
// Throws ArgumentError as worst_over_box, and "vtol", "max_duration", "objective" (smoothing
// without a printer); LimitError naming the range whose collapse cuts the estimated cost most
// ("freq_range", "zeta_range", "deadzone_range") and "max_evaluations". Thread safety: every
// function here may be called concurrently (they share no state).
BoxDesign design_for_box(const UncertainBox& box, const BoxOptions& options);

}  // namespace posicast
