#include "commands/advise.hpp"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "commands/shaper.hpp"
#include "posicast/analysis/advise.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/predict.hpp"

namespace posicast::cli {

namespace {
// The fields both paths give first: the shaper, the mode, H, the widths' range, d_m and mitigate;
// then each worst as |R|/H (design's worst_residual) and as |R| (predict's r_value), with its width.
// `mitigated` and `unmitigated`: {|R|/H, the width d it is at}.
nlohmann::json advice_fields(const AdviseRequest& r, double d_m, bool mitigate, std::pair<double, double> mitigated,
                             std::pair<double, double> unmitigated) {
  const double H = std::abs(r.H);
  return {{"type", shaper_type_name(r.spec.type)},
          {"mode", to_json(r.mode)},
          {"H", r.H},
          {"deadzone_range", {r.lo, r.hi}},
          {"d_m", d_m},
          {"mitigate", mitigate},
          {"worst_mitigated", mitigated.first},
          {"worst_mitigated_r_value", mitigated.first * H},
          {"worst_mitigated_d", mitigated.second},
          {"worst_unmitigated", unmitigated.first},
          {"worst_unmitigated_r_value", unmitigated.first * H},
          {"worst_unmitigated_d", unmitigated.second}};
}

std::string mode_words(const Mode& m) {
  return fmt::format("wn = {:.6g} rad/s ({:.6g} Hz), zeta = {:.6g}", m.wn(), m.freq_hz(), m.zeta());
}

// "zv shaper for wn = ..." (designed for the plant's mode), or, with --design-freq, the modes the
// shaper was designed for and then the plant's, labelled.
std::string shaper_words(const AdviseRequest& r) {
  std::string s = spec_label(r.spec) + " shaper ";
  if (r.spec.modes.empty()) return s + "for " + mode_words(r.mode);
  s += "designed for ";
  for (const Mode& m : r.spec.modes) s += (&m == &r.spec.modes.front() ? "" : " and ") + mode_words(m);
  return s + "; plant " + mode_words(r.mode);
}

// Over the box (advise_over_box): the same fields, with where the worst is.
Report box_advice(const AdviseRequest& r, const Shaper& s) {
  Move move;
  move.mode = r.mode;
  move.command = PiecewiseLinear::step(r.H);
  move.drive = drive_of(r.drive, r.H, r.mode);
  RangeBox ranges = r.ranges;
  ranges.deadzones = std::pair{r.lo, r.hi};
  const UncertainBox box = box_around(move, ranges);
  require_box_within(s, box, ranges, 3.0);  // two certified searches, and the coarse scan of d_m about one more
  const BoxAdvice a = naming_options([&] { return advise_over_box(s, box, ranges.threads); });
  Report out;
  out.json = advice_fields(r, a.d_m, a.mitigate, {a.mitigated.value, a.mitigated.at.d},
                           {a.unmitigated.value, a.unmitigated.at.d});
  out.json["drive"] = describe(move.drive);
  out.text = fmt::format("{}; step H = {:.6g}; {}\n", shaper_words(r), r.H, describe(move.drive));
  Report with;
  add_worst_over_box(with, a.unmitigated, box, ranges);  // the worsts advise_over_box found, not again
  out.json["over_box"] = with.json["over_box"];
  out.text += "  without an inverse, " + with.text;
  if (a.mitigate) {
    Report m;
    add_worst_over_box(m, a.mitigated, box, ranges);
    out.json["over_box_mitigated"] = m.json["over_box"];
    out.text += fmt::format("  with d_m = {:.9g}, ", a.d_m) + m.text;
    out.text += fmt::format("advice: use the inverse dead-zone with d_m = {:.9g}\n", a.d_m);
  } else {
    out.text += "advice: no inverse dead-zone: no d_m lowers the worst case over the box\n";
  }
  return out;
}
}  // namespace

nlohmann::json advice_json(const AdviseRequest& r, const DeadzoneAdvice& a) {
  const double H = std::abs(r.H);
  return advice_fields(r, a.d_m, a.mitigate, {a.mitigated.value / H, a.mitigated.d},
                       {a.unmitigated.value / H, a.unmitigated.d});
}

Report advise_report(const AdviseRequest& r) {
  const Shaper s = shaper_for(r.spec, r.mode);
  const bool box = r.ranges.freqs || r.ranges.lengths || r.ranges.zetas || r.ranges.deadzones_negative ||
                   r.drive.rate_limit || r.drive.K || r.drive.saturation || r.drive.backlash;
  naming_options([&] {  // --deadzone-range is advise's own, not a box
    require_box_for_limits(r.ranges, box, false,
                           "a range (of the frequency, length, damping or negative dead-zone) or a rate limit, "
                           "saturation or backlash");
  });
  if (box) return box_advice(r, s);
  const DeadzoneAdvice a = naming_options([&] { return advise_inverse_deadzone(s, r.mode, r.H, r.lo, r.hi); });
  const double H = std::abs(r.H);
  Report out;
  out.json = advice_json(r, a);
  out.text = fmt::format("{}; step H = {:.6g}; dead-zone d in [{:.6g}, {:.6g}]\n", shaper_words(r), r.H, r.lo, r.hi);
  out.text += fmt::format("  without an inverse: worst |R| = {:.9g} (|R|/H = {:.6g}) at d = {:.9g}\n",
                          a.unmitigated.value, a.unmitigated.value / H, a.unmitigated.d);
  if (a.mitigate) {
    out.text += fmt::format("  with d_m = {:.9g}: worst |R| = {:.9g} (|R|/H = {:.6g}) at d = {:.9g}\n", a.d_m,
                            a.mitigated.value, a.mitigated.value / H, a.mitigated.d);
    out.text += fmt::format("advice: use the inverse dead-zone with d_m = {:.9g}\n", a.d_m);
  } else {
    out.text += "advice: no inverse dead-zone: no d_m lowers the worst case over the range\n";
  }
  return out;
}

}  // namespace posicast::cli
