#pragma once
// Frequency sensitivity of a shaper: the residual vibration V(r) against the frequency ratio
// r = w/w_design (Singhose's sensitivity curve), and its insensitivity, the band of r around 1
// where V <= Vtol.
//
// V(r) = residual_vibration(shaper, Mode(r wn, zeta)) for the design mode (wn, zeta): the
// natural frequency is scaled, the design damping ratio is held. V is the percentage residual
// vibration as a fraction (1 = an unshaped step's), dimensionless, as is r.
//
// Contract: pure, deterministic, O(points x impulses) for the curve. Throws posicast::Error
// for bad arguments: from, to finite with 0 < from < to, points >= 2, vtol in
// (0, 1), r wn inside Mode's range [1e-9, 1e9] rad/s; LimitError for points > max_points
// (analysis/limits.hpp), before anything is allocated.
#include <cstddef>
#include <optional>
#include <vector>

#include "posicast/analysis/limits.hpp"
#include "posicast/rt/mode.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

// V at one frequency ratio r > 0 (throws Error unless r wn is a valid natural frequency).
double vibration_at_ratio(const Shaper& shaper, const Mode& design, double r);

struct SensitivityCurve {
  std::vector<double> ratio;      // `points` ratios evenly spaced on [from, to], ends exact
  std::vector<double> vibration;  // V at each ratio
};
SensitivityCurve sensitivity_curve(const Shaper& shaper, const Mode& design, double from, double to, std::size_t points,
                                   std::size_t max_points = limits::points);

// The connected band [low, high] of ratios around r = 1 where V(r) <= vtol.
struct Insensitivity {
  double vtol = 0.05;
  double low = 1.0;
  double high = 1.0;
  double width() const noexcept { return high - low; }
};

// How the band is found: V is scanned outward from r = 1 in steps of
// min(1e-3, 0.02 pi / (wn * duration)) (a small fraction of the r-period of the longest impulse
// phase), the first step outside brackets each edge and bisection brings the bracket below
// 1e-12 in r; the edge returned is the bracket's inside end, so |edge - true crossing| <= 1e-12
// plus V's rounding (~1e-16 / |dV/dr|). A point counts as inside when V <= vtol (1 + 1e-9):
// an EI shaper's hump touches vtol exactly at r = 1, and that tolerance keeps the hump inside,
// so the band is the whole region between the outer crossings. A dip back below vtol beyond
// the first crossing (ZV at r = 3) is not part of the band.
// nullopt when V(1) > vtol (1 + 1e-9) (a shaper designed for another mode): there is no band.
// Throws Error if vtol is outside (0, 1), or if V stays <= vtol down to r = 1e-3 or up to r = 1e3
// (the edge is not found; the scan stops there) or after 10^7 scan steps of one edge; bisection
// stops at 1e-12 of the edge (relative beyond r = 1) or after 200 halvings.
std::optional<Insensitivity> insensitivity(const Shaper& shaper, const Mode& design, double vtol);

}  // namespace posicast
