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
  rep.json = {
      {"figure", figure_name(r.figure)}, {"out", r.out}, {"rows", t.rows.size()}, {"max_closed_minus_numeric", worst}};
  rep.text = fmt::format("{}: {} rows to {}; largest |closed form - numeric| = {:.3g}\n", figure_name(r.figure),
                         t.rows.size(), r.out, worst);
  return rep;
}

Report move_sweep_report(const MoveSweepRequest& r) {
  const Table t = sweep_move({move_of(r.move), r.axis, r.from, r.to, r.points});
  write_csv(t, r.out);
  // Columns: value, d_over_H | freq, closed_form, equation, numeric, simulated.
  double closed = 0.0, simulated = 0.0, worst = 0.0, worst_at = 0.0;
  std::size_t solved = 0;
  for (const auto& row : t.rows) {
    const double numeric = std::get<double>(row[4]);
    if (const double* cf = std::get_if<double>(&row[2])) {
      closed = std::max(closed, std::abs(*cf - numeric));
      ++solved;
    }
    simulated = std::max(simulated, std::abs(std::get<double>(row[5]) - numeric));
    if (numeric >= worst) std::tie(worst, worst_at) = std::pair{numeric, std::get<double>(row[0])};
  }
  const std::string axis(sweep_axis_name(r.axis));
  Report rep;
  rep.json = {{"sweep", axis},
              {"out", r.out},
              {"rows", t.rows.size()},
              {"closed_form_rows", solved},
              {"max_closed_minus_numeric", solved ? nlohmann::json(closed) : nlohmann::json(nullptr)},
              {"max_simulated_minus_numeric", simulated},
              {"worst", worst},
              {"worst_at", worst_at}};
  rep.text = fmt::format("{} sweep: {} rows to {}; worst residual {:.6g} at {} = {:.6g}\n", axis, t.rows.size(), r.out,
                         worst, t.columns[0], worst_at);
  rep.text += solved ? fmt::format("closed form on {} rows, largest |closed form - numeric| = {:.3g}; ", solved, closed)
                     : std::string("no closed form for this configuration; ");
  rep.text += fmt::format("largest |simulated - numeric| = {:.3g}\n", simulated);
  return rep;
}

}  // namespace posicast::cli
