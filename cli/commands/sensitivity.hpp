#pragma once
// posicast sensitivity: the shaper's residual vibration V(r) against the frequency ratio
// r = w / w_design (analysis/sensitivity.hpp), and its insensitivity band where V <= vtol.
#include <cstddef>

#include "commands/report.hpp"

namespace posicast::cli {

struct SensitivityRequest {
  Mode mode{1.0};                   // r = 1 at this mode's wn; the damping ratio is held
  ShaperSpec spec{ShaperType::zv};  // designed for `mode` unless its modes say otherwise
  double vtol = 0.05;               // the band's threshold
  double from = 0.5, to = 1.5;      // the curve's ratios
  std::size_t points = 201;
  std::size_t max_points = limits::points;  // --max-points
  bool table = false;                       // text: also print every (r, V) row
};
// Throws Error naming --from/--to/--points when they are out of range.
Report sensitivity_report(const SensitivityRequest& request);

// Whether the family's design takes --vtol (its descriptor's vtol); for the others --vtol is only
// the band's threshold.
bool shaper_takes_vtol(ShaperType type) noexcept;

}  // namespace posicast::cli
