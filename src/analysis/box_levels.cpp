// The EI families' levels of design vtol (box_search.hpp, Search::best_over_vtol).
#include <algorithm>
#include <cmath>

#include "box_search.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast::box {

int vtol_steps(ShaperType type, double vtol) {
  const double vtol_min = find_shaper_family(type)->vtol_min;
  return std::clamp(static_cast<int>(std::floor(4.0 * std::log2(vtol / vtol_min))), 0, kVtolSteps);
}

std::optional<Family> Search::family_at(const Family& f, double v) const {
  ShaperDesign design;
  design.vtol = v;
  Expected<Shaper> s = design_shaper(f.type, Mode(1.0, box.zeta.mid()), design);
  if (!s) return std::nullopt;
  return Family{f.type, *std::move(s), false, v};
}

Trial Search::best_over_vtol(const Family& f0) const {
  struct Level {
    Family f;
    Bracket b;
  };
  const Level first{f0, {shortest(f0), 0.0}};
  Level best = first;
  const int most = vtol_steps(f0.type, options.vtol);
  // The first level: 0, or the one family_for found a solution at.
  const double k0 = std::round(-4.0 * std::log2(f0.vtol / options.vtol));
  const auto level = [&](double k) -> std::optional<Level> {
    std::optional<Family> f = family_at(f0, options.vtol * std::exp2(-0.25 * k));
    if (!f) return std::nullopt;
    const Trial& b = best.b.ok;
    // The golden section's highest feasible design, if any.
    std::optional<Trial> met;
    const double r = scan_ratio();
    if (b.feasible) {
      // At the best's duration; else the level's lowest worst up to a scan step shorter (its
      // feasible range of design frequencies can be narrower than that, where it begins).
      const double w = f->unit.duration() / b.shaper.duration();
      if (Trial t = at(*f, w, BoxSearch::fine, feasibility()); t.feasible) met = std::move(t);
      else lowest_between(*f, w, w * r, kLevelGoldenSteps, met);
      if (!met) return std::nullopt;
      return Level{*f, highest(*f, *std::move(met), kLevelRatio, 8)};
    }
    // The level's lowest worst within a scan step of the best's design frequency.
    const double x = lowest_between(*f, b.w / r, b.w * r, kLevelLowestSteps, met);
    if (met) return Level{*f, highest(*f, *std::move(met), kLevelRatio, 8)};
    Trial t = at(*f, x, BoxSearch::fine);
    if (!lower(t, b)) return std::nullopt;
    return Level{*f, {std::move(t), 0.0}};
  };
  const auto improves = [&](const std::optional<Level>& l) { return l && better(l->b.ok, best.b.ok); };
  double k_best = k0;
  for (double k = k0 + 1; k <= most; ++k) {
    std::optional<Level> l = level(k);
    if (!improves(l)) break;
    best = *std::move(l), k_best = k;
  }
  for (const double step : {0.5, 0.25})
    for (const double k : {k_best + step, k_best - step})
      if (k > 0.0 && k <= most)
        if (std::optional<Level> l = level(k); improves(l)) best = *std::move(l), k_best = k;
  if (k_best > k0 && best.b.ok.feasible) best.b = bisected(best.f, std::move(best.b), 6);
  Trial c = certified(best.f, best.b.ok);
  if (c.feasible || k_best == k0) return c;
  // The level's certified search finds more than vtol: the first level's design if it holds.
  Trial c0 = certified(first.f, first.b.ok);
  return better(c, c0) ? c : c0;
}

}  // namespace posicast::box
