#include "commands/sweep.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "posicast/io/output.hpp"

namespace posicast::cli {

Report sweep_report(const SweepRequest& r) {
  const Table t = sweep(r.figure, r.points, r.max_points);
  write_csv(t, r.out);
  const double worst = max_closed_minus_numeric(t);  // the two columns must agree: report how well
  Report rep;
  rep.json = {
      {"figure", figure_name(r.figure)}, {"out", r.out}, {"rows", t.rows.size()}, {"max_closed_minus_numeric", worst}};
  rep.text = fmt::format("{}: {} rows to {}; largest |closed form - numeric| = {:.3g}\n", figure_name(r.figure),
                         t.rows.size(), r.out, worst);
  return rep;
}

nlohmann::json move_sweep_json(SweepAxis axis, const MoveSweepSummary& s, const std::optional<UncertainBox>& box,
                               const RangeBox& ranges) {
  nlohmann::json j = {{"sweep", std::string(sweep_axis_name(axis))},
                      {"rows", s.rows},
                      {"closed_form_rows", s.closed_form_rows},
                      {"max_closed_minus_numeric", to_json(s.max_closed_minus_numeric)},
                      {"max_simulated_minus_numeric", s.max_simulated_minus_numeric},
                      {"worst", s.worst},
                      {"worst_at", s.worst_at}};
  if (box) {
    j["over_box"] = box_ranges_json(*box, ranges);
    j["over_box"].update({{"worst_residual", to_json(s.worst_over_box)},
                          {"worst_residual_bound", to_json(s.worst_over_box_bound)},
                          {"worst_at", to_json(s.worst_over_box_at)}});
  }
  return j;
}

std::optional<UncertainBox> sweep_box(const Move& move, const RangeBox& ranges) {
  if (!ranges.any()) return std::nullopt;
  return box_around(move, ranges);
}

Report move_sweep_report(const MoveSweepRequest& r) {
  naming_options([&] { require_box_for_limits(r.move.ranges, r.move.ranges.any(), true); });  // threads: the rows
  if (const auto* file = std::get_if<FileCommand>(&r.move.command))
    naming_options([&] { refuse_output_over_input(file->path, r.out, "out"); });
  const Move move = move_of(r.move);
  const std::optional<UncertainBox> box = sweep_box(move, r.move.ranges);
  if (r.axis == SweepAxis::frequency && r.move.ranges.lengths)  // the library would name --freq-range
    throw Error("--length-range: a frequency sweep sets the frequency itself; range the others");
  const Table t = naming_options([&] {
    return sweep_move({move, r.axis, r.from, r.to, r.points, r.max_points, box, r.move.ranges.evaluation_limit(),
                       r.move.ranges.threads});
  });
  write_csv(t, r.out);
  const MoveSweepSummary s = summarize_move_sweep(t);
  const std::string axis(sweep_axis_name(r.axis));
  Report rep;
  rep.json = move_sweep_json(r.axis, s, box, r.move.ranges);
  rep.json["out"] = r.out;
  rep.text = fmt::format("{} sweep: {} rows to {}; worst residual {:.6g} at {} = {:.6g}\n", axis, s.rows, r.out,
                         s.worst, t.columns[0], s.worst_at);
  rep.text += s.max_closed_minus_numeric
                  ? fmt::format("closed form on {} rows, largest |closed form - numeric| = {:.3g}; ",
                                s.closed_form_rows, *s.max_closed_minus_numeric)
                  : std::string("no closed form for this configuration; ");
  rep.text += fmt::format("largest |simulated - numeric| = {:.3g}\n", s.max_simulated_minus_numeric);
  if (box)
    rep.text +=
        fmt::format("over the other ranges in every row: worst |R|/H {:.6g} (verified <= {:.6g}) at {} = {:.6g}\n",
                    s.worst_over_box.value_or(0.0), s.worst_over_box_bound.value_or(0.0), t.columns[0],
                    s.worst_over_box_at.value_or(0.0));
  return rep;
}

}  // namespace posicast::cli
