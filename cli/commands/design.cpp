#include "commands/design.hpp"

#include <algorithm>
#include <numbers>

#include <fmt/format.h>

#include "posicast/analysis/range_design.hpp"

namespace posicast::cli {

namespace {
// The range design, its refusals naming --freq-range or, for a range of cables, --length-range.
RangeDesign range_design(const DesignRequest& r) {
  const std::string lengths =
      r.lengths ? fmt::format("--length-range {}:{} m", r.lengths->first, r.lengths->second) : std::string();
  try {
    return design_for_range(r.wn_lo, r.wn_hi, r.zeta, r.vtol, r.families, r.max_evaluations);
  } catch (const LimitError& e) {
    throw Error(e.phrased(r.lengths ? lengths + ", the frequencies" : "--freq-range", "--max-evaluations"));
  } catch (const ArgumentError& e) {
    if (r.lengths && e.argument() == "freq_range") throw Error(lengths + e.rest());
    throw Error(option_of(e.argument()) + e.rest());
  }
}
}  // namespace

Report design_report(const DesignRequest& r) {
  if (r.deadzone.has_value() != r.H.has_value()) throw Error("--deadzone and --step go together: give both or neither");
  const RangeDesign d = range_design(r);
  const double hz = 0.5 / std::numbers::pi;
  const RangeCandidate& c = chosen_candidate(d);
  Report out;
  nlohmann::json table = nlohmann::json::array();
  for (const RangeCandidate& k : d.candidates)
    table.push_back({{"type", shaper_type_name(k.type)},
                     {"design_freq", k.design.freq_hz()},
                     {"duration", k.shaper.duration()},
                     {"impulses", k.shaper.impulses().size()},
                     {"worst_vibration", k.worst},
                     {"worst_freq", k.worst_wn * hz},
                     {"meets", k.meets}});
  out.json = {{"type", shaper_type_name(c.type)},
              {"impulses", to_json(c.shaper)},
              {"duration", c.shaper.duration()},
              {"design_freq", c.design.freq_hz()},
              {"mode", to_json(c.design)},
              {"worst_vibration", c.worst},
              {"freq_range", {r.wn_lo * hz, r.wn_hi * hz}},
              {"vtol", r.vtol},
              {"candidates", table},
              {"skipped", d.skipped}};
  if (r.lengths) out.json["length_range"] = {r.lengths->first, r.lengths->second};
  out.text = fmt::format("range {:.6g} to {:.6g} Hz", r.wn_lo * hz, r.wn_hi * hz);
  if (r.lengths)
    out.text += fmt::format(" (cable {:.6g} to {:.6g} m, f = sqrt(g/L)/2 pi)", r.lengths->first, r.lengths->second);
  out.text += fmt::format(", zeta = {:.6g}, V <= {:.3g}\n", r.zeta, r.vtol);
  out.text +=
      fmt::format("chosen: {} designed at {:.6g} Hz, {} impulses, duration {:.6g} s, worst V {:.4g} (at {:.6g} Hz)\n",
                  shaper_type_name(c.type), c.design.freq_hz(), c.shaper.impulses().size(), c.shaper.duration(),
                  c.worst, c.worst_wn * hz);
  for (const auto& p : c.shaper.impulses()) out.text += fmt::format("  t = {:<12.6g} s  a = {:.6g}\n", p.t, p.a);
  out.text += "every family at its best design frequency:\n";
  for (const RangeCandidate& k : d.candidates)
    out.text += fmt::format("  {:<9} design {:<10.6g} Hz  duration {:<10.6g} s  worst V {:<10.4g} {}\n",
                            shaper_type_name(k.type), k.design.freq_hz(), k.shaper.duration(), k.worst,
                            k.meets ? "meets" : "exceeds");
  for (const std::string& s : d.skipped) out.text += fmt::format("  skipped {}\n", s);
  if (r.deadzone) {
    const RangeDeadzone w = worst_over_range(c.shaper, r.wn_lo, r.wn_hi, r.zeta, *r.H, *r.deadzone);
    out.json["deadzone"] = *r.deadzone;
    out.json["H"] = *r.H;
    out.json["worst_deadzone_unmitigated"] = w.worst_unmitigated;
    out.json["worst_deadzone_mitigated"] = w.worst_mitigated;
    out.text += fmt::format(
        "through a dead-zone d = {:.6g} (step H = {:.6g}): worst |R|/H over the range {:.4g} without "
        "an inverse, {:.4g} with d_m = d\n",
        *r.deadzone, *r.H, w.worst_unmitigated, w.worst_mitigated);
  }
  return out;
}

}  // namespace posicast::cli
