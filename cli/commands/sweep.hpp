#pragma once
// posicast sweep: the data of a theory figure of the paper, closed form and numeric R-value.
#include <optional>
#include <string>

#include "commands/report.hpp"

namespace posicast::cli {

struct SweepRequest {
  Figure figure = Figure::fig4;
  std::string out;     // CSV
  std::optional<int> points;  // default: the figure's own
};
// Writes the CSV; the report says how well the closed-form and numeric columns agree.
Report sweep_report(const SweepRequest& request);

}  // namespace posicast::cli
