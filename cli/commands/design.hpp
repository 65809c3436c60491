#pragma once
// posicast design: the shortest shaper whose residual vibration stays <= vtol over a frequency
// range (analysis/range_design.hpp), from a range of frequencies or of pendulum cable lengths
// (f = sqrt(g/L)/2 pi), with the table of every family's best; with a dead-zone and a step, the
// worst residual over the range through it, with and without the inverse dead-zone.
#include <optional>
#include <vector>

#include "commands/report.hpp"

namespace posicast::cli {

struct DesignRequest {
  double wn_lo = 1.0, wn_hi = 2.0;                   // rad/s
  std::optional<std::pair<double, double>> lengths;  // m, when the range came from cable lengths
  double zeta = 0.0;
  double vtol = 0.05;
  std::vector<ShaperType> families;                         // empty: every family
  std::optional<double> deadzone, H;                        // both or neither
  std::size_t max_evaluations = limits::range_evaluations;  // --max-evaluations
};
// Throws Error when no family meets vtol over the range (naming the best one), or when
// --deadzone comes without --step.
Report design_report(const DesignRequest& request);

}  // namespace posicast::cli
