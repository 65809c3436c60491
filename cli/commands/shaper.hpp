#pragma once
// posicast shaper: design a shaper (eqs. 1-4) and print its impulses.
#include "commands/report.hpp"

namespace posicast::cli {

struct ShaperRequest {
  Mode mode{1.0};
  ShaperType type = ShaperType::zv;
};
Report shaper_report(const ShaperRequest& request);

}  // namespace posicast::cli
