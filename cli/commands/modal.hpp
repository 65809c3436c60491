#pragma once
// A plant of several modes for predict, simulate and move (analysis/modal.hpp): a double pendulum
// (--rigging L2 --mass-ratio m2/m1 below --length), modes with weights (--modes F:W,...), or the
// modes of identify --json (--modes-from FILE). Each mode's residual and their total in the reports.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "commands/report.hpp"
#include "posicast/analysis/modal.hpp"

namespace posicast::cli {

// The most modes a plant may have (--modes, --modes-from).
inline constexpr std::size_t kMaxPlantModes = 100;

struct PlantModesRequest {
  std::optional<double> rigging, mass_ratio;                    // m below the hook; m2/m1
  std::optional<std::vector<std::pair<double, double>>> modes;  // (Hz, weight), at the plant's zeta
  std::optional<std::string> modes_from;                        // identify --json's output
  bool any() const noexcept { return rigging || modes || modes_from; }
};

// The plant's modes, by increasing frequency, and what they came from (JSON "plant_modes_from").
struct PlantModes {
  std::vector<WeightedMode> modes;    // empty: the single mode of --freq, --wn or --length
  nlohmann::json from = nullptr;      // {"rigging", "mass_ratio", "length"}, "modes" or {"file", "method"}
  std::vector<std::string> warnings;  // what the modes leave unknown (a free decay's weights), sentences
  bool any() const noexcept { return !modes.empty(); }
};

// The modes of a request: the double pendulum below `length` (m), or the modes at damping `zeta`,
// or the file's (each with its own zeta). Throws ArgumentError naming the argument ("rigging",
// "mass_ratio", "length", "modes", "modes_from"; each front end spells it), or Error naming the file.
PlantModes plant_modes(const PlantModesRequest& request, std::optional<double> length, double gravity, double zeta);

// The modes of identify --json (a file): "modes" [{freq, zeta, and weight, or gain}], one object.
// A mode's weight is its "weight", else -gain (a forced fit's gain, whose mode the input's
// acceleration drives with the opposite sign of (M1)), else 1 (a free decay has no gains: its log
// has no input, so how much the move drives each mode is unknown); `assumed` counts those modes.
std::vector<WeightedMode> read_modes_file(const std::string& path, std::string* method = nullptr,
                                          std::size_t* assumed = nullptr);

// What a report's headline sway is beside a plant of several modes (predict's and simulate's text).
inline constexpr std::string_view kHeadlineSwayOfSeveralModes =
    "; the lowest mode alone at weight 1: the plant's modes, weighted, and their total below";

// JSON "plant_modes" [{freq, wn, zeta, weight, r_value, r_over_H, sway | residual_amplitude}],
// "total_sway" | "total_residual_amplitude", "plant_modes_from" and "plant_modes_warnings" (the
// plant's warnings), and a text line per mode, the total and a "warning:" line per warning, added
// to a report. H: the move's height (none: r_over_H null).
void add_modal_residuals(Report& out, const PlantModes& plant, const ModalPrediction& residuals, PlantKind kind,
                         double H);

}  // namespace posicast::cli
