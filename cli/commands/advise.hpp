#pragma once
// posicast advise: Sec. 4.1 of the paper as a computation (analysis/advise.hpp). For a step of H
// through a dead-zone whose width is only known to lie in [lo, hi]: the inverse dead-zone width
// d_m that minimizes the worst-case |R|, that worst case, the worst case without an inverse, and
// whether to use one.
#include "commands/design.hpp"
#include "commands/report.hpp"
#include "posicast/analysis/advise.hpp"

namespace posicast::cli {

struct AdviseRequest {
  Mode mode{1.0};
  ShaperSpec spec{ShaperType::zv};  // designed for `mode` unless its modes say otherwise
  double H = 1.0;                   // the step
  double lo = 0.0, hi = 0.0;        // the dead-zone range, 0 <= lo <= hi
  // Beyond Sec. 4.1: frequency and damping ranges (and an asymmetric side), and the drive's fixed
  // blocks; with any of them the d_m minimizing the worst over the whole box (advise_over_box).
  RangeBox ranges{};
  DriveRequest drive{};  // rate_limit (or K at the plant's period), saturation, backlash
};
// Throws Error naming --step or --deadzone-range when they are out of range. Its JSON's worsts
// (worst_mitigated, worst_unmitigated) are |R|/H, as design's worst_residual; |R| itself is
// worst_mitigated_r_value, worst_unmitigated_r_value.
Report advise_report(const AdviseRequest& request);
// advise's JSON for Sec. 4.1 at one mode (no box): advise_report's without a box, and Python's.
nlohmann::json advice_json(const AdviseRequest& request, const DeadzoneAdvice& advice);

}  // namespace posicast::cli
