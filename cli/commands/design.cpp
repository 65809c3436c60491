#include "commands/design.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/range_design.hpp"

namespace posicast::cli {

namespace {
constexpr double kHz = 0.5 / std::numbers::pi;

Interval interval_of(const Range& r, double known) {
  return r ? Interval{r->first, r->second} : Interval{known, known};
}

PiecewiseLinear command_of(const BoxRequest& r) {
  if (r.move) return naming_options([&] { return point_to_point_command(*r.move); });
  if (!r.step) return PiecewiseLinear::step(1.0);
  if (*r.step == 0.0) throw Error("--step 0: the step height H must not be 0");
  return PiecewiseLinear::step(*r.step);
}
}  // namespace

namespace {
// The ranges' natural frequencies (rad/s): the lengths' sqrt(g/L) or the frequencies' 2 pi f, else `known`.
Interval wn_of(const RangeBox& r, double known) {
  if (r.lengths) {
    naming_options([&] { return pendulum_wn(1.0, r.gravity); });  // --gravity's refusal first
    const Interval wn{pendulum_wn(r.lengths->second, r.gravity), pendulum_wn(r.lengths->first, r.gravity)};
    if (!(valid::natural_frequency(wn.lo) && valid::natural_frequency(wn.hi)))  // else blamed on --freq-range
      throw Error(
          fmt::format("--length-range {:g}:{:g} m gives wn = sqrt(g/L) from {:.6g} to {:.6g} rad/s: expected "
                      "cable lengths whose wn lies in [1e-9, 1e9] rad/s",
                      r.lengths->first, r.lengths->second, wn.lo, wn.hi));
    return wn;
  }
  if (r.freqs) return {2.0 * std::numbers::pi * r.freqs->first, 2.0 * std::numbers::pi * r.freqs->second};
  return {known, known};
}
}  // namespace

UncertainBox box_of(const BoxRequest& r) {
  UncertainBox b;
  if (!r.ranges.lengths && !r.ranges.freqs)
    throw Error("one of --freq-range LO:HI or --length-range L1:L2 is required");
  b.wn = wn_of(r.ranges, 0.0);
  b.zeta = interval_of(r.ranges.zetas, r.zeta.value_or(0.0));
  b.deadzone = interval_of(r.ranges.deadzones, r.deadzone.value_or(0.0));
  if (r.ranges.deadzones_negative || r.deadzone_negative)
    b.deadzone_negative = interval_of(r.ranges.deadzones_negative, r.deadzone_negative.value_or(0.0));
  b.command = command_of(r);
  b.drive.rate_limit = r.rate_limit, b.drive.saturation = r.saturation, b.drive.backlash = r.backlash;
  if (r.K) {  // eq. (19) at the box's geometric-mean period
    const double H = r.move ? r.move->speed : r.step.value_or(1.0);
    const Expected<double> rate = rate_limit_for_K(*r.K, H, 2.0 * std::numbers::pi / std::sqrt(b.wn.lo * b.wn.hi));
    if (!rate) throw Error(fmt::format("--K {}: {}", *r.K, message(rate.status())));
    b.drive.rate_limit = *rate;
  }
  return b;
}

UncertainBox box_around(const Move& move, const RangeBox& r) {
  UncertainBox b;
  b.wn = wn_of(r, move.mode.wn());
  b.zeta = interval_of(r.zetas, move.mode.zeta());
  b.deadzone = interval_of(r.deadzones, move.drive.deadzone.value_or(0.0));
  if (r.deadzones_negative || move.drive.deadzone_negative)
    b.deadzone_negative = interval_of(r.deadzones_negative, move.drive.deadzone_negative.value_or(0.0));
  b.drive = move.drive;
  b.command = move.command;
  return b;
}

nlohmann::json box_json(const BoxRequest& r, const UncertainBox& b) {
  nlohmann::json j = {{"freq_range", {b.wn.lo * kHz, b.wn.hi * kHz}},     {"zeta_range", {b.zeta.lo, b.zeta.hi}},
                      {"deadzone_range", {b.deadzone.lo, b.deadzone.hi}}, {"rate_limit", to_json(b.drive.rate_limit)},
                      {"saturation", to_json(b.drive.saturation)},        {"backlash", to_json(b.drive.backlash)}};
  if (b.deadzone_negative) j["deadzone_negative_range"] = {b.deadzone_negative->lo, b.deadzone_negative->hi};
  if (r.ranges.lengths)
    j["length_range"] = {r.ranges.lengths->first, r.ranges.lengths->second}, j["gravity"] = r.ranges.gravity;
  if (r.K) j["K"] = *r.K;
  if (r.move) j["move"] = {{"distance", r.move->distance}, {"speed", r.move->speed}, {"accel", to_json(r.move->accel)}};
  else j["H"] = r.step.value_or(1.0);
  return j;
}

namespace {
// The worst's point, with its cable length (g / wn^2) when the box came from lengths.
nlohmann::json worst_json(const BoxWorst& w, std::optional<double> gravity) {
  nlohmann::json at = {{"freq", w.at.wn * kHz}, {"zeta", w.at.zeta}, {"deadzone", w.at.d}};
  if (w.at.d_negative != w.at.d) at["deadzone_negative"] = w.at.d_negative;
  if (gravity) at["length"] = *gravity / (w.at.wn * w.at.wn);
  return at;
}

// " (negative side LO to HI)" of an asymmetric dead-zone's range, else "".
std::string negative_side(const UncertainBox& b) {
  if (!b.deadzone_negative) return "";
  return fmt::format(" (negative side {:.6g} to {:.6g})", b.deadzone_negative->lo, b.deadzone_negative->hi);
}

std::optional<double> gravity_of(const BoxRequest& r) {
  return r.ranges.lengths ? std::optional(r.ranges.gravity) : std::nullopt;
}

nlohmann::json candidate_json(const BoxCandidate& c, const BoxRequest& r) {
  nlohmann::json j = {{"type", shaper_type_name(c.type)},
                      {"design_freq", c.design.freq_hz()},
                      {"design_zeta", c.design.zeta()},
                      {"duration", c.shaper.duration()},
                      {"impulses", c.shaper.impulses().size()},
                      {"d_m", c.d_m},
                      {"worst_vibration", c.linear.value},
                      {"worst_vibration_bound", to_json(c.linear.bound)},
                      {"worst_residual", c.residual.value},
                      {"worst_residual_bound", to_json(c.residual.bound)},
                      {"worst_at", worst_json(c.residual, gravity_of(r))},
                      {"feasible", c.feasible},
                      {"certified", c.certified}};
  if (r.ranges.lengths) j["worst_sway"] = c.residual.sway;  // m: |R| / w_d of the trolley's velocity
  if (c.band) j["band"] = {c.band->low, c.band->high};      // si, um_si
  if (c.design_vtol) j["design_vtol"] = *c.design_vtol;     // the families that take vtol
  if (c.smoothing) j["smoothing"] = *c.smoothing, j["max_accel"] = *c.max_accel;
  if (!c.front.empty()) {
    nlohmann::json front = nlohmann::json::array();
    for (const auto& p : c.front)
      front.push_back({{"design_freq", p.design_wn * kHz},
                       {"duration", p.duration},
                       {"d_m", p.d_m},
                       {"worst_vibration", p.linear},
                       {"worst_residual", p.residual}});
    j["front"] = front;
  }
  return j;
}

bool too_long(const BoxCandidate& c, const BoxOptions& o) { return !o.within_max_duration(c.shaper.duration()); }

// Whether the candidate meets vtol (and by its bound), or what it exceeds: --max-duration (whose
// refusal says nothing of vtol), else vtol.
std::string_view verdict(const BoxCandidate& c, const BoxOptions& o) {
  if (c.certified) return "meets, certified";
  if (c.feasible) return "meets (its bound does not)";
  return too_long(c, o) ? "exceeds --max-duration" : "exceeds vtol";
}

std::string candidate_line(const BoxCandidate& c, const BoxRequest& r, const BoxOptions& o) {
  std::string s = fmt::format(
      "  {:<11} design {:<9.6g} Hz  duration {:<9.6g} s  d_m {:<8.4g} V {:<8.4g} |R|/H {:<8.4g}",
      shaper_type_name(c.type), c.design.freq_hz(), c.shaper.duration(), c.d_m, c.linear.value, c.residual.value);
  if (r.ranges.lengths) s += fmt::format(" sway {:<8.4g} m", c.residual.sway);
  if (c.band) s += fmt::format(" band {:.4g}:{:.4g}", c.band->low, c.band->high);
  if (c.design_vtol) s += fmt::format(" at vtol {:.3g}", *c.design_vtol);
  if (c.smoothing) s += fmt::format(" smoothing {:<7.4g} mm max_accel {:<7.5g}", *c.smoothing, *c.max_accel);
  return s + fmt::format(" {}\n", verdict(c, o));
}

std::string box_text(const BoxRequest& r, const UncertainBox& b, const BoxOptions& o) {
  std::string s = fmt::format("box: {:.6g} to {:.6g} Hz", b.wn.lo * kHz, b.wn.hi * kHz);
  if (r.ranges.lengths)
    s += fmt::format(" (cable {:.6g} to {:.6g} m, g = {:.6g})", r.ranges.lengths->first, r.ranges.lengths->second,
                     r.ranges.gravity);
  s += fmt::format(", zeta {:.6g} to {:.6g}, dead-zone {:.6g} to {:.6g}", b.zeta.lo, b.zeta.hi, b.deadzone.lo,
                   b.deadzone.hi);
  s += negative_side(b);
  if (b.drive.rate_limit) s += fmt::format(", rate limit {:.6g}", *b.drive.rate_limit);
  if (b.drive.saturation) s += fmt::format(", saturation {:.6g}", *b.drive.saturation);
  if (b.drive.backlash) s += fmt::format(", backlash {:.6g}", *b.drive.backlash);
  return s + fmt::format("; V and |R|/H <= {:.3g}{}\n", o.vtol, o.compensate ? ", inverse dead-zone chosen" : "");
}
}  // namespace

namespace {
// What the numbers cannot say: a dead-zone at least as wide as the command everywhere in the box
// passes nothing, so a worst of 0 says nothing of the shapers (predict's note, over the box).
std::vector<std::string> design_notes(const UncertainBox& b, const BoxDesign& d) {
  double H = 0.0;
  for (const Knot& k : b.command.knots()) H = std::max(H, std::abs(k.y));
  const double narrowest = std::min(b.deadzone.lo, b.deadzone_negative ? b.deadzone_negative->lo : b.deadzone.lo);
  const BoxCandidate& c = d.candidates[d.chosen];
  if (!(H > 0.0 && narrowest >= H && c.residual.value == 0.0 && c.d_m == 0.0)) return {};
  return {
      fmt::format("the drive passes nothing: the dead-zone (d >= {:.6g}) is at least as wide as the command "
                  "(H = {:.6g}) over the whole box, so the plant never moves and |R|/H = 0 says nothing of the "
                  "shapers (raise the step or give --compensate)",
                  narrowest, H)};
}
}  // namespace

nlohmann::json design_json(const DesignRequest& r, const UncertainBox& b, const BoxDesign& d) {
  if (d.candidates.empty()) {
    std::string why;
    for (const std::string& s : d.skipped) why += (why.empty() ? "" : "; ") + s;
    throw Error("no shaper family designs for this box: " + why);
  }
  const BoxCandidate& c = d.candidates[d.chosen];
  nlohmann::json table = nlohmann::json::array();
  for (const BoxCandidate& k : d.candidates) table.push_back(candidate_json(k, r.box));
  nlohmann::json j = candidate_json(c, r.box);
  j["impulses"] = to_json(c.shaper);
  j["mode"] = to_json(c.design);
  j.update(box_json(r.box, b));
  j["feasible"] = d.feasible;
  j["certified"] = d.certified;
  j["vtol"] = r.options.vtol;
  j["compensate"] = r.options.compensate;
  j["objective"] = r.options.objective == BoxObjective::smoothing ? "smoothing" : "duration";
  j["candidates"] = table;
  j["skipped"] = d.skipped;
  j["notes"] = design_notes(b, d);
  return j;
}

void add_worst_over_box(Report& out, const Shaper& filter, const Move& move, const RangeBox& r) {
  const UncertainBox b = box_around(move, r);
  require_box_within(filter, b, r);
  const double d_m = move.drive.inverse.value_or(0.0);
  add_worst_over_box(
      out, naming_options([&] { return worst_over_box(filter, d_m, b, BoxSearch::certified, r.threads); }), b, r);
}

namespace {
// The range a box's cost is told of: the frequencies' (or lengths'), else the first one given (a
// box of dampings names --zeta-range, not a --freq-range never given), as "name", "LO:HI unit".
std::pair<const char*, std::string> costly_range(const UncertainBox& b, const RangeBox& r) {
  const auto text = [](std::pair<double, double> p, const char* unit) {
    return fmt::format("{:.6g}:{:.6g}{}", p.first, p.second, unit);
  };
  if (r.lengths) return {"length_range", text(*r.lengths, " m")};
  if (!r.freqs && r.zetas) return {"zeta_range", text(*r.zetas, "")};
  if (!r.freqs && r.deadzones) return {"deadzone_range", text(*r.deadzones, "")};
  if (!r.freqs && r.deadzones_negative) return {"deadzone_negative_range", text(*r.deadzones_negative, "")};
  return {"freq_range", text({b.wn.lo * kHz, b.wn.hi * kHz}, " Hz")};
}
}  // namespace

void require_box_within(const Shaper& filter, const UncertainBox& b, const RangeBox& r, double rows) {
  const double cost = rows * box_evaluation_cost(filter, b);
  if (cost <= static_cast<double>(r.evaluation_limit())) return;  // the message's knot count only when refused
  const std::size_t knots = shape(b.command, filter).knots().size();
  const auto [range, value] = costly_range(b, r);
  require_within(range, value, cost,
                 fmt::format("knot terms of R over the box (a shaped command of {} knots{})", knots,
                             rows > 1.0 ? fmt::format(", {} rows", rows) : ""),
                 "max_evaluations", r.evaluation_limit());
}

void require_box_for_limits(const RangeBox& r, bool box, bool rows, std::string_view box_from) {
  if (box) return;
  const std::string only = fmt::format(" applies only over a box: give {} too", box_from);
  if (r.threads != 0 && !rows) throw ArgumentError("threads", fmt::format(" {}{}", r.threads, only));
  if (r.max_evaluations) throw ArgumentError("max_evaluations", fmt::format(" {}{}", *r.max_evaluations, only));
}

nlohmann::json box_ranges_json(const UncertainBox& b, const RangeBox& r) {
  nlohmann::json j = {{"freq_range", {b.wn.lo * kHz, b.wn.hi * kHz}},
                      {"zeta_range", {b.zeta.lo, b.zeta.hi}},
                      {"deadzone_range", {b.deadzone.lo, b.deadzone.hi}}};
  if (b.deadzone_negative) j["deadzone_negative_range"] = {b.deadzone_negative->lo, b.deadzone_negative->hi};
  if (r.lengths) j["length_range"] = {r.lengths->first, r.lengths->second};
  return j;
}

void add_worst_over_box(Report& out, const BoxWorst& w, const UncertainBox& b, const RangeBox& r) {
  std::optional<double> g;
  if (r.lengths) g = r.gravity;
  out.json["over_box"] = box_ranges_json(b, r);
  out.json["over_box"].update({{"worst_residual", w.value},
                               {"worst_residual_bound", to_json(w.bound)},
                               {"worst_at", worst_json(w, g)},
                               {"worst_sway", w.sway}});
  const std::string d_negative =
      w.at.d_negative != w.at.d ? fmt::format(" (negative side {:.6g})", w.at.d_negative) : "";
  out.text += fmt::format(
      "over the box ({:.6g} to {:.6g} Hz, zeta {:.6g} to {:.6g}, dead-zone {:.6g} to {:.6g}{}): worst "
      "|R|/H {:.6g} (verified <= {:.6g}) at {:.6g} Hz, zeta {:.6g}, d {:.6g}{}; worst sway |R|/w_d {:.6g}{}\n",
      b.wn.lo * kHz, b.wn.hi * kHz, b.zeta.lo, b.zeta.hi, b.deadzone.lo, b.deadzone.hi, negative_side(b), w.value,
      w.bound.value_or(w.value), w.at.wn * kHz, w.at.zeta, w.at.d, d_negative, w.sway, r.lengths ? " m" : "");
}

BoxDesign box_design_of(const DesignRequest& r, const UncertainBox& b) {
  try {
    return design_for_box(b, r.options);
  } catch (const LimitError& e) {  // the library's frequency range is the user's length range, if given
    if (e.argument() != "freq_range") throw;
    const auto [range, value] = costly_range(b, r.box.ranges);
    throw e.blamed_on(range, value);
  }
}

Report design_report(const DesignRequest& r) {
  const UncertainBox b = box_of(r.box);
  const BoxDesign d = naming_options([&] { return box_design_of(r, b); });
  Report out;
  out.json = design_json(r, b, d);
  const BoxCandidate& c = d.candidates[d.chosen];
  out.text = box_text(r.box, b, r.options);
  out.text += fmt::format("{}: {} designed at {:.6g} Hz (zeta {:.6g}), {} impulses, duration {:.6g} s, d_m {:.6g}\n",
                          d.feasible               ? "chosen"
                          : r.options.max_duration ? "NO FAMILY MEETS VTOL WITHIN --max-duration; the lowest worst"
                                                   : "NO FAMILY MEETS VTOL; the lowest worst",
                          shaper_type_name(c.type), c.design.freq_hz(), c.design.zeta(), c.shaper.impulses().size(),
                          c.shaper.duration(), c.d_m);
  out.text += fmt::format(
      "  worst V {:.4g} (verified <= {:.4g}), worst |R|/H {:.4g} (verified <= {:.4g}) at {:.6g} Hz, zeta {:.4g}, d "
      "{:.4g}; {}\n",
      c.linear.value, c.linear.bound.value_or(c.linear.value), c.residual.value,
      c.residual.bound.value_or(c.residual.value), c.residual.at.wn * kHz, c.residual.at.zeta, c.residual.at.d,
      d.certified              ? "certified: no point of the box exceeds vtol"
      : too_long(c, r.options) ? "not certified: longer than --max-duration"
                               : "not certified: a bound exceeds vtol");
  for (const auto& p : c.shaper.impulses()) out.text += fmt::format("  t = {:<12.6g} s  a = {:.6g}\n", p.t, p.a);
  out.text += "every family's shortest design meeting vtol (or its lowest worst):\n";
  for (const BoxCandidate& k : d.candidates) out.text += candidate_line(k, r.box, r.options);
  for (const std::string& s : d.skipped) out.text += fmt::format("  skipped {}\n", s);
  for (const std::string& s : design_notes(b, d)) out.text += fmt::format("note: {}\n", s);
  return out;
}

}  // namespace posicast::cli
