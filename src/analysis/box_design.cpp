// design_for_box (include/posicast/analysis/box_design.hpp): a trial evaluated over the box, the
// choice between trials, each family's unit design and candidate, and the best of them; the
// search's other parts are box_scan.cpp, box_levels.cpp and box_banded.cpp (box_search.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "box_search.hpp"
#include "box_signal.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/parallel.hpp"
#include "posicast/analysis/range_design.hpp"
#include "posicast/analysis/sensitivity.hpp"
#include "posicast/analysis/smoothing.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace box {

Shaper scaled(const Shaper& unit, double w) {
  std::vector<Impulse> k = unit.impulses();
  for (Impulse& p : k) p.t /= w;
  return Shaper::make(std::move(k), unit.type()).value();
}

const box::InverseWidth& Search::inverse_width(const Shaper& s) const {
  const auto same = [](const Impulse& x, const Impulse& y) { return x.t == y.t && x.a == y.a; };
  for (const auto& [impulses, w] : memo.inverse)
    if (std::equal(impulses.begin(), impulses.end(), s.impulses().begin(), s.impulses().end(), same)) return w;
  return memo.inverse.emplace_back(s.impulses(), box::inverse_width(s, box, 1)).second;
}

Trial Search::evaluated(Trial t, BoxSearch search, box::Cut cut) const {
  t.linear = worst_linear_over_box(t.shaper, box, search);
  if (cut.loses(t.linear.value)) return t.score = t.linear.value, t;
  const box::InverseChoice c = options.compensate
                                   ? box::with_inverse(t.shaper, box, inverse_width(t.shaper), search, 1, cut)
                                   : box::InverseChoice{0.0, box::worst_unless(t.shaper, 0.0, box, search, 1, cut)};
  t.d_m = c.d_m, t.residual = c.worst.worst;
  t.score = std::max(t.linear.value, t.residual.value);
  if (c.worst.lost) return t;
  t.meets = t.score <= limit();
  t.feasible = t.meets && options.within_max_duration(t.shaper.duration());
  return t;
}

Trial Search::at(const Family& f, double w, BoxSearch search, box::Cut cut) const {
  w = std::clamp(w, valid::min_natural_frequency, valid::max_natural_frequency);
  Trial t;
  t.w = w, t.shaper = scaled(f.unit, w);
  return evaluated(std::move(t), search, cut);
}

bool Search::lower(const Trial& a, const Trial& b) const {
  const bool within = options.within_max_duration(a.shaper.duration());
  if (within != options.within_max_duration(b.shaper.duration())) return within;
  return a.score < b.score;
}

bool Search::better(const Trial& a, const Trial& b) const {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) return a.shaper.duration() < b.shaper.duration() * (1.0 - kShorter);
  return lower(a, b);
}

Trial Search::certified(const Family& f, const Trial& t) const {
  Trial c = at(f, t.w, BoxSearch::certified);
  c.vtol = f.vtol;
  return c;
}

Trial Search::best(const Family& f) const {
  if (f.banded) return best_banded(f);
  if (f.vtol > 0.0) return best_over_vtol(f);
  return certified(f, shortest(f));
}

