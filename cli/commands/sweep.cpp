#include "commands/sweep.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace posicast::cli {

Report sweep_report(const SweepRequest& r) {
  const Table t = sweep(r.figure, r.points);
  write_csv(t, r.out);
  double worst = 0.0;  // the two columns must agree: report how well
  const std::size_t cf = t.columns.size() - 2;
  for (const auto& row : t.rows)
    worst = std::max(worst, std::abs(std::get<double>(row[cf]) - std::get<double>(row[cf + 1])));
  Report rep;
  rep.json = {{"figure", figure_name(r.figure)}, {"out", r.out}, {"rows", t.rows.size()}, {"max_closed_minus_numeric", worst}};
  rep.text = fmt::format("{}: {} rows to {}; largest |closed form - numeric| = {:.3g}\n", figure_name(r.figure), t.rows.size(),
                         r.out, worst);
  return rep;
}

}  // namespace posicast::cli
