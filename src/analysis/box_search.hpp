#pragma once
// design_for_box's search (include/posicast/analysis/box_design.hpp): a family, its trials, what a
// family's search keeps, and the Search itself, in parts: box_design.cpp (a trial, the choice
// between trials, the families and their candidates), box_scan.cpp (the design-frequency scan and
// its bisections), box_levels.cpp (the EI families' levels of design vtol), box_banded.cpp (the
// banded families' walk over band and vtol). Private to the analysis library.
#include <optional>
#include <utility>
#include <vector>

#include "box_signal.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/sensitivity.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast::box {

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

// The unit's design at design frequency w: its impulses at times t / w.
Shaper scaled(const Shaper& unit, double w);

// A banded family's design at the box's middle (sqrt(lo hi), the middle damping) for the box's
// frequencies widened by `widen` each side (in ratio), V <= `vtol` over them.
Expected<Shaper> banded_design(ShaperType type, const UncertainBox& box, double widen, double vtol,
                               BoxCandidate::Band* band = nullptr);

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
int vtol_steps(ShaperType type, double vtol);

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

  const box::InverseWidth& inverse_width(const Shaper& s) const;

  // t with its worsts over the box (and its d_m, with compensate). With a cut, a trial whose score
  // is found to lose to it stops there, infeasible, its score a part of the worst that already
  // loses (box::Cut).
  Trial evaluated(Trial t, BoxSearch search, box::Cut cut = {}) const;
  double limit() const { return options.vtol * (1.0 + kVtolSlack); }
  // Only whether the trial is feasible matters (an infeasible one is dropped).
  box::Cut feasibility() const { return {limit(), false}; }
  // Where a trial matters for its feasibility and, while none is feasible (lowest > vtol), for a
  // score below the lowest so far: one at or above it is neither.
  box::Cut against(double lowest) const { return lowest > limit() ? box::Cut{lowest, true} : feasibility(); }

  // The trial at design frequency w, kept to the frequencies a Mode takes (the scan reaches 1.25x
  // past the box, whose own edges may be the limits).
  Trial at(const Family& f, double w, BoxSearch search, box::Cut cut = {}) const;

  // The scan's step in design frequency: kFreqScanSteps over the box's range widened 1.25x each side.
  double scan_ratio() const { return std::pow(box.wn.hi / box.wn.lo * 1.5625, 1.0 / kFreqScanSteps); }

  // The unit's band where V <= vtol (its design at 1 rad/s), if it has one.
  std::optional<Insensitivity> band_of(const Shaper& unit) const;

  // The family's unit designed at vtol v instead; none where it designs none.
  std::optional<Family> family_at(const Family& f, double v) const;

  // Of two trials that miss vtol, the one to fall back on: within --max-duration first, then the
  // lower worst.
  bool lower(const Trial& a, const Trial& b) const;

  // A banded family's design at grid point (j, k), evaluated; none where the family designs none.
  std::optional<Trial> banded_at(const Family& f, double j, double k, BoxSearch search, box::Cut cut) const;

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
  Walk walk(const Family& f, int K) const;

  // From a feasible grid point, bisection toward its infeasible neighbours: vtol loosened toward
  // k - 1, then the band narrowed toward j - 1 (fine); the shortest feasible design met.
  Trial refine(const Family& f, const Point& p, Trial best) const;

  // A banded family: the single design for the box's range at vtol if the box meets vtol, else the
  // boundary's shortest, refined, certified (the unrefined one if that fails, then the next
  // shortest); when none holds, the lowest worst. At most 1 + 17 + 8 designs, 4 certified (29 more
  // when the deep walk runs).
  Trial best_banded(const Family& f) const;

  // The largest design frequency that meets vtol (the shortest design), or the lowest worst, at
  // the family's unit: a coarse scan; from the highest sample that meets vtol (or, when none does,
  // the lowest worst found by golden section, which may lie on a plateau narrower than the scan's
  // step) the boundary above it by bisection, the scan extended upwards while its top still meets
  // vtol. The scan starts where the design is within --max-duration (duration ~ 1/w), if it can.
  // The trial returned is the fine search's.
  Trial shortest(const Family& f) const;

  // The feasible design `ok` or, higher, one in an island of feasible design frequencies narrower
  // than the scan's step (2-hump EI on 38:46 Hz at zeta 0.075:0.15: 62.4 to 62.9 Hz, where V
  // dips to 0.0499 between two humps, above the range that ends at 57.6 Hz): around each scan
  // point above it whose score (a lower bound where the search stopped early) came within
  // kIsland of vtol, from the top, the lowest worst by golden section, and the boundary above
  // the first that meets vtol.
  Trial island_above(const Family& f, const std::vector<Trial>& scan, Trial ok, double ratio) const;

  // The design frequency of the lowest worst in [a, b] by golden section (`steps` steps, the
  // fine search), `met` the highest feasible design it evaluated, if any.
  double lowest_between(const Family& f, double a, double b, int steps, std::optional<Trial>& met) const;

  // A feasible trial and the infeasible design frequency above it (0: none found).
  struct Bracket {
    Trial ok;
    double up = 0.0;
  };
  // From a feasible trial, the boundary above it: up by `ratio` while feasible (at most 8 steps),
  // then `steps` bisections.
  Bracket highest(const Family& f, Trial ok, double ratio, int steps = 14) const;
  Bracket bisected(const Family& f, Bracket b, int steps) const;

  // Whether trial a (of any level) is better than b: feasible first, then shorter; of infeasible
  // ones, within --max-duration first, then the lower worst.
  bool better(const Trial& a, const Trial& b) const;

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
  Trial best_over_vtol(const Family& f0) const;

  Trial certified(const Family& f, const Trial& t) const;

  Trial best(const Family& f) const;
};

}  // namespace posicast::box