namespace {

// Each family's unit design, or why it has none here.
std::optional<Family> family_for(ShaperType type, const UncertainBox& box, double vtol, std::string& why) {
  const ShaperFamily* family = find_shaper_family(type);
  const bool banded = family != nullptr && family->band;
  if (banded && box.wn.known()) {
    why = "takes a band of frequencies: give a range";
    return std::nullopt;
  }
  ShaperDesign design;
  design.vtol = vtol;
  Expected<Shaper> s =
      banded ? banded_design(type, box, 1.0, vtol) : design_shaper(type, Mode(1.0, box.zeta.mid()), design);
  // A family that takes vtol and has no solution at vtol for the box's middle damping (3-hump EI at
  // zeta 0.2, vtol 0.1) starts from the first of its levels of design vtol that has one.
  const bool takes_vtol = family != nullptr && family->vtol && !banded;
  double design_vtol = vtol;
  for (int k = 1; !s && takes_vtol && k <= vtol_steps(type, vtol); ++k) {
    ShaperDesign level;
    level.vtol = vtol * std::exp2(-0.25 * k);
    if (Expected<Shaper> l = design_shaper(type, Mode(1.0, box.zeta.mid()), level))
      s = std::move(l), design_vtol = level.vtol;
  }
  if (!s) {
    const bool below_vtol_min = family != nullptr && vtol < family->vtol_min;
    if (below_vtol_min) why = fmt::format("solved for vtol >= {} only", family->vtol_min);
    else if (takes_vtol)
      why = fmt::format("no solution at zeta {:.4g} (the box's middle) for a design vtol of {:.4g} down to {:.4g}",
                        box.zeta.mid(), vtol, vtol * std::exp2(-0.25 * vtol_steps(type, vtol)));
    else why = std::string(message(s.status()));
    return std::nullopt;
  }
  return Family{type, *std::move(s), banded, takes_vtol ? design_vtol : 0.0};
}
// About how many knot terms of R the families' searches evaluate: 17 coarse trials and ~40 fine
// (a family that takes vtol ~100, its levels of design vtol; a banded one up to 54, its walks) at
// the box's middle frequency, 2 certified at the scan's bottom (the longest design; a banded
// family's at its single design); with compensate, each trial's shaper its d_m search first, 35
// coarse evaluations (box::inverse_width).
double search_cost(const std::vector<Family>& families, const UncertainBox& box, const BoxOptions& options) {
  double cost = 0.0;
  for (const Family& f : families) {
    const Shaper longest = f.banded ? f.unit : scaled(f.unit, box.wn.lo / 1.25);
    const Shaper middle = f.banded ? f.unit : scaled(f.unit, std::sqrt(box.wn.lo * box.wn.hi));
    const double coarse = box::evaluation_cost(middle, box, BoxSearch::coarse);
    const double inverse = options.compensate ? 35.0 * coarse : 0.0;
    const double fine_trials = f.banded ? 54.0 : (f.vtol > 0.0 ? 100.0 : 40.0);
    cost += 17.0 * (coarse + inverse) + fine_trials * (box::evaluation_cost(middle, box, BoxSearch::fine) + inverse) +
            2.0 * (box::evaluation_cost(longest, box, BoxSearch::certified) + inverse);
  }
  return cost;
}

// Refuses (LimitError) a search over more than options.max_evaluations knot terms, naming the
// range whose collapse to its middle cuts the estimate most (a damping range's certified grids
// can cost more than the frequencies').
void require_search_within(const std::vector<Family>& families, const UncertainBox& box, const BoxOptions& options) {
  const double cost = search_cost(families, box, options);
  if (cost <= static_cast<double>(options.max_evaluations)) return;
  const double hz = 0.5 / std::numbers::pi;
  std::string name = "freq_range", value = fmt::format("{:.6g}:{:.6g} Hz", box.wn.lo * hz, box.wn.hi * hz);
  double least = std::numeric_limits<double>::infinity();
  const auto collapsed = [&](Interval& r, UncertainBox& b, std::string_view n, std::string v) {
    if (r.known()) return;
    r = {r.mid(), r.mid()};
    if (const double c = search_cost(families, b, options); c < least) least = c, name = n, value = std::move(v);
  };
  const auto text = [](Interval r) { return fmt::format("{:.6g}:{:.6g}", r.lo, r.hi); };
  UncertainBox w = box, z = box, d = box, dn = box;
  collapsed(w.wn, w, "freq_range", value);
  collapsed(z.zeta, z, "zeta_range", text(box.zeta));
  collapsed(d.deadzone, d, "deadzone_range", text(box.deadzone));
  if (dn.deadzone_negative)
    collapsed(*dn.deadzone_negative, dn, "deadzone_negative_range", text(*box.deadzone_negative));
  require_within(name, value, cost, "knot terms of R to evaluate (the grids widen with the box's ranges)",
                 "max_evaluations", options.max_evaluations);
}

// A family's candidate: its best trial, its trade-off front and its printer figures.
BoxCandidate candidate_for(const UncertainBox& box, const BoxOptions& options, const Family& f) {
  const Search search{box, options, {}};
  Trial t = search.best(f);
  const auto within = [&](const BoxWorst& w) { return w.bound && *w.bound <= options.vtol; };
  BoxCandidate c{f.type,
                 Mode(f.banded ? std::sqrt(box.wn.lo * box.wn.hi) : t.w, box.zeta.mid()),
                 std::move(t.shaper),
                 t.d_m,
                 t.linear,
                 t.residual,
                 t.feasible,
                 t.feasible && within(t.linear) && within(t.residual),
                 {},
                 {},
                 {},
                 t.band,
                 {}};
  if (t.vtol > 0.0) c.design_vtol = t.vtol;
  if (t.band) c.design_vtol = t.band->vtol;
  // The front at the candidate's own design vtol.
  const std::optional<Family> level = t.vtol > 0.0 ? search.family_at(f, t.vtol) : std::nullopt;
  if (!f.banded)
    for (int i = 0; i < options.front_points; ++i) {
      const double lo = box.wn.lo / 1.25, hi = box.wn.hi * 1.25;
      const Trial p =
          search.at(level ? *level : f, lo * std::pow(hi / lo, double(i) / std::max(1, options.front_points - 1)),
                    BoxSearch::fine);
      c.front.push_back({p.w, p.shaper.duration(), p.d_m, p.linear.value, p.residual.value});
    }
  if (options.printer) {
    c.smoothing = shaper_smoothing(c.shaper.impulses(), options.printer->accel, options.printer->scv);
    c.max_accel = shaper_max_accel(c.shaper.impulses(), options.printer->scv);
  }
  return c;
}
}  // namespace
}  // namespace box

