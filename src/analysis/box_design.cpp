// Each family's shortest design meeting vtol over the box through the drive
// (include/posicast/analysis/box_design.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "box_signal.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/parallel.hpp"
#include "posicast/analysis/range_design.hpp"
#include "posicast/analysis/sensitivity.hpp"
#include "posicast/analysis/smoothing.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace {
// A design meets vtol within this relative slack: the EI family's humps are solved to 1e-9, so a
// design on its plateau has a worst of vtol (1 + ~1e-9).
constexpr double kVtolSlack = 1e-6;

// A family designed once on Mode(1, zeta) (or, banded, for the box's frequencies as its band):
// at design frequency w its impulses are the unit design's at times t / w.
struct Family {
  ShaperType type;
  Shaper unit;
  bool banded;
  double vtol = 0.0;  // the unit's design vtol, where the family takes one (0: none)
};

Shaper scaled(const Shaper& unit, double w) {
  std::vector<Impulse> k = unit.impulses();
  for (Impulse& p : k) p.t /= w;
  return Shaper::make(std::move(k), unit.type()).value();
}

// A banded family's design at the box's middle (sqrt(lo hi), the middle damping) for the box's
// frequencies widened by `widen` each side (in ratio), V <= `vtol` over them.
Expected<Shaper> banded_design(ShaperType type, const UncertainBox& box, double widen, double vtol,
                               BoxCandidate::Band* band = nullptr) {
  const double wc = std::sqrt(box.wn.lo * box.wn.hi);
  ShaperDesign design;
  design.vtol = vtol;
  design.band_low = box.wn.lo / wc / widen, design.band_high = box.wn.hi / wc * widen;
  if (band != nullptr) *band = {design.band_low, design.band_high, vtol};
  return design_shaper(type, Mode(wc, box.zeta.mid()), design);
}

struct Trial {
  double w = 0.0;
  Shaper shaper;
  double d_m = 0.0;
  BoxWorst linear, residual;
  double score = 0.0;                      // the larger of the two worsts
  bool meets = false;                      // score <= vtol (1 + kVtolSlack)
  bool feasible = false;                   // meets, within --max-duration
  std::optional<BoxCandidate::Band> band;  // a banded family's
  double vtol = 0.0;                       // the unit's design vtol (certified trials of a family taking one)
};

// The non-banded families' scan: kFreqScanSteps log-spaced design frequencies from the box's range
// widened by 1.25 each side, at least kMinScanSpan wide when --max-duration lifts its bottom; a
// level of design vtol (Search::best_over_vtol) grown from its start by kLevelRatio. A shorter
// design is one shorter by more than kShorter (relative).
constexpr int kFreqScanSteps = 16, kVtolSteps = 8, kLevelGoldenSteps = 12, kLevelLowestSteps = 8;
constexpr double kMinScanSpan = 1.25, kLevelRatio = 1.05, kShorter = 1e-9, kIsland = 1.1;

// The levels of design vtol below vtol: 2^(-k/4), k <= kVtolSteps (vtol/4), never below the
// family's vtol_min.
int vtol_steps(ShaperType type, double vtol) {
  const double vtol_min = find_shaper_family(type)->vtol_min;
  return std::clamp(static_cast<int>(std::floor(4.0 * std::log2(vtol / vtol_min))), 0, kVtolSteps);
}

// A banded family's grid (Search::best_banded): the box's range widened by kMaxWiden^(j /
// kWidenSteps) each side and vtol tightened by 2^(-k/2), j and k integers on the walk and
// fractions in its refinement (kRefine bisection steps in each).
constexpr int kWidenSteps = 8, kTightenSteps = 8, kDeepTightenSteps = 20, kRefine = 4;
constexpr double kMaxWiden = 1.5;
double widen_of(double j) { return std::pow(kMaxWiden, j / kWidenSteps); }
double tighten_of(double k) { return std::exp2(-0.5 * k); }

