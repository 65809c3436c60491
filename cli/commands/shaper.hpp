#pragma once
// posicast shaper: design a shaper of any family (rt/shaper_families.hpp), for one mode or one
// per mode (convolved), and print its impulses; with dt, also the sampled taps a PLC or firmware
// loads (ShaperStream::realize: delay in samples, weight).
#include <optional>
#include <string_view>
#include <vector>

#include "commands/report.hpp"

namespace posicast::cli {

struct ShaperRequest {
  std::vector<Mode> modes{Mode(1.0)};       // the design modes (one shaper each, convolved)
  ShaperSpec spec{ShaperType::zv};          // its modes are ignored: `modes` are the design modes
  std::optional<double> dt = std::nullopt;  // print the taps at this sample step
  GridPlacement placement = GridPlacement::split;
};
Report shaper_report(const ShaperRequest& request);

// The spec's shaper for `plant` (design_shaper), designed once: every subcommand designs its
// shaper here and passes it on. A refusal throws Error naming the option to change, from the
// parameter the family's descriptor blames: --band, --vtol, --order, or `zeta_option` (the one
// that set the refused mode's damping; by default --design-zeta when spec.modes is set, else --zeta).
Shaper shaper_for(const ShaperSpec& spec, const Mode& plant, std::string_view zeta_option = {});

}  // namespace posicast::cli
