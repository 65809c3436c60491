#pragma once
// posicast sweep / crane: the data of the paper's figures, from theory and the virtual crane.
#include <cstdint>
#include <optional>
#include <string>

#include "commands/report.hpp"

namespace posicast::cli {

struct SweepRequest {
  std::string figure;  // a sweep_names() entry
  std::string out;     // CSV
  int points = 0;      // 0: the figure's default
};
// Writes the CSV; the report says how well the closed-form and numeric columns agree.
Report sweep_report(const SweepRequest& request);

enum class CraneExperimentKind : unsigned char { deadzone, mitigation, trace };
std::optional<CraneExperimentKind> parse_crane_experiment(std::string_view name) noexcept;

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
