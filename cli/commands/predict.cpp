#include "commands/predict.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands/shaper.hpp"

namespace posicast::cli {

PiecewiseLinear read_command(const FileCommand& file) {
  std::vector<double> t;
  std::vector<double> u;
  for (const auto& s : read_samples(file.path, file.columns)) {
    t.push_back(s.t);
    u.push_back(s.u);
  }
  return PiecewiseLinear::from_samples(t, u, file.interp);
}

Move move_of(const PredictRequest& r) {
  Move move;
  move.mode = r.mode;
  move.shaper = r.shaper;
  move.designed = shaper_for(r.shaper, r.mode);
  move.command = std::holds_alternative<StepCommand>(r.command)
                     ? PiecewiseLinear::step(std::get<StepCommand>(r.command).H)
                     : read_command(std::get<FileCommand>(r.command));
  move.drive = drive_of(r.drive, move.command.final_value(), move.mode);
  move.plant = r.drive.plant;
  return move;
}

nlohmann::json prediction_json(const Move& move, const Prediction& p) {
  const std::optional<double> cf = p.closed_form ? std::optional<double>(p.closed_form->value) : std::nullopt;
  nlohmann::json j = to_json(move);
  j.update({{"H", p.H},
            {"K", to_json(p.K)},
            {"r_value", p.r.magnitude()},
            {"r_phase", p.r.phase()},
            {"r_over_H", to_json(p.r_over_H())},
            {"closed_form", to_json(cf)},
            {"closed_form_equation", p.closed_form ? nlohmann::json(std::to_string(p.closed_form->equation) +
                                                                    (p.closed_form->generalized ? "g" : ""))
                                                   : nlohmann::json(nullptr)},
            {"ratio", to_json(p.ratio)},
            {"closed_form_ratio", to_json(p.closed_form_ratio)},
            {"simulated", p.simulated},
            {"p_unit", p.p_unit},
            {"tf", p.r.tf}});
  // The residual in the plant's units: the payload's sway |R| / w_d (position units of the trolley's
  // velocity command: m for m/s), or the oscillator's residual amplitude.
  const bool crane = move.plant == PlantKind::crane_payload;
  const PlantUnits amplitude = in_plant_units(move.plant, move.mode, crane ? p.r.magnitude() : p.simulated * p.p_unit);
  j[amplitude.name] = amplitude.value;
  j["notes"] = prediction_notes(move, p);
  return j;
}

std::vector<std::string> prediction_notes(const Move& move, const Prediction& p) {
  std::vector<std::string> notes;
  if (p.passes_nothing) {
    const Drive& d = move.drive;
    const double wider = std::max(d.deadzone.value_or(0.0), d.deadzone_negative.value_or(0.0));
    notes.push_back(
        fmt::format("the drive passes nothing: the dead-zone (d = {:.6g}) is at least as wide as the "
                    "shaped command{}, so the plant never moves and |R| = 0 says nothing of the shaper "
                    "(raise the step or add an inverse dead-zone)",
                    wider, d.inverse ? fmt::format(" with the inverse d_m = {:.6g}", *d.inverse) : ""));
  }
  return notes;
}

Report predict_report(const PredictRequest& r) {
  naming_options([&] { require_box_for_limits(r.ranges, r.ranges.any()); });
  const Move move = move_of(r);
  const Prediction p = predict(move);
  const Drive& drive = move.drive;
  // |R|/H and eq. (16) need a move that does not end at rest.
  const std::optional<double> r_over_H = p.r_over_H();
  Report out;
  out.json = prediction_json(move, p);
  const bool crane = move.plant == PlantKind::crane_payload;
  const double amplitude = out.json.at(crane ? "sway" : "residual_amplitude").get<double>();

  std::string& t = out.text;
  t = fmt::format("move: {} shaper, H = {:.6g}, ", spec_label(move.shaper), p.H);
  t += describe(drive, p.K);
  t += fmt::format("\nmode: wn = {:.6g} rad/s, zeta = {:.6g}\n", move.mode.wn(), move.mode.zeta());
  t += fmt::format("R-value      |R| = {:.9g}  (|R|/H = {}, phase {:.4f} rad, t_f = {:.6g} s)\n", p.r.magnitude(),
                   r_over_H ? fmt::format("{:.6g}", *r_over_H) : std::string("n/a: the move ends at rest"), p.r.phase(),
                   p.r.tf);
  if (p.closed_form)
    t += fmt::format("closed form  |R| = {:.9g}  (eq. {}{})\n", p.closed_form->value, p.closed_form->equation,
                     !p.closed_form->generalized         ? ""
                     : p.closed_form->beyond_paper_drive ? ", generalized to this shaper and drive"
                                                         : ", generalized to this shaper");
  else t += "closed form  none: the paper does not solve this configuration\n";
  t += fmt::format("simulated    residual/P_unit = {:.9g}\n", p.simulated);
  if (p.ratio) t += fmt::format("eq. (16)     P^_ynp/(H P^_unit) = {:.6g}\n", *p.ratio);
  t += fmt::format("{}    {:.9g}{}{}\n", crane ? "sway |R|/w_d" : "residual amp", amplitude,
                   crane ? " (position units of the command's integral: m for m/s)" : " (the plant's output units)",
                   r.modes.any() ? kHeadlineSwayOfSeveralModes : "");
  for (const std::string& note : prediction_notes(move, p)) t += "note: " + note + "\n";
  if (r.modes.any())
    add_modal_residuals(out, r.modes, modal_residuals(p.signal, r.modes.modes, move.plant), move.plant, p.H);
  if (r.ranges.any()) add_worst_over_box(out, *move.designed, move, r.ranges);
  return out;
}

}  // namespace posicast::cli