// The grid's largest k: vtol tightened to 1/16 (or, deep, to 1/1024: a wide damping range needs
// it) at most, never below the family's vtol_min.
int tighten_steps(ShaperType type, double vtol, int most) {
  const double vtol_min = find_shaper_family(type)->vtol_min;
  return std::clamp(static_cast<int>(std::floor(2.0 * std::log2(vtol / vtol_min))), 0, most);
}

// What one family's search meets more than once (it runs on one thread): the d_m chosen for a
// shaper, which depends on the shaper alone (box::inverse_width; the bisection, golden section and
// certification evaluate the trial they end on again, with another search), a banded family's
// designs by grid point (the deep walk crosses the first one's).
struct Memo {
  std::vector<std::pair<std::vector<Impulse>, box::InverseWidth>> inverse;
  struct Design {
    double j, k;
    std::optional<Shaper> shaper;
    BoxCandidate::Band band;
  };
  std::vector<Design> designs;
};

struct Search {
  const UncertainBox& box;
  const BoxOptions& options;
  mutable Memo memo;

  const box::InverseWidth& inverse_width(const Shaper& s) const {
    const auto same = [](const Impulse& x, const Impulse& y) { return x.t == y.t && x.a == y.a; };
    for (const auto& [impulses, w] : memo.inverse)
      if (std::equal(impulses.begin(), impulses.end(), s.impulses().begin(), s.impulses().end(), same)) return w;
    return memo.inverse.emplace_back(s.impulses(), box::inverse_width(s, box, 1)).second;
  }

