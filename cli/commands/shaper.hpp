#pragma once
// posicast shaper: design a shaper of any family (rt/shaper_families.hpp), for one mode or one
// per mode (convolved), and print its impulses; with dt, also the sampled taps a PLC or firmware
// loads (ShaperStream::realize: delay in samples, weight).
#include <optional>
#include <vector>

#include "commands/report.hpp"

namespace posicast::cli {

struct ShaperRequest {
  std::vector<Mode> modes{Mode(1.0)};  // the design modes (one shaper each, convolved)
  ShaperSpec spec{ShaperType::zv};     // its modes are ignored: `modes` are the design modes
  std::optional<double> dt;            // print the taps at this sample step
  GridPlacement placement = GridPlacement::split;
};
Report shaper_report(const ShaperRequest& request);

}  // namespace posicast::cli
