#pragma once
// posicast sweep: the data of a theory figure of the paper, closed form and numeric R-value.
#include <string>

#include "commands/report.hpp"

namespace posicast::cli {

struct SweepRequest {
  Figure figure = Figure::fig4;
  std::string out;     // CSV
  int points = 0;      // 0: the figure's default
};
// Writes the CSV; the report says how well the closed-form and numeric columns agree.
Report sweep_report(const SweepRequest& request);

}  // namespace posicast::cli