  // t with its worsts over the box (and its d_m, with compensate). With a cut, a trial whose score
  // is found to lose to it stops there, infeasible, its score a part of the worst that already
  // loses (box::Cut).
  Trial evaluated(Trial t, BoxSearch search, box::Cut cut = {}) const {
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
  double limit() const { return options.vtol * (1.0 + kVtolSlack); }
  // Only whether the trial is feasible matters (an infeasible one is dropped).
  box::Cut feasibility() const { return {limit(), false}; }
  // Where a trial matters for its feasibility and, while none is feasible (lowest > vtol), for a
  // score below the lowest so far: one at or above it is neither.
  box::Cut against(double lowest) const { return lowest > limit() ? box::Cut{lowest, true} : feasibility(); }

  // The trial at design frequency w, kept to the frequencies a Mode takes (the scan reaches 1.25x
  // past the box, whose own edges may be the limits).
  Trial at(const Family& f, double w, BoxSearch search, box::Cut cut = {}) const {
    w = std::clamp(w, valid::min_natural_frequency, valid::max_natural_frequency);
    Trial t;
    t.w = w, t.shaper = scaled(f.unit, w);
    return evaluated(std::move(t), search, cut);
  }

  // The scan's step in design frequency: kFreqScanSteps over the box's range widened 1.25x each side.
  double scan_ratio() const { return std::pow(box.wn.hi / box.wn.lo * 1.5625, 1.0 / kFreqScanSteps); }

  // The unit's band where V <= vtol (its design at 1 rad/s), if it has one.
  std::optional<Insensitivity> band_of(const Shaper& unit) const {
    try {
      return insensitivity(unit, Mode(1.0, box.zeta.mid()), options.vtol);
    } catch (const Error&) {  // V stays below vtol to 1e-3 or 1e3: no edge to scan to
      return std::nullopt;
    }
  }

  // The family's unit designed at vtol v instead; none where it designs none.
  std::optional<Family> family_at(const Family& f, double v) const {
    ShaperDesign design;
    design.vtol = v;
    Expected<Shaper> s = design_shaper(f.type, Mode(1.0, box.zeta.mid()), design);
    if (!s) return std::nullopt;
    return Family{f.type, *std::move(s), false, v};
  }

  // Of two trials that miss vtol, the one to fall back on: within --max-duration first, then the
  // lower worst.
  bool lower(const Trial& a, const Trial& b) const {
    const bool within = options.within_max_duration(a.shaper.duration());
    if (within != options.within_max_duration(b.shaper.duration())) return within;
    return a.score < b.score;
  }

  // A banded family's design at grid point (j, k), evaluated; none where the family designs none.
  std::optional<Trial> banded_at(const Family& f, double j, double k, BoxSearch search, box::Cut cut) const {
    auto d = std::find_if(memo.designs.begin(), memo.designs.end(),
                          [&](const Memo::Design& m) { return m.j == j && m.k == k; });
    if (d == memo.designs.end()) {
      BoxCandidate::Band band{};
      Expected<Shaper> s = banded_design(f.type, box, widen_of(j), options.vtol * tighten_of(k), &band);
      d = memo.designs.insert(d, {j, k, s ? std::optional(*std::move(s)) : std::nullopt, band});
    }
    if (!d->shaper) return std::nullopt;
    Trial t;
    t.w = std::sqrt(box.wn.lo * box.wn.hi), t.shaper = *d->shaper, t.band = d->band;
    return evaluated(std::move(t), search, cut);
  }

  struct Point {
    int j, k;
    Trial trial;
  };
  struct Walk {
    std::vector<Point> boundary;  // each k's narrowest feasible band
    std::optional<Trial> lowest;  // the lowest worst designed
  };
  // The grid's feasible boundary walked from its narrow, tight corner (0, K): a point that meets
  // vtol loosens it (k - 1), one that does not widens the band (j + 1), so each k's narrowest
  // band that meets vtol is met (--max-duration is for the boundary's choice, not the walk's: a
  // design too long is not one whose band is too narrow) (the worst taken to fall as the band widens and vtol tightens)
  // in at most kWidenSteps + K + 1 designs (the fine search: the coarse one's misses tip the boundary in a box with
  // dead-zones). (0, 0), the single design, is known infeasible.
  Walk walk(const Family& f, int K) const {
    Walk out;
    for (int j = 0, k = K; j <= kWidenSteps && k >= 0;) {
      std::optional<Trial> t;
      // Needed: feasibility, and the score while none is feasible (one at or above the lowest is neither).
      const double lowest = out.lowest ? out.lowest->score : std::numeric_limits<double>::infinity();
      if (j > 0 || k > 0) t = banded_at(f, j, k, BoxSearch::fine, against(lowest));
      if (!t || !t->meets) {
        ++j;
      } else {
        --k;
      }
      if (!t) continue;
      if (!out.lowest || lower(*t, *out.lowest)) out.lowest = *t;
      if (t->meets) out.boundary.push_back({j, k + 1, *std::move(t)});
    }
    return out;
  }

  // From a feasible grid point, bisection toward its infeasible neighbours: vtol loosened toward
  // k - 1, then the band narrowed toward j - 1 (fine); the shortest feasible design met.
  Trial refine(const Family& f, const Point& p, Trial best) const {
    double in = p.k, out = p.k - 1;
    for (int i = 0; i < kRefine && p.k > 0; ++i) {
      const double k = 0.5 * (in + out);
      std::optional<Trial> t = banded_at(f, p.j, k, BoxSearch::fine, feasibility());
      (t && t->meets ? in : out) = k;
      if (t && t->meets && t->shaper.duration() < best.shaper.duration()) best = *std::move(t);
    }
    const double k = in;
    in = p.j, out = p.j - 1;
    for (int i = 0; i < kRefine && p.j > 0; ++i) {
      const double j = 0.5 * (in + out);
      std::optional<Trial> t = banded_at(f, j, k, BoxSearch::fine, feasibility());
      (t && t->meets ? in : out) = j;
      if (t && t->meets && t->shaper.duration() < best.shaper.duration()) best = *std::move(t);
    }
    return best;
  }

  // A banded family: the single design for the box's range at vtol if the box meets vtol, else the
  // boundary's shortest, refined, certified (the unrefined one if that fails, then the next
  // shortest); when none holds, the lowest worst. At most 1 + 17 + 8 designs, 4 certified (29 more
  // when the deep walk runs).
  Trial best_banded(const Family& f) const {
    Trial single;
    single.w = std::sqrt(box.wn.lo * box.wn.hi), single.shaper = f.unit;
    single.band = BoxCandidate::Band{box.wn.lo / single.w, box.wn.hi / single.w, options.vtol};
    single = evaluated(std::move(single), BoxSearch::certified);
    if (single.feasible) return single;
    Walk w = walk(f, tighten_steps(f.type, options.vtol, kTightenSteps));
    // None feasible down to vtol/16: walked again from vtol/1024 (si on 0.9:1.1 Hz, zeta 0:0.3
    // needs a design vtol of 3e-4 for 0.01), at the cost of at most 29 designs more.
    if (const int deep = tighten_steps(f.type, options.vtol, kDeepTightenSteps);
        w.boundary.empty() && deep > kTightenSteps) {
      std::optional<Trial> lowest = std::move(w.lowest);
      w = walk(f, deep);
      if (lowest && (!w.lowest || lower(*lowest, *w.lowest))) w.lowest = std::move(lowest);
    }
    std::stable_sort(w.boundary.begin(), w.boundary.end(), [](const Point& a, const Point& b) {
      return a.trial.shaper.duration() < b.trial.shaper.duration();
    });
    for (std::size_t i = 0; i < w.boundary.size() && i < 2; ++i) {
      const Point& p = w.boundary[i];
      if (i == 0)
        if (Trial r = refine(f, p, p.trial); r.shaper.duration() < p.trial.shaper.duration())
          if (r = evaluated(std::move(r), BoxSearch::certified); r.feasible) return r;
      if (Trial c = evaluated(p.trial, BoxSearch::certified); c.feasible) return c;
    }
    if (!w.lowest || !lower(*w.lowest, single)) return single;
    return evaluated(*std::move(w.lowest), BoxSearch::certified);
  }

  // The largest design frequency that meets vtol (the shortest design), or the lowest worst, at
  // the family's unit: a coarse scan; from the highest sample that meets vtol (or, when none does,
  // the lowest worst found by golden section, which may lie on a plateau narrower than the scan's
  // step) the boundary above it by bisection, the scan extended upwards while its top still meets
  // vtol. The scan starts where the design is within --max-duration (duration ~ 1/w), if it can.
  // The trial returned is the fine search's.
  Trial shortest(const Family& f) const {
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

  // The feasible design `ok` or, higher, one in an island of feasible design frequencies narrower
  // than the scan's step (2-hump EI on 38:46 Hz at zeta 0.075:0.15: 62.4 to 62.9 Hz, where V
  // dips to 0.0499 between two humps, above the range that ends at 57.6 Hz): around each scan
  // point above it whose score (a lower bound where the search stopped early) came within
  // kIsland of vtol, from the top, the lowest worst by golden section, and the boundary above
  // the first that meets vtol.
  Trial island_above(const Family& f, const std::vector<Trial>& scan, Trial ok, double ratio) const {
    const int n = static_cast<int>(scan.size()) - 1;
    for (int i = n; i > 0 && scan[i].w > ok.w * ratio; --i) {
      if (!(scan[i].score <= limit() * kIsland)) continue;
      std::optional<Trial> met;
      lowest_between(f, scan[i - 1].w, scan[std::min(n, i + 1)].w, kLevelGoldenSteps, met);
      if (met) return highest(f, *std::move(met), kLevelRatio).ok;
    }
    return ok;
  }

  // The design frequency of the lowest worst in [a, b] by golden section (`steps` steps, the
  // fine search), `met` the highest feasible design it evaluated, if any.
  double lowest_between(const Family& f, double a, double b, int steps, std::optional<Trial>& met) const {
    const auto score = [&](double x, double floor, bool ties_lose) {
      Trial t = at(f, x, BoxSearch::fine, {-floor, ties_lose});
      if (t.feasible && (!met || t.w > met->w)) met = t;
      return -t.score;
    };
    return box::golden_max_above(score, a, b, steps).first;
  }

  // A feasible trial and the infeasible design frequency above it (0: none found).
  struct Bracket {
    Trial ok;
    double up = 0.0;
  };
  // From a feasible trial, the boundary above it: up by `ratio` while feasible (at most 8 steps),
  // then `steps` bisections.
  Bracket highest(const Family& f, Trial ok, double ratio, int steps = 14) const {
    Bracket b{std::move(ok), 0.0};
    b.up = b.ok.w * ratio;
    for (int grow = 0; grow < 8; ++grow, b.up *= ratio) {  // each trial evaluated once
      Trial next = at(f, b.up, BoxSearch::fine, feasibility());
      if (!next.feasible) break;
      b.ok = std::move(next);
    }
    return bisected(f, std::move(b), steps);
  }
  Bracket bisected(const Family& f, Bracket b, int steps) const {
    for (int step = 0; step < steps; ++step) {
      Trial mid = at(f, std::sqrt(b.ok.w * b.up), BoxSearch::fine, feasibility());
      if (mid.feasible) b.ok = std::move(mid);
      else b.up = mid.w;
    }
    return b;
  }

  // Whether trial a (of any level) is better than b: feasible first, then shorter; of infeasible
  // ones, within --max-duration first, then the lower worst.
  bool better(const Trial& a, const Trial& b) const {
    if (a.feasible != b.feasible) return a.feasible;
    if (a.feasible) return a.shaper.duration() < b.shaper.duration() * (1.0 - kShorter);
    return lower(a, b);
  }

  // A family that takes vtol (the EI families, unity-magnitude or not) designed at vtol
  // tightened: its humps lower, it leaves more of vtol to the box's damping range and drive, and a
  // higher (shorter) design frequency can meet vtol (EI on a printer's 38:46 Hz at zeta
  // 0.075:0.15 meets vtol 0.05 at no design frequency at design vtol 0.05, and in 0.020712 s at
  // 0.0459). Levels vtol 2^(-k/4), k = 1, 2, ... while each is better (the best taken to be
  // unimodal in k), then k* +- 1/2, then +- 1/4. While one is feasible, a level is tried at the
  // best's duration or, infeasible there, by golden section (12 steps) up to a scan step higher,
  // and from a feasible design its boundary above it found (8 bisections; the best's polished by 6
  // more); while none is, its lowest worst sought by golden section (8 steps) within a scan step of
  // the best's design frequency.
  Trial best_over_vtol(const Family& f0) const {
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

  Trial certified(const Family& f, const Trial& t) const {
    Trial c = at(f, t.w, BoxSearch::certified);
    c.vtol = f.vtol;
    return c;
  }

  Trial best(const Family& f) const {
    if (f.banded) return best_banded(f);
    if (f.vtol > 0.0) return best_over_vtol(f);
    return certified(f, shortest(f));
  }
};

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
  std::vector<Family> designed;
  for (const ShaperType type : families) {
    std::string why;
    std::optional<Family> f = family_for(type, box, options.vtol, why);
    if (!f) {
      out.skipped.push_back(fmt::format("{}: {}", shaper_type_name(type), why));
      continue;
    }
    designed.push_back(*std::move(f));
  }
  require_search_within(designed, box, options);
  out.candidates.resize(designed.size());
  // The longest searches handed out first (the banded families' designs, then the levels of design
  // vtol), so that on several threads the last to finish is a short one; each candidate written to
  // its family's slot, the same for any count.
  std::vector<std::size_t> order(designed.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto rank = [&](std::size_t i) { return designed[i].banded ? 0 : (designed[i].vtol > 0.0 ? 1 : 2); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
  parallel_for(designed.size(), options.threads,
               [&](std::size_t j) { out.candidates[order[j]] = candidate_for(box, options, designed[order[j]]); });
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
