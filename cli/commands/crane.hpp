#pragma once
// posicast crane: the paper's experiments on the virtual crane (posicast::sim).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "commands/report.hpp"

namespace posicast::cli {

enum class CraneExperimentKind : unsigned char { deadzone, mitigation, trace };
std::span<const CraneExperimentKind> crane_experiments() noexcept;  // deadzone, mitigation, trace
std::string_view crane_experiment_name(CraneExperimentKind kind) noexcept;

struct CraneRequest {
  CraneExperimentKind experiment = CraneExperimentKind::deadzone;
  std::uint64_t seed = 1;
  std::optional<std::string> out;  // CSV of the trials (required for the trace)
  CraneParams crane;
  double d_over_H = 0.25;  // the trace's dead-zone
  int points = 11;         // d values of the dead-zone experiment
};
Report crane_report(const CraneRequest& request);

}  // namespace posicast::cli