BoxDesign design_for_box(const UncertainBox& box, const BoxOptions& options) {
  if (!(options.vtol > 0.0 && options.vtol < 1.0))
    throw ArgumentError("vtol", fmt::format(" {} must be in (0, 1)", options.vtol));
  if (options.max_duration && !(*options.max_duration > 0.0 && std::isfinite(*options.max_duration)))
    throw ArgumentError("max_duration", fmt::format(" {} must be a finite number > 0 s", *options.max_duration));
  if (options.objective == BoxObjective::smoothing && !options.printer)
    throw ArgumentError("objective", " smoothing needs the printer's accel and square-corner velocity");
  worst_over_box(Shaper(), 0.0, box, BoxSearch::coarse);  // checks the box before any design
  std::span<const ShaperType> families = options.families;
  if (families.empty()) families = range_families();
  BoxDesign out;
  std::vector<box::Family> designed;
  for (const ShaperType type : families) {
    std::string why;
    std::optional<box::Family> f = box::family_for(type, box, options.vtol, why);
    if (!f) {
      out.skipped.push_back(fmt::format("{}: {}", shaper_type_name(type), why));
      continue;
    }
    designed.push_back(*std::move(f));
  }
  box::require_search_within(designed, box, options);
  out.candidates.resize(designed.size());
  // The longest searches handed out first (the banded families' designs, then the levels of design
  // vtol), so that on several threads the last to finish is a short one; each candidate written to
  // its family's slot, the same for any count.
  std::vector<std::size_t> order(designed.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto rank = [&](std::size_t i) { return designed[i].banded ? 0 : (designed[i].vtol > 0.0 ? 1 : 2); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
  parallel_for(designed.size(), options.threads,
               [&](std::size_t j) { out.candidates[order[j]] = box::candidate_for(box, options, designed[order[j]]); });
  if (out.candidates.empty()) return out;
  const bool by_smoothing = options.objective == BoxObjective::smoothing;
  // When none is feasible: the lowest worst of those within --max-duration, if any is.
  const auto within = [&options](const BoxCandidate& c) { return options.within_max_duration(c.shaper.duration()); };
  const auto better = [by_smoothing, &within](const BoxCandidate& a, const BoxCandidate& b) {
    if (a.feasible != b.feasible) return a.feasible;
    if (a.feasible && by_smoothing) return *a.smoothing < *b.smoothing;
    if (a.feasible) return a.shaper.duration() < b.shaper.duration();
    if (within(a) != within(b)) return within(a);
    return std::max(a.linear.value, a.residual.value) < std::max(b.linear.value, b.residual.value);
  };
  out.chosen = static_cast<std::size_t>(std::min_element(out.candidates.begin(), out.candidates.end(), better) -
                                        out.candidates.begin());
  out.feasible = out.candidates[out.chosen].feasible;
  out.certified = out.candidates[out.chosen].certified;
  return out;
}

}  // namespace posicast
