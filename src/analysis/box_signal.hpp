#pragma once
// The residual R of one drive output as a sum over its knots, and the largest |R| over the box's
// frequencies and damping ratios with its certified bound (include/posicast/analysis/box_design.hpp
// states the method). Private to the analysis library.
#include <complex>
#include <limits>
#include <optional>
#include <vector>

#include "golden.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/piecewise_linear.hpp"

namespace posicast::box {

// R = sum_k (jump_k + dslope_k / lambda) e^{lambda tau_k}, tau_k = t_k - t_f <= 0 (eq. 7 written
// over the knots of a piecewise-linear y: its jumps and its changes of slope). The knots as three
// arrays of `count` terms, padded with zero terms to a multiple of 4 (the phasor kernel's lanes).
struct Signal {
  std::vector<double> tau, jump, dslope;
  std::size_t count = 0;
  double tf = 0.0;
  double m2 = 0.0;  // sum of |y'| (t_f - t)^2 over the signal (jumps as point masses)
  double m1 = 0.0;  // sum of |y'| (t_f - t)
};

Signal signal_of(const PiecewiseLinear& y);
std::complex<double> r_of(const Signal& s, double wn, double zeta) noexcept;

// A comparison's threshold: the caller needs a worst only when it is below `value` (or equal to it,
// unless ties_lose); one found above it has lost, whatever the rest of its search would add.
struct Cut {
  double value = std::numeric_limits<double>::infinity();
  bool ties_lose = false;
  bool none() const noexcept { return value == std::numeric_limits<double>::infinity(); }
  bool loses(double v) const noexcept { return ties_lose ? v >= value : v > value; }
};
// The largest |R| of one signal over wn x zeta: the value found, where, the largest |R| / w_d
// found, and (when the grid is fine enough for it) the certified bound over every cell.
struct PlantWorst {
  double value = 0.0, wn = 0.0, zeta = 0.0, sway = 0.0, bound = 0.0;
  double reach = 0.0;  // > 0: left unrefined, and no point of the plant reaches it (|R|)
};
// With a cut, the search stops after the grid when the grid's largest / scale already loses to it;
// and when the grid's bound with its rounding allowance once more, `reach`, is below `floor` (|R|,
// the largest a caller already has) and reach / the box's lowest w_d below `sway_floor`: no point
// of the plant passes either, so its value and sway stay the grid's.
PlantWorst worst_over_plant(const Signal& s, Interval wn, Interval zeta, BoxSearch search, double certify_to,
                            Cut cut = {}, double scale = 1.0, double floor = 0.0,
                            double sway_floor = std::numeric_limits<double>::infinity());
// The knot terms worst_over_plant evaluates on its grid.
double plant_cost(const Signal& s, Interval wn, Interval zeta, BoxSearch search, double certify_to);

struct Bounded {
  BoxWorst worst;  // lost: only worst.value, the largest |R|/H of a width, already past the cut
  bool lost = false;
};
// worst_over_box, stopped once a width's worst (coarse and fine; certified searches take no cut)
// has lost to `cut`: then on one thread, the widths from *first on (set to the width that lost, or
// where the worst is). Otherwise the same worst, bit for bit (a coarse one's sway excepted: there a
// width whose grid cannot pass the largest value so far is not refined, and its sway is the grid's;
// on one thread, a fine or certified search refines only the widths that can pass the largest value
// or sway so far, or that can matter to the golden section in the width).
Bounded worst_unless(const Shaper& shaper, double d_m, const UncertainBox& b, BoxSearch search, unsigned threads,
                     Cut cut, std::size_t* first = nullptr);

// The inverse dead-zone width minimizing the worst over the box (coarse searches), and the worst
// with it evaluated at `search` unless it loses to `cut`; the scan of widths and the last search
// on `threads` threads.
struct InverseChoice {
  double d_m = 0.0;
  Bounded worst;
};
InverseChoice choose_inverse(const Shaper& shaper, const UncertainBox& b, BoxSearch search, unsigned threads = 1,
                             Cut cut = {});
// choose_inverse in two steps: the width, which depends on the shaper and the box alone (neither
// the search nor the cut), with its coarse worst when the search evaluated it whole; then the worst
// with it. A caller that meets a shaper again may keep the first step's answer.
struct InverseWidth {
  double d_m = 0.0;
  std::optional<BoxWorst> coarse;
};
InverseWidth inverse_width(const Shaper& shaper, const UncertainBox& b, unsigned threads = 1);
// Its scan's cells (top / kInverseScan) and golden section's steps over the best cell and its
// neighbours: a final bracket of 2 top / 12 0.618^14 ~ 2e-4 top (20 steps, 1.3e-5 top, moved the
// worsts by at most 1e-5 H on nine boxes and no design's feasibility, for 6 % more time).
inline constexpr int kInverseScan = 12, kInverseSteps = 14;
InverseChoice with_inverse(const Shaper& shaper, const UncertainBox& b, const InverseWidth& w, BoxSearch search,
                           unsigned threads = 1, Cut cut = {});

// About how many knot terms of R one evaluation at `search` takes (its grids from the shaped
// command's knots): what design_for_box checks against its max_evaluations before it starts.
double evaluation_cost(const Shaper& shaper, const UncertainBox& b, BoxSearch search);

// Golden section for the maximum of f on [lo, hi]: {argmax, max} after `steps` steps. f(x, floor,
// ties_lose) may return, in place of f(x), any value below floor (at or below it when ties_lose)
// once it knows f(x) is: such a point loses its one comparison, against the point kept, and is
// never compared again, so the result is the same as with f(x) itself (the winners' values are
// exact).
template <class F>
std::pair<double, double> golden_max_above(F&& f, double lo, double hi, int steps) {
  constexpr double g = detail::kGolden, none = -std::numeric_limits<double>::infinity();
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1, none, false);
  double f2 = f(x2, f1, false);  // x2 loses below f1: ties keep x2
  for (int i = 0; i < steps; ++i) {
    if (f1 > f2) hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = f(x1, f2, true);
    else lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = f(x2, f1, false);
  }
  return f1 > f2 ? std::pair{x1, f1} : std::pair{x2, f2};
}
template <class F>
std::pair<double, double> golden_max(F&& f, double lo, double hi, int steps) {
  return golden_max_above([&](double x, double, bool) { return f(x); }, lo, hi, steps);
}

}  // namespace posicast::box
