// The banded families' search (si, um_si) over their band and design vtol (box_search.hpp,
// Search::best_banded).
#include <algorithm>
#include <cmath>
#include <limits>

#include "box_search.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast::box {

Expected<Shaper> banded_design(ShaperType type, const UncertainBox& box, double widen, double vtol,
                               BoxCandidate::Band* band) {
  const double wc = std::sqrt(box.wn.lo * box.wn.hi);
  ShaperDesign design;
  design.vtol = vtol;
  design.band_low = box.wn.lo / wc / widen, design.band_high = box.wn.hi / wc * widen;
  if (band != nullptr) *band = {design.band_low, design.band_high, vtol};
  return design_shaper(type, Mode(wc, box.zeta.mid()), design);
}

namespace {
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
}  // namespace

std::optional<Trial> Search::banded_at(const Family& f, double j, double k, BoxSearch search, box::Cut cut) const {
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

Search::Walk Search::walk(const Family& f, int K) const {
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

Trial Search::refine(const Family& f, const Point& p, Trial best) const {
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

Trial Search::best_banded(const Family& f) const {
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

}  // namespace posicast::box
