// A family's shortest design by its design frequency: the scan, islands above it, the bisections
// (box_search.hpp, Search::shortest).
#include <algorithm>
#include <cmath>
#include <limits>

#include "box_search.hpp"

namespace posicast::box {

std::optional<Insensitivity> Search::band_of(const Shaper& unit) const {
  try {
    return insensitivity(unit, Mode(1.0, box.zeta.mid()), options.vtol);
  } catch (const Error&) {  // V stays below vtol to 1e-3 or 1e3: no edge to scan to
    return std::nullopt;
  }
}

Trial Search::shortest(const Family& f) const {
  double lo = box.wn.lo / 1.25, hi = box.wn.hi * 1.25;
  // Up to where the box's lowest frequency meets the lower edge of the unit's band (5 % past
  // it): a multi-hump EI can hold the box in its lowest hump (3-hump EI for a printer's 38:46 Hz
  // designed at 76 Hz); the scan's step kept.
  if (const std::optional<Insensitivity> band = band_of(f.unit)) hi = std::max(hi, box.wn.lo / band->low * 1.05);
  if (options.max_duration) lo = std::clamp(f.unit.duration() / *options.max_duration, lo, hi / kMinScanSpan);
  const double ratio = scan_ratio();
  const int steps = std::max(kFreqScanSteps, static_cast<int>(std::ceil(std::log(hi / lo) / std::log(ratio))));
  // The scan's trials matter for their feasibility and the lowest score (its first): one above
  // vtol and at or above the lowest so far is neither.
  std::vector<Trial> scan;
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i) {
    scan.push_back(
        at(f, std::min(hi, lo * std::pow(ratio, i)), BoxSearch::coarse, i == 0 ? box::Cut{} : against(lowest)));
    lowest = std::min(lowest, scan.back().score);
  }
  for (int i = steps; i >= 0; --i)
    if (scan[i].feasible)
      if (Trial t = at(f, scan[i].w, BoxSearch::fine, feasibility()); t.feasible)
        return island_above(f, scan, highest(f, std::move(t), ratio).ok, ratio);
  // None meets vtol: the lowest worst, of those within --max-duration if any is (the golden
  // section kept to them: the duration falls as w rises).
  const auto low =
      std::min_element(scan.begin(), scan.end(), [&](const Trial& a, const Trial& b) { return lower(a, b); });
  const int i = static_cast<int>(low - scan.begin());
  double a = scan[std::max(0, i - 1)].w;
  const double b = scan[std::min(steps, i + 1)].w;
  if (options.max_duration && options.within_max_duration(low->shaper.duration()))
    a = std::max(a, std::min(low->w, f.unit.duration() / *options.max_duration));
  const auto score = [&](double x, double floor, bool ties_lose) {
    return -at(f, x, BoxSearch::fine, {-floor, ties_lose}).score;
  };
  const double w = box::golden_max_above(score, a, b, 20).first;
  Trial t = at(f, w, BoxSearch::fine, feasibility());
  if (!t.feasible) return at(f, w, BoxSearch::fine);  // its score whole
  return highest(f, std::move(t), ratio).ok;
}

Trial Search::island_above(const Family& f, const std::vector<Trial>& scan, Trial ok, double ratio) const {
  const int n = static_cast<int>(scan.size()) - 1;
  for (int i = n; i > 0 && scan[i].w > ok.w * ratio; --i) {
    if (!(scan[i].score <= limit() * kIsland)) continue;
    std::optional<Trial> met;
    lowest_between(f, scan[i - 1].w, scan[std::min(n, i + 1)].w, kLevelGoldenSteps, met);
    if (met) return highest(f, *std::move(met), kLevelRatio).ok;
  }
  return ok;
}

double Search::lowest_between(const Family& f, double a, double b, int steps, std::optional<Trial>& met) const {
  const auto score = [&](double x, double floor, bool ties_lose) {
    Trial t = at(f, x, BoxSearch::fine, {-floor, ties_lose});
    if (t.feasible && (!met || t.w > met->w)) met = t;
    return -t.score;
  };
  return box::golden_max_above(score, a, b, steps).first;
}

Search::Bracket Search::highest(const Family& f, Trial ok, double ratio, int steps) const {
  Bracket b{std::move(ok), 0.0};
  b.up = b.ok.w * ratio;
  for (int grow = 0; grow < 8; ++grow, b.up *= ratio) {  // each trial evaluated once
    Trial next = at(f, b.up, BoxSearch::fine, feasibility());
    if (!next.feasible) break;
    b.ok = std::move(next);
  }
  return bisected(f, std::move(b), steps);
}

Search::Bracket Search::bisected(const Family& f, Bracket b, int steps) const {
  for (int step = 0; step < steps; ++step) {
    Trial mid = at(f, std::sqrt(b.ok.w * b.up), BoxSearch::fine, feasibility());
    if (mid.feasible) b.ok = std::move(mid);
    else b.up = mid.w;
  }
  return b;
}

}  // namespace posicast::box
