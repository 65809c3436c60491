#pragma once
// posicast crane: the paper's experiments on the virtual crane (posicast::sim).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "commands/report.hpp"
#include "posicast/sim/experiment_hoist.hpp"
#include "posicast/sim/experiment_machine.hpp"

namespace posicast::cli {

enum class CraneExperimentKind : unsigned char { deadzone, mitigation, trace, hoist, log };
std::span<const CraneExperimentKind> crane_experiments() noexcept;  // deadzone, mitigation, trace, hoist, log
std::string_view crane_experiment_name(CraneExperimentKind kind) noexcept;
std::span<const HoistProfile> hoist_profiles() noexcept;  // smooth, linear
std::string_view hoist_profile_name(HoistProfile profile) noexcept;

// The hoist experiment's cable: from `from` to `to` (m) at a peak cable speed (m/s), from `start`.
struct HoistRequest {
  double from = 3.0, to = 12.0;
  double speed = 0.5;
  double start = 0.0;
  HoistProfile profile = HoistProfile::smooth;
};

struct CraneRequest {
  CraneExperimentKind experiment = CraneExperimentKind::deadzone;
  std::uint64_t seed = 1;
  std::optional<std::string> out;  // CSV of the trials (required for the trace)
  CraneParams crane;
  double d_over_H = 0.25;  // the trace's dead-zone
  int points = 11;         // d values of the dead-zone experiment
  HoistRequest hoist;      // the hoist experiment's cable (it replaces crane.cable_length)
  HoistMove move;          // and its move
  // The trace's shaper (none: the ZV of the crane's mode) and inverse dead-zone d_m (m/s).
  std::optional<ShaperSpec> shaper;
  std::optional<double> inverse;
  int holds = 12;  // the log's held commands
};
Report crane_report(const CraneRequest& request);

}  // namespace posicast::cli
