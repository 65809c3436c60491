// The worst over a box (analysis/box_design.hpp) against brute force through predict(), the
// library's independent exact path (exact_chain + r_value): its value is attained where it says,
// no grid point of the box exceeds its certified bound, and it finds what the grid finds. The
// design's candidates are the shortest that meet vtol: a little shorter (a design frequency 0.1 %
// higher) no longer does, by brute force.
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../../src/analysis/box_signal.hpp"  // the d_m search's cut evaluations, alone
#include "posicast/analysis/advise.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/move.hpp"
#include "posicast/analysis/predict.hpp"
#include "posicast/analysis/range_design.hpp"
#include "posicast/rt/shaper_families.hpp"

using namespace posicast;
constexpr double pi = std::numbers::pi;

namespace {
// |R|/H at one point of the box by predict() (H the command's largest |value|).
double at_point(const Shaper& s, double d_m, const UncertainBox& b, double wn, double zeta, double d, double dn) {
  Move m;
  m.mode = Mode(wn, zeta);
  m.designed = s;
  m.command = b.command;
  m.drive = b.drive;
  if (d_m > 0.0) m.drive.inverse = d_m;
  m.drive.deadzone = d;
  if (b.deadzone_negative) m.drive.deadzone_negative = dn;
  double H = 0.0;
  for (const Knot& k : b.command.knots()) H = std::max(H, std::abs(k.y));
  return predict(m).r.magnitude() / H;
}

double lerp(Interval v, int i, int n) { return n == 0 ? v.lo : v.lo + (v.hi - v.lo) * i / n; }

// The largest |R|/H on a (nw+1) x (nz+1) x (nd+1) grid of the box (x (nd+1) for an asymmetric side).
double brute_force(const Shaper& s, double d_m, const UncertainBox& b, int nw, int nz, int nd) {
  double worst = 0.0;
  const int nn = b.deadzone_negative ? nd : 0;
  for (int i = 0; i <= nw; ++i)
    for (int j = 0; j <= (b.zeta.known() ? 0 : nz); ++j)
      for (int k = 0; k <= (b.deadzone.known() ? 0 : nd); ++k)
        for (int l = 0; l <= nn; ++l) {
          const double dn = b.deadzone_negative ? lerp(*b.deadzone_negative, l, nn) : 0.0;
          worst = std::max(worst, at_point(s, d_m, b, lerp(b.wn, i, nw), lerp(b.zeta, j, b.zeta.known() ? 0 : nz),
                                           lerp(b.deadzone, k, b.deadzone.known() ? 0 : nd), dn));
        }
  return worst;
}

// The worst's three properties against the brute force: attained at `at`, within the certified
// bound, and at least the grid's (within `search_tol`, the search's measured accuracy).
void expect_worst(const Shaper& s, double d_m, const UncertainBox& b, int nw, int nz, int nd, double search_tol,
                  double gap = 5e-3) {
  const BoxWorst w = worst_over_box(s, d_m, b);
  ASSERT_TRUE(w.bound.has_value());
  EXPECT_NEAR(w.value, at_point(s, d_m, b, w.at.wn, w.at.zeta, w.at.d, w.at.d_negative), 1e-12 + 1e-10 * w.value);
  const double brute = brute_force(s, d_m, b, nw, nz, nd);
  EXPECT_LE(brute, *w.bound * (1.0 + 1e-12)) << "the certificate";
  EXPECT_GE(w.value, brute - search_tol) << "the search";
  EXPECT_LE(*w.bound - w.value, gap) << "the bound's gap";
}

// The paper's crane: rope 4-8 m, d in [0.05, 0.1] of a 0.5 m/s step (and a rate limit, m/s^2,
// and a damping range).
UncertainBox crane_box(std::optional<double> rate_limit = std::nullopt, Interval zeta = {}) {
  UncertainBox b;
  b.wn = {pendulum_wn(8.0), pendulum_wn(4.0)};
  b.zeta = zeta;
  b.deadzone = {0.05, 0.1};
  b.drive.rate_limit = rate_limit;
  b.command = PiecewiseLinear::step(0.5);
  return b;
}

// Frequencies lo to hi Hz and damping ratios `zeta`.
UncertainBox hz_box(double lo, double hi, Interval zeta = {}) {
  UncertainBox b;
  b.wn = {2 * pi * lo, 2 * pi * hi};
  b.zeta = zeta;
  return b;
}

// design_for_box of b over `families` at vtol (with d_m chosen: compensate).
BoxDesign design_of(const UncertainBox& b, std::vector<ShaperType> families, double vtol = 0.05,
                    bool compensate = false) {
  BoxOptions o;
  o.vtol = vtol, o.compensate = compensate, o.families = std::move(families);
  return design_for_box(b, o);
}

// design_of's one candidate, which meets vtol (none, and a failure, otherwise).
std::optional<BoxCandidate> sole_feasible(const UncertainBox& b, std::vector<ShaperType> families, double vtol,
                                          bool compensate = false) {
  BoxDesign d = design_of(b, std::move(families), vtol, compensate);
  if (d.candidates.size() != 1 || !d.candidates[0].feasible) {
    ADD_FAILURE() << d.candidates.size() << " candidates, expected one that meets vtol " << vtol;
    return std::nullopt;
  }
  return std::move(d.candidates[0]);
}
}  // namespace

TEST(BoxWorst, AnEiHumpInsideTheRangeIsFoundAndBounded) {
  // EI at 1 rad/s: its hump V = vtol at the design frequency, inside [0.9, 1.1] (its zeros outside).
  const Shaper ei = designed_shaper(ShaperType::ei, Mode(1.0), ShaperDesign{0, 0.05});
  UncertainBox b;
  b.wn = {0.9, 1.1};
  const BoxWorst w = worst_over_box(ei, 0.0, b);
  EXPECT_NEAR(w.value, 0.05, 1e-8);
  EXPECT_NEAR(w.at.wn, 1.0, 1e-3);
  expect_worst(ei, 0.0, b, 400, 0, 0, 1e-12);
}

TEST(BoxWorst, ThePaperCraneThroughARateLimitAgreesWithBruteForce) {
  UncertainBox b = crane_box(0.4);
  b.zeta = {0.0, 0.04};
  const Shaper zvd = designed_shaper(ShaperType::zvd, Mode(pendulum_wn(6.0), 0.02));
  for (const double d_m : {0.0, 0.06, 0.085}) expect_worst(zvd, d_m, b, 60, 4, 20, 1e-9);
}

TEST(BoxWorst, AsymmetricDeadZoneSaturationBacklashAndAMove) {
  UncertainBox b = crane_box();
  b.deadzone_negative = Interval{0.02, 0.08};
  b.drive.saturation = 0.45;
  b.drive.backlash = 0.01;
  PointToPoint p2p{2.0, 0.5, 0.4};
  b.command = point_to_point_command(p2p);
  const Shaper zv = designed_shaper(ShaperType::zv, Mode(pendulum_wn(6.0)));
  // Two widths: the product grid is capped at 120 per side, so the bound's gap is wider (7e-3 here).
  expect_worst(zv, 0.03, b, 40, 0, 6, 1e-9, 1e-2);
}

namespace {
// A random box (every third rate-limited) and a shaper of family trial % 15 designed at its middle.
std::pair<UncertainBox, Shaper> random_case(std::mt19937& rng, int trial) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const ShaperType type = range_families()[static_cast<std::size_t>(trial) % range_families().size()];
  UncertainBox b;
  const double w0 = 0.5 + 3.0 * u(rng), spread = 1.05 + 0.5 * u(rng);
  b.wn = {w0 / std::sqrt(spread), w0 * std::sqrt(spread)};
  b.zeta = {0.1 * u(rng), 0.0};
  b.zeta.hi = b.zeta.lo + 0.05 * u(rng);
  const double H = 0.5 + u(rng);
  b.command = PiecewiseLinear::step(H);
  b.deadzone = {0.05 * H * u(rng), 0.0};
  b.deadzone.hi = b.deadzone.lo + 0.2 * H * u(rng);
  if (trial % 3 == 1) b.drive.rate_limit = H * w0 * (0.5 + u(rng));
  ShaperDesign design;
  design.band_low = 0.8, design.band_high = 1.25;
  return {b, designed_shaper(type, Mode(w0, b.zeta.mid()), design)};
}
}  // namespace

TEST(BoxWorst, RandomBoxesOfEveryFamilyAgreeWithBruteForce) {
  std::mt19937 rng(20261224);
  for (int trial = 0; trial < 12; ++trial) {
    const auto [b, s] = random_case(rng, trial);
    SCOPED_TRACE(std::string(shaper_type_name(s.type())) + " trial " + std::to_string(trial));
    expect_worst(s, trial % 2 ? 0.5 * b.deadzone.mid() : 0.0, b, 80, 3, 12, 1e-9);
  }
}

TEST(BoxAdvice, AtAKnownModeItIsSection41sExactMinimax) {
  // No rate limit, one mode: advise_inverse_deadzone's exact minimax (tests/analysis/test_advise.cpp).
  const Mode mode(pendulum_wn(6.0), 0.01);
  UncertainBox b = crane_box();
  b.wn = {mode.wn(), mode.wn()};
  b.zeta = {0.01, 0.01};
  for (const ShaperType type : {ShaperType::zv, ShaperType::zvd, ShaperType::ei}) {
    const Shaper s = designed_shaper(type, mode);
    const DeadzoneAdvice exact = advise_inverse_deadzone(s, mode, 0.5, 0.05, 0.1);
    const BoxAdvice a = advise_over_box(s, b);
    SCOPED_TRACE(std::string(shaper_type_name(type)));
    EXPECT_NEAR(a.unmitigated.value, exact.unmitigated.value / 0.5, 1e-9);
    // The coarse golden section in d_m: within 1e-4 H of the minimax, never below it.
    EXPECT_GE(a.mitigated.value, exact.mitigated.value / 0.5 - 1e-9);
    EXPECT_LE(a.mitigated.value, exact.mitigated.value / 0.5 + 1e-4);
  }
}

TEST(BoxAdvice, OverTheRopeRangeOneWidthServesEveryLength) {
  // The paper's crane over 4-8 m: the box's d_m is no worse than the one advised at any single
  // length, and no worse than a scan of 41 widths by brute force.
  UncertainBox b = crane_box();
  const Shaper zv = designed_shaper(ShaperType::zv, Mode(pendulum_wn(6.0)));
  const BoxAdvice a = advise_over_box(zv, b);
  double best_scan = 1e300;
  for (int i = 0; i <= 40; ++i) best_scan = std::min(best_scan, brute_force(zv, 0.15 * i / 40, b, 40, 0, 10));
  EXPECT_LE(a.mitigated.value, best_scan + 1e-6);
  for (const double L : {4.0, 6.0, 8.0}) {
    const DeadzoneAdvice one = advise_inverse_deadzone(zv, Mode(pendulum_wn(L)), 0.5, 0.05, 0.1);
    EXPECT_LE(a.mitigated.value, worst_over_box(zv, one.d_m, b).value + 1e-4) << L;  // the d_m search's accuracy
  }
}

TEST(BoxDesign, EachCandidateIsTheShortestThatMeetsVtol) {
  const UncertainBox b = hz_box(0.4, 0.6, {0.05, 0.05});
  const BoxDesign d = design_of(b, {ShaperType::ei, ShaperType::zvdd, ShaperType::two_hump_ei});
  ASSERT_EQ(d.candidates.size(), 3u);
  for (const BoxCandidate& c : d.candidates) {
    SCOPED_TRACE(std::string(shaper_type_name(c.type)));
    ASSERT_TRUE(c.feasible);
    EXPECT_LE(brute_force(c.shaper, 0.0, b, 2000, 0, 0), 0.05 * (1 + 1e-6));
    // 0.1 % higher (0.1 % shorter): the brute force finds more than vtol.
    const Shaper shorter =
        designed_shaper(c.type, Mode(c.design.wn() * 1.001, 0.05), ShaperDesign{0, c.design_vtol.value_or(0.05)});
    EXPECT_GT(brute_force(shorter, 0.0, b, 2000, 0, 0), 0.05 * (1 + 1e-6));
  }
  // The audit's plateau points were 2.014 s (EI), 3.014 s (ZVDD); the shortest are 1.9668 and 2.7937.
  EXPECT_NEAR(d.candidates[0].shaper.duration(), 1.96676, 1e-4);
  EXPECT_NEAR(d.candidates[1].shaper.duration(), 2.79371, 1e-4);
  EXPECT_EQ(d.candidates[d.chosen].type, ShaperType::ei);
}

TEST(BoxDesign, ThePaperCraneWithCompensationMeetsWhatItClaims) {
  UncertainBox b = crane_box(0.4);
  const BoxDesign d = design_of(b, {ShaperType::zvd, ShaperType::two_hump_ei}, 0.1, true);
  ASSERT_TRUE(d.feasible);
  const BoxCandidate& c = d.candidates[d.chosen];
  EXPECT_GT(c.d_m, 0.0);
  EXPECT_LE(brute_force(c.shaper, c.d_m, b, 60, 0, 30), 0.1 * (1 + 1e-6));
  EXPECT_LE(brute_force(c.shaper, c.d_m, b, 60, 0, 30), *c.residual.bound);
  // Without the inverse the same shaper leaves more through the dead-zone.
  EXPECT_GT(worst_over_box(c.shaper, 0.0, b).value, c.residual.value);
}

// The largest V (|R|/H of a step, no drive) of s on a (nw + 1) x (nz + 1) grid of the box, by
// residual_vibration (the closed form of eq. 12, not the box search).
double dense_vibration(const Shaper& s, const UncertainBox& b, int nw, int nz) {
  double worst = 0.0;
  for (int i = 0; i <= nw; ++i)
    for (int j = 0; j <= nz; ++j)
      worst = std::max(worst, residual_vibration(s, Mode(lerp(b.wn, i, nw), lerp(b.zeta, j, nz))));
  return worst;
}

TEST(BoxDesign, ABandedFamilyWidensItsBandAndTightensItsVtolForADampingRange) {
  // The reviewer's box: 0.99-1.01 Hz, zeta 0.4-0.5. um_si designed for the range at vtol 0.01 (the
  // single design) leaves 0.0548 at zeta 0.5; the search's design meets 0.01, by a dense grid, and
  // is shorter than the reviewer's hand-made one (band 0.9:1.1 at vtol 0.005, which also meets it).
  const UncertainBox b = hz_box(0.99, 1.01, {0.4, 0.5});
  // si is solved up to zeta 0.3: um_si alone designs here
  const std::optional<BoxCandidate> um = sole_feasible(b, {ShaperType::um_si, ShaperType::si}, 0.01);
  ASSERT_TRUE(um && um->band);
  const BoxCandidate& c = *um;
  const Mode middle(2 * pi, 0.45);
  const double wc = std::sqrt(b.wn.lo * b.wn.hi), low = b.wn.lo / wc, high = b.wn.hi / wc;
  const Shaper single = designed_shaper(ShaperType::um_si, Mode(wc, 0.45),
                                        ShaperDesign{.vtol = 0.01, .band_low = low, .band_high = high});
  EXPECT_GT(dense_vibration(single, b, 200, 100), 0.05);
  EXPECT_LT(c.band->vtol, 0.01);
  EXPECT_LE(c.band->low, low);
  EXPECT_GE(c.band->high, high);
  // The dense grid holds the box's corners, where the worst is: it equals the search's value.
  const double dense = dense_vibration(c.shaper, b, 400, 200);
  EXPECT_LE(dense, 0.01 * (1 + 1e-6));
  EXPECT_NEAR(dense, c.residual.value, 1e-9);
  EXPECT_LE(dense, *c.residual.bound);
  // The same shaper from its reported band and vtol (the JSON's band and design_vtol).
  const Shaper again =
      designed_shaper(ShaperType::um_si, c.design,
                      ShaperDesign{.vtol = c.band->vtol, .band_low = c.band->low, .band_high = c.band->high});
  EXPECT_EQ(again.duration(), c.shaper.duration());
  const Shaper reviewers =
      designed_shaper(ShaperType::um_si, middle, ShaperDesign{.vtol = 0.005, .band_low = 0.9, .band_high = 1.1});
  EXPECT_LE(dense_vibration(reviewers, b, 400, 200), 0.01);
  EXPECT_LT(c.shaper.duration(), reviewers.duration());
}

TEST(BoxDesign, AWideDampingRangeTightensTheDesignVtolPastASixteenth) {
  // A reviewer's box: 0.9-1.1 Hz, zeta 0-0.3, vtol 0.01. si meets it only at a design vtol below
  // 0.01/16 (the first walk's tightest): the deep walk finds one, and a dense grid agrees.
  const UncertainBox b = hz_box(0.9, 1.1, {0.0, 0.3});
  const std::optional<BoxCandidate> si = sole_feasible(b, {ShaperType::si}, 0.01);
  ASSERT_TRUE(si && si->band);
  const BoxCandidate& c = *si;
  EXPECT_LT(c.band->vtol, 0.01 / 16);
  // The deep walk crosses the first one's grid points (k <= 8 at j >= 3), whose designs it reuses:
  // the design that re-designing them found (band 0.9045:1.1055 at 1.258e-4, 1.90225 s; si's search
  // is to 1e-7 relative: GrowingLp's pivoting rules for 20:1 bands moved it by 5.4e-8 from 1.9022452457).
  EXPECT_NEAR(c.band->vtol, 1.258195571835355e-4, 1e-9 * c.band->vtol);
  EXPECT_NEAR(c.shaper.duration(), 1.9022451436064891, 1e-9);
  const double dense = dense_vibration(c.shaper, b, 400, 60);
  EXPECT_LE(dense, 0.01 * (1 + 1e-6));
  EXPECT_NEAR(dense, c.residual.value, 1e-6);  // the grid's 1/400 of the range from the worst's place
}

TEST(BoxDesign, ABoxAtTheFrequencyLimitDesignsEveryFamily) {
  // 1e8-1.5e8 Hz (the top edge 0.94e9 rad/s, below Mode's 1e9): the scans reach 1.25x past it and
  // are kept to 1e9 rad/s; 3-hump EI threw there (a wn of 1.2e9), and it meets vtol.
  const UncertainBox b = hz_box(1e8, 1.5e8);
  const BoxDesign d = design_for_box(b, BoxOptions{});
  EXPECT_TRUE(d.skipped.empty());
  bool three_hump = false;
  for (const BoxCandidate& c : d.candidates) {
    EXPECT_LE(c.design.wn(), 1e9);
    if (c.type == ShaperType::three_hump_ei) three_hump = c.feasible;
  }
  EXPECT_TRUE(three_hump);
}

TEST(BoxDesign, AFamilyBelowItsVtolMinimumIsSkippedSayingSo) {
  const BoxDesign d = design_of(hz_box(1.0, 2.0), {ShaperType::um_si, ShaperType::zv}, 0.0005);
  ASSERT_EQ(d.skipped.size(), 1u);
  EXPECT_EQ(d.skipped[0], "um_si: solved for vtol >= 0.001 only");
  EXPECT_EQ(d.candidates.size(), 1u);
}

TEST(BoxDesign, ABandedFamilyKeepsItsSingleDesignWhenThatMeetsTheBox) {
  // Frequencies and one damping: si and um_si for the range at vtol meet it; nothing searched.
  const UncertainBox b = hz_box(0.4, 0.6, {0.05, 0.05});
  const BoxDesign d = design_of(b, {ShaperType::si, ShaperType::um_si});
  ASSERT_EQ(d.candidates.size(), 2u);
  const double wc = std::sqrt(b.wn.lo * b.wn.hi);
  for (const BoxCandidate& c : d.candidates) {
    SCOPED_TRACE(std::string(shaper_type_name(c.type)));
    ASSERT_TRUE(c.feasible);
    const Shaper single = designed_shaper(
        c.type, Mode(wc, 0.05), ShaperDesign{.vtol = 0.05, .band_low = b.wn.lo / wc, .band_high = b.wn.hi / wc});
    EXPECT_EQ(c.shaper.duration(), single.duration());
    EXPECT_EQ(c.band->vtol, 0.05);
    EXPECT_LE(dense_vibration(c.shaper, b, 2000, 0), 0.05 * (1 + 1e-6));
  }
}

TEST(BoxDesign, SiOverThePaperCraneThroughTheDriveMeetsVtol) {
  // The crane's box with a damping range, its dead-zones and a rate limit, d_m chosen: si designed
  // for the lengths' frequencies at vtol leaves 0.134; widened and tightened it meets 0.05, by brute
  // force through predict().
  UncertainBox b = crane_box(0.4, {0.0, 0.02});
  const std::optional<BoxCandidate> si = sole_feasible(b, {ShaperType::si}, 0.05, true);
  ASSERT_TRUE(si && si->band);
  const BoxCandidate& c = *si;
  EXPECT_GT(c.band->high / c.band->low, b.wn.hi / b.wn.lo);
  const double brute = brute_force(c.shaper, c.d_m, b, 60, 4, 30);
  EXPECT_LE(brute, 0.05 * (1 + 1e-6));
  EXPECT_LE(brute, *c.residual.bound);
}

TEST(BoxDesign, CertifiedIsFeasibleByTheVerifiedBoundsNotTheWorstFound) {
  // 1-1.2 Hz at vtol 0.9: um_si's single design keeps V = 0.9 on the band (the LP's), so its worst
  // found meets vtol and its bound (about 3e-4 above) does not; so does zv's shortest, V = 0.9 at
  // the box's lowest frequency. At 1.2e8-1.5e8 Hz zv's design frequency is held at Mode's limit
  // (1e9 rad/s), where it leaves 0.38 (|cos(pi r / 2)| at r = 0.75), bounded below 0.9, and a dense
  // grid of the box agrees with its bound.
  const UncertainBox b = hz_box(1.0, 1.2);
  const BoxDesign d = design_of(b, {ShaperType::zv, ShaperType::um_si}, 0.9);
  ASSERT_EQ(d.candidates.size(), 2u);
  for (const BoxCandidate& c : d.candidates) {
    SCOPED_TRACE(std::string(shaper_type_name(c.type)));
    ASSERT_TRUE(c.feasible);
    EXPECT_FALSE(c.certified);
    EXPECT_LE(c.residual.value, 0.9 * (1 + 1e-6));
    EXPECT_GT(*c.residual.bound, 0.9);
  }
  // The chosen (the shorter, um_si) is feasible, not certified: the design says both.
  EXPECT_EQ(d.candidates[d.chosen].type, ShaperType::um_si);
  EXPECT_TRUE(d.feasible);
  EXPECT_FALSE(d.certified);
  const UncertainBox top = hz_box(1.2e8, 1.5e8);
  const BoxDesign held = design_of(top, {ShaperType::zv}, 0.9);
  ASSERT_EQ(held.candidates.size(), 1u);
  const BoxCandidate& zv = held.candidates[0];
  EXPECT_DOUBLE_EQ(zv.design.wn(), 1e9);
  EXPECT_TRUE(zv.certified && held.certified);
  EXPECT_LE(std::max(*zv.linear.bound, *zv.residual.bound), 0.9);
  EXPECT_NEAR(zv.residual.value, std::cos(pi / 2 * 2 * pi * 1.2e8 / 1e9), 1e-9);
  EXPECT_LE(dense_vibration(zv.shaper, top, 2000, 0), *zv.residual.bound);
}

// The shortest design of `type` meeting vtol 0.05 on b by the closed form alone (dense_vibration on
// a 200 x 12 grid), at design vtol `v`: design frequencies scanned in 400 log-steps from the box's
// lowest / 1.25 to twice its highest, the highest feasible bisected 30 times; 0 where none is.
double brute_shortest(ShaperType type, const UncertainBox& b, double v) {
  const Shaper unit = designed_shaper(type, Mode(1.0, b.zeta.mid()), ShaperDesign{0, v});
  const auto meets = [&](double w) {
    const Shaper s = designed_shaper(type, Mode(w, b.zeta.mid()), ShaperDesign{0, v});
    return dense_vibration(s, b, 200, 12) <= 0.05 * (1 + 1e-6);
  };
  const double lo = b.wn.lo / 1.25, hi = b.wn.hi * 2.0;
  for (int i = 400; i >= 0; --i) {
    double ok = lo * std::pow(hi / lo, i / 400.0), up = ok * std::pow(hi / lo, 1 / 400.0);
    if (!meets(ok)) continue;
    for (int k = 0; k < 30; ++k) (meets(std::sqrt(ok * up)) ? ok : up) = std::sqrt(ok * up);
    return unit.duration() / ok;
  }
  return 0.0;
}

TEST(BoxDesign, AnEiFamilyTightensItsDesignVtolWhereTheDampingRangeNeedsIt) {
  // A printer's axis (the reviewer's): 38-46 Hz, Klipper's damping range 0.075-0.15. Designed at
  // vtol 0.05, EI meets it nowhere (it did not meet it before); a tighter design vtol does. 2-hump
  // EI meets it in a narrow island of design frequencies, 62.4-62.9 Hz (before: 0.03428 s, its
  // scan ended at 57.6 Hz).
  const UncertainBox b = hz_box(38.0, 46.0, {0.075, 0.15});
  const BoxDesign d = design_of(b, {ShaperType::ei, ShaperType::two_hump_ei});
  ASSERT_EQ(d.candidates.size(), 2u);
  EXPECT_EQ(brute_shortest(ShaperType::ei, b, 0.05), 0.0);
  ASSERT_TRUE(d.candidates[0].design_vtol.has_value());
  EXPECT_LT(*d.candidates[0].design_vtol, 0.05);
  for (const BoxCandidate& c : d.candidates) {
    SCOPED_TRACE(std::string(shaper_type_name(c.type)));
    ASSERT_TRUE(c.feasible);
    ASSERT_TRUE(c.design_vtol.has_value());
    EXPECT_LE(dense_vibration(c.shaper, b, 400, 30), 0.05 * (1 + 1e-6));
    // Its impulses are the family's at its design vtol and frequency.
    const Shaper again = designed_shaper(c.type, c.design, ShaperDesign{0, c.design_vtol.value_or(0.05)});
    EXPECT_NEAR(again.duration(), c.shaper.duration(), 1e-12);
    // The brute force over 17 design vtols (2^(-1/8) apart, to vtol/4): the walk's levels reach its
    // shortest (measured: ei equal to 1e-5, 2hump_ei 0.5 % shorter, the brute's grid missing part
    // of the island), within 0.1 %.
    double brute = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 16; ++k)
      if (const double t = brute_shortest(c.type, b, 0.05 * std::exp2(-k / 8.0)); t > 0.0) brute = std::min(brute, t);
    EXPECT_LE(c.shaper.duration(), brute * 1.001);
    EXPECT_GE(c.shaper.duration(), brute * (1 - 1e-3));  // the dense grid: no shorter design meets vtol
  }
  EXPECT_LT(d.candidates[1].shaper.duration(), 0.7 * 0.03428);
}

TEST(BoxDesign, AnEiFamilyWithoutASolutionAtVtolStartsFromATighterOne) {
  // 38-46 Hz, zeta 0.1-0.3, vtol 0.1: 3-hump EI has no solution at zeta 0.2 for vtol 0.1 (it was
  // skipped, "solved for vtol >= 0.001 only"); at a tighter design vtol it has, and meets the box.
  const UncertainBox b = hz_box(38.0, 46.0, {0.1, 0.3});
  const BoxDesign d = design_of(b, {ShaperType::three_hump_ei}, 0.1);
  EXPECT_TRUE(d.skipped.empty());
  ASSERT_EQ(d.candidates.size(), 1u);
  const BoxCandidate& c = d.candidates[0];
  ASSERT_TRUE(c.feasible);
  EXPECT_FALSE(design_shaper(ShaperType::three_hump_ei, Mode(1.0, 0.2), ShaperDesign{0, 0.1}));
  EXPECT_LT(*c.design_vtol, 0.1);
  EXPECT_LE(dense_vibration(c.shaper, b, 400, 40), 0.1 * (1 + 1e-6));
}

TEST(BoxDesign, AMaxDurationThatDoesNotBindChangesNothing) {
  // The printer box: um_si meets vtol in 0.0158 s; with --max-duration 0.02 its walk took the
  // longer designs it met for too narrow a band, and it ended at 0.0154 s leaving 0.0591.
  const UncertainBox b = hz_box(38.0, 46.0, {0.075, 0.15});
  BoxOptions o;
  o.families = {ShaperType::um_si};
  const BoxDesign free = design_for_box(b, o);
  o.max_duration = 0.02;
  const BoxDesign bound = design_for_box(b, o);
  ASSERT_TRUE(free.feasible && bound.feasible);
  EXPECT_LT(free.candidates[0].shaper.duration(), 0.02);
  EXPECT_EQ(bound.candidates[0].shaper.duration(), free.candidates[0].shaper.duration());
}

TEST(BoxDesign, EachFamilyKeepsWithinMaxDurationWhereItCan) {
  // The reviewer's crane: nothing meets vtol 0.05 within 8 s; each family's fallback is its
  // lowest worst within 8 s (a banded one's walk, too, where a design of it is that short).
  UncertainBox b = crane_box(0.4);
  BoxOptions o;
  o.compensate = true, o.max_duration = 8.0;
  o.families = {ShaperType::zvd, ShaperType::three_hump_ei, ShaperType::two_hump_ei};
  const BoxDesign d = design_for_box(b, o);
  ASSERT_EQ(d.candidates.size(), 3u);
  EXPECT_FALSE(d.feasible);
  for (const BoxCandidate& c : d.candidates) {
    SCOPED_TRACE(std::string(shaper_type_name(c.type)));
    EXPECT_LE(c.shaper.duration(), 8.0);
  }
  EXPECT_LE(d.candidates[d.chosen].shaper.duration(), 8.0);
}

TEST(BoxDesign, NoneMeetsVtolTheLowestWorstIsChosenAndFlagged) {
  const UncertainBox b = hz_box(0.1, 3.0);
  const BoxDesign d = design_of(b, {ShaperType::zv, ShaperType::zvd, ShaperType::three_hump_ei});
  EXPECT_FALSE(d.feasible);
  for (const BoxCandidate& c : d.candidates)
    EXPECT_GE(std::max(c.linear.value, c.residual.value),
              std::max(d.candidates[d.chosen].linear.value, d.candidates[d.chosen].residual.value));
}

TEST(BoxDesign, TheCostGuardNamesTheRangeThatCostsMostAndLetsARunOfSecondsPass) {
  // The reviewer's crane: rope 4-8 m, zeta 0-0.1, dead-zone 0.05-0.1, rate limit 0.4, with the
  // inverse. Refused at 1.44e9 knot terms before (the d_m search counted as 34 fine evaluations a
  // trial: it is 35 coarse); now estimated at 5.9e7 for these two families, and run.
  UncertainBox b = crane_box(0.4, {0.0, 0.1});
  BoxOptions o;
  o.compensate = true;
  o.families = {ShaperType::zvd, ShaperType::three_hump_ei};
  EXPECT_NO_THROW(design_for_box(b, o));
  // Refused, it names the range whose collapse to its middle cuts the estimate most: here the
  // dead-zone widths' (the reviewer's measure of the three, by runs with each range narrowed).
  const auto refused = [](const UncertainBox& box, const BoxOptions& options) -> std::string {
    try {
      design_for_box(box, options);
    } catch (const LimitError& e) { return e.argument(); }
    return "not refused";
  };
  o.max_evaluations = 1000;
  EXPECT_EQ(refused(b, o), "deadzone_range");
  // 1-1.01 Hz at zeta 0-0.3, no drive: the damping range's; 1-3 Hz with an asymmetric dead-zone
  // whose negative side spans 0-0.9 of a unit step: that side's.
  UncertainBox damped = hz_box(1.0, 1.01, {0.0, 0.3});
  EXPECT_EQ(refused(damped, o), "zeta_range");
  UncertainBox asymmetric = hz_box(1.0, 3.0);
  asymmetric.deadzone = {0.075, 0.075}, asymmetric.deadzone_negative = Interval{0.0, 0.9};
  EXPECT_EQ(refused(asymmetric, o), "deadzone_negative_range");
}

TEST(BoxDesign, BadBoxesNameTheirArgument) {
  UncertainBox b;
  b.wn = {2.0, 1.0};
  const auto argument = [](const UncertainBox& box, const BoxOptions& o) {
    try {
      design_for_box(box, o);
    } catch (const ArgumentError& e) { return e.argument(); }
    return std::string("none");
  };
  EXPECT_EQ(argument(b, {}), "freq_range");
  b.wn = {1.0, 2.0};
  b.zeta = {0.5, 0.95};
  EXPECT_EQ(argument(b, {}), "zeta_range");
  b.zeta = {0.0, 0.0};
  b.deadzone = {0.2, 0.1};
  EXPECT_EQ(argument(b, {}), "deadzone_range");
  b.deadzone = {0.0, 0.0};
  BoxOptions o;
  o.vtol = 1.0;
  EXPECT_EQ(argument(b, o), "vtol");
  o.vtol = 0.05;
  o.objective = BoxObjective::smoothing;
  EXPECT_EQ(argument(b, o), "objective");
}

// Not run by default (60 s; --gtest_also_run_disabled_tests): random boxes of every family, damped
// up to 0.4, with rate limit, saturation, an asymmetric dead-zone under a two-signed move, against a
// dense brute force. No point exceeds the bound; the gap is large (up to ~1 H) in damped boxes whose
// settle time moves with the width (docs/theory.md, "Design over a box", measured gaps).
TEST(BoxWorst, DISABLED_StressRandomDampedBoxesStayUnderTheBound) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto families = range_families();
  for (int trial = 0; trial < 24; ++trial) {
    UncertainBox b;
    const double w0 = 0.5 + 3 * u(rng), spread = 1.05 + 0.5 * u(rng);
    b.wn = {w0 / std::sqrt(spread), w0 * std::sqrt(spread)};
    b.zeta = {0.2 * u(rng), 0.0};
    b.zeta.hi = b.zeta.lo + 0.2 * u(rng);
    b.deadzone = {0.3 * u(rng), 0.0};
    b.deadzone.hi = b.deadzone.lo + 0.4 * u(rng);
    const int kind = trial % 4;
    if (kind == 1 || kind == 3) b.drive.rate_limit = w0 * (0.3 + u(rng));
    if (kind == 2) {
      b.deadzone_negative = Interval{0.3 * u(rng), 0.0};
      b.deadzone_negative->hi = b.deadzone_negative->lo + 0.4 * u(rng);
      b.drive.saturation = 0.5 + 0.5 * u(rng);
      b.command =
          PiecewiseLinear(std::vector<Knot>{{0, 0}, {0, 1}, {2 / w0, 1}, {2 / w0, -0.6}, {5 / w0, -0.6}, {5 / w0, 0}});
    }
    if (kind == 3) b.drive.saturation = 0.4 + 0.5 * u(rng);
    const ShaperType type = families[rng() % families.size()];
    ShaperDesign design;
    design.band_low = 0.8, design.band_high = 1.25;
    const Shaper s = designed_shaper(type, Mode(w0 * (0.9 + 0.2 * u(rng)), b.zeta.mid()), design);
    const double d_m = u(rng) < 0.5 ? 0.0 : b.deadzone.mid() * u(rng) * 1.5;
    SCOPED_TRACE(std::string(shaper_type_name(type)) + " trial " + std::to_string(trial));
    const BoxWorst w = worst_over_box(s, d_m, b);
    const double brute = brute_force(s, d_m, b, 60, 6, b.deadzone_negative ? 20 : 150);
    EXPECT_LE(brute, *w.bound * (1.0 + 1e-12)) << "the certificate";
    EXPECT_GE(w.value, brute - 1e-9) << "the search";
    std::printf("trial %2d %-12s value %.6f bound %.6f gap %.2e\n", trial, std::string(shaper_type_name(type)).c_str(),
                w.value, *w.bound, *w.bound - w.value);
  }
}

TEST(BoxThreads, AnyThreadCountGivesTheSameBits) {
  // The families, the widths and the d_m scan are independent cases: the same design, worst and
  // advice, bit for bit, on 1, 2 and 3 threads (the paper's crane with a rate limit and d_m).
  UncertainBox b = crane_box(0.4, {0.0, 0.02});
  BoxOptions o;
  o.compensate = true;
  o.families = {ShaperType::zv, ShaperType::si, ShaperType::um_zv};
  const Shaper zvd = designed_shaper(ShaperType::zvd, Mode(pendulum_wn(6.0)));
  const auto same = [](const BoxWorst& x, const BoxWorst& y) {
    EXPECT_EQ(x.value, y.value);
    EXPECT_EQ(x.bound, y.bound);
    EXPECT_EQ(x.sway, y.sway);
    EXPECT_EQ(x.at.wn, y.at.wn);
    EXPECT_EQ(x.at.zeta, y.at.zeta);
    EXPECT_EQ(x.at.d, y.at.d);
  };
  o.threads = 1;
  const BoxDesign d1 = design_for_box(b, o);
  const BoxWorst w1 = worst_over_box(zvd, 0.07, b, BoxSearch::certified, 1);
  const BoxAdvice a1 = advise_over_box(zvd, b, 1);
  for (const unsigned n : {2u, 3u}) {
    SCOPED_TRACE(n);
    o.threads = n;
    const BoxDesign d = design_for_box(b, o);
    ASSERT_EQ(d.candidates.size(), d1.candidates.size());
    EXPECT_EQ(d.chosen, d1.chosen);
    for (std::size_t i = 0; i < d.candidates.size(); ++i) {
      const BoxCandidate &c = d.candidates[i], &c1 = d1.candidates[i];
      EXPECT_EQ(c.type, c1.type);
      EXPECT_EQ(c.design.wn(), c1.design.wn());
      EXPECT_EQ(c.d_m, c1.d_m);
      ASSERT_EQ(c.shaper.impulses().size(), c1.shaper.impulses().size());
      for (std::size_t k = 0; k < c.shaper.impulses().size(); ++k) {
        EXPECT_EQ(c.shaper.impulses()[k].t, c1.shaper.impulses()[k].t);
        EXPECT_EQ(c.shaper.impulses()[k].a, c1.shaper.impulses()[k].a);
      }
      same(c.linear, c1.linear);
      same(c.residual, c1.residual);
    }
    same(worst_over_box(zvd, 0.07, b, BoxSearch::certified, n), w1);
    const BoxAdvice a = advise_over_box(zvd, b, n);
    EXPECT_EQ(a.d_m, a1.d_m);
    same(a.mitigated, a1.mitigated);
    same(a.unmitigated, a1.unmitigated);
  }
}

// The d_m search and the design's searches compare worsts, and a point that has lost its comparison
// stops where that shows (box::Cut): the same result, bit for bit, as evaluating every point whole.
TEST(BoxCut, GoldenSectionWithLosersCutIsGoldenSectionBitForBit) {
  // A stair (ties everywhere) and two humps; a point that loses (at the floor too when ties lose)
  // answers far below it, as a cut evaluation may.
  const auto stair = [](double x) { return -std::floor(std::abs(x - 0.3) * 40.0) / 40.0; };
  const auto humps = [](double x) {
    return std::max(std::exp(-100 * (x - 0.2) * (x - 0.2)), 0.9 * std::exp(-50 * (x - 0.7) * (x - 0.7)));
  };
  for (const auto& f : {std::function<double(double)>(stair), std::function<double(double)>(humps)})
    for (const auto& [lo, hi] : {std::pair{0.0, 1.0}, std::pair{0.25, 0.6}, std::pair{0.5, 0.9}}) {
      const auto whole = box::golden_max(f, lo, hi, 20);
      const auto cut = box::golden_max_above(
          [&](double x, double floor, bool ties_lose) {
            const double v = f(x);
            return (ties_lose ? v <= floor : v < floor) ? floor - 1.0 : v;  // a loser: any lower value
          },
          lo, hi, 20);
      EXPECT_EQ(cut.first, whole.first);
      EXPECT_EQ(cut.second, whole.second);
    }
}

TEST(BoxCut, AWorstThatLosesReallyLosesAndOneThatDoesNotIsTheWholeSearchs) {
  UncertainBox b = crane_box(0.4, {0.0, 0.02});
  const Shaper zvd = designed_shaper(ShaperType::zvd, Mode(pendulum_wn(6.0)));
  int lost = 0, kept = 0;
  for (const BoxSearch search : {BoxSearch::coarse, BoxSearch::fine})
    for (const double d_m : {0.0, 0.06, 0.085}) {
      const BoxWorst whole = worst_over_box(zvd, d_m, b, search);
      for (const double f : {0.5, 0.9, 0.999, 1.0, 1.001, 2.0})
        for (const bool ties_lose : {false, true}) {
          const box::Cut cut{whole.value * f, ties_lose};
          std::size_t first = 3;
          const box::Bounded r = box::worst_unless(zvd, d_m, b, search, 1, cut, &first);
          EXPECT_EQ(r.lost, cut.loses(whole.value)) << f << " " << ties_lose;  // every sample is checked
          if (r.lost) {
            ++lost;
            EXPECT_TRUE(cut.loses(r.worst.value));
            EXPECT_TRUE(cut.loses(whole.value));
            EXPECT_LE(r.worst.value, whole.value);
          } else {
            ++kept;
            EXPECT_EQ(r.worst.value, whole.value);
            EXPECT_EQ(r.worst.at.wn, whole.at.wn);
            EXPECT_EQ(r.worst.at.zeta, whole.at.zeta);
            EXPECT_EQ(r.worst.at.d, whole.at.d);
            // A coarse search, wanted for its value, leaves unrefined a width that cannot pass the
            // largest so far: its sway is the grid's there.
            if (search == BoxSearch::coarse) EXPECT_LE(r.worst.sway, whole.sway);
            else EXPECT_EQ(r.worst.sway, whole.sway);
          }
        }
    }
  EXPECT_EQ(lost, 2 * 3 * 7);  // f < 1, and f = 1 when ties lose
  EXPECT_EQ(kept, 2 * 3 * 5);
}

TEST(BoxCut, TheDmSearchIsTheScanAndGoldenSectionOfWholeWorsts) {
  // choose_inverse against the plain search it replaces: 13 widths (kInverseScan + 1), golden section around the best,
  // every point's coarse worst evaluated whole.
  UncertainBox b = crane_box();
  b.zeta = {0.0, 0.02};
  for (const bool rate : {true, false}) {
    b.drive.rate_limit = rate ? std::optional<double>(0.4) : std::nullopt;
    for (const ShaperType type : {ShaperType::zvd, ShaperType::ei, ShaperType::um_zvd}) {
      const Shaper s = designed_shaper(type, Mode(pendulum_wn(6.0)));
      const double top = 1.5 * b.deadzone.hi;
      const auto worst = [&](double d_m) { return worst_over_box(s, d_m, b, BoxSearch::coarse).value; };
      std::vector<double> v(13);
      int best = 0;
      for (int i = 0; i <= 12; ++i)
        if ((v[i] = worst(top * i / 12)) < v[best]) best = i;
      const auto [x, neg] = box::golden_max([&](double d) { return -worst(d); }, top * std::max(0, best - 1) / 12,
                                            top * std::min(12, best + 1) / 12, box::kInverseSteps);
      const double d_m = -neg < v[best] ? x : top * best / 12;
      SCOPED_TRACE(std::string(shaper_type_name(type)) + (rate ? " rate-limited" : " static"));
      const box::InverseChoice c = box::choose_inverse(s, b, BoxSearch::fine);
      EXPECT_EQ(c.d_m, d_m);
      EXPECT_FALSE(c.worst.lost);
      EXPECT_EQ(c.worst.worst.value, worst_over_box(s, d_m, b, BoxSearch::fine).value);
      EXPECT_EQ(box::choose_inverse(s, b, BoxSearch::coarse).worst.worst.value, worst(d_m));
      // The width alone (what the design keeps for a shaper it meets again): the same d_m, its coarse
      // worst whole, and any search's worst with it the same as choose_inverse's.
      const box::InverseWidth w = box::inverse_width(s, b);
      EXPECT_EQ(w.d_m, d_m);
      ASSERT_TRUE(w.coarse.has_value());
      EXPECT_EQ(w.coarse->value, worst(d_m));
      EXPECT_EQ(box::with_inverse(s, b, w, BoxSearch::fine).worst.worst.value, c.worst.worst.value);
    }
  }
}

TEST(BoxCut, TheDriveSeesTheWidthsOnlyThroughTheirDifference) {
  // Inverse then dead-zone is a dead-zone of width c = d - d_m (an inverse one of width -c when
  // c < 0), per side for an asymmetric one, and every later block (saturation, rate limit,
  // backlash) sees only its output: the worst at (d, d_m) is the worst at (c, 0), or at (0, -c), to
  // rounding (what a cache of the d_m scan's worsts by c would rest on; docs/performance.md).
  const Shaper zvd = designed_shaper(ShaperType::zvd, Mode(pendulum_wn(6.0)));
  const auto known = [](double d) { return Interval{d, d}; };
  const auto near = [](const BoxWorst& a, const BoxWorst& b) {
    EXPECT_NEAR(a.value, b.value, 1e-12 * b.value);
    EXPECT_NEAR(a.sway, b.sway, 1e-12 * b.sway);
  };
  for (const int drive : {0, 1, 2, 3}) {
    UncertainBox b = crane_box();
    b.zeta = {0.0, 0.02};
    if (drive == 1) b.drive.rate_limit = 0.4;
    if (drive == 2) b.drive.saturation = 0.45, b.drive.backlash = 0.01;
    if (drive == 3) b.drive.rate_limit = 0.4, b.drive.saturation = 0.45, b.drive.backlash = 0.01;
    SCOPED_TRACE(drive);
    for (const auto& [d, d_m] : {std::pair{0.1, 0.0375}, std::pair{0.05, 0.0875}, std::pair{0.075, 0.0125}}) {
      UncertainBox at = b, as_c = b;
      at.deadzone = known(d);
      as_c.deadzone = known(std::max(0.0, d - d_m));
      const double inverse = std::max(0.0, d_m - d);
      near(worst_over_box(zvd, d_m, at, BoxSearch::fine), worst_over_box(zvd, inverse, as_c, BoxSearch::fine));
      if (d < d_m) continue;
      // Asymmetric, both sides wider than d_m, under a two-signed move.
      at.command = as_c.command = point_to_point_command(PointToPoint{2.0, 0.5, 0.4});
      at.deadzone_negative = known(d + 0.02);
      as_c.deadzone_negative = known(d + 0.02 - d_m);
      near(worst_over_box(zvd, d_m, at, BoxSearch::fine), worst_over_box(zvd, 0.0, as_c, BoxSearch::fine));
    }
  }
}

TEST(BoxCut, OnOneThreadOnlyTheWidthsThatCanMatterAreRefinedAndNothingMoves) {
  // On one thread a worst refines a width only where it can pass the largest value or sway so far,
  // or matter to the golden section in the width; on two every width is refined.
  // Value, place, sway and bound are the same bit for bit: random boxes of every family (static
  // drives, with a peak at each staircase level, and rate-limited ones, d_m 0 or inside the range).
  std::mt19937 rng(20261225);
  for (int trial = 0; trial < 16; ++trial) {
    const auto [b, s] = random_case(rng, trial);
    const double d_m = trial % 2 ? 0.0 : b.deadzone.lo + 0.7 * (b.deadzone.hi - b.deadzone.lo);
    SCOPED_TRACE(std::string(shaper_type_name(s.type())) + " trial " + std::to_string(trial));
    for (const BoxSearch search : {BoxSearch::coarse, BoxSearch::fine, BoxSearch::certified}) {
      const BoxWorst one = worst_over_box(s, d_m, b, search, 1), two = worst_over_box(s, d_m, b, search, 2);
      EXPECT_EQ(one.value, two.value);
      EXPECT_EQ(one.at.wn, two.at.wn);
      EXPECT_EQ(one.at.zeta, two.at.zeta);
      EXPECT_EQ(one.at.d, two.at.d);
      EXPECT_EQ(one.sway, two.sway);
      EXPECT_EQ(one.bound, two.bound);
    }
  }
}

// No family meets vtol within max_duration: the design is the lowest worst of those within it
// (it was si's 13.6 s, the lowest worst of all, past a 2 s limit; break-it review).
TEST(BoxDesign, WithNoneFeasibleTheChosenIsTheLowestWorstWithinMaxDuration) {
  BoxOptions o;
  o.vtol = 0.01, o.max_duration = 2.0;
  o.families = {ShaperType::si, ShaperType::zv, ShaperType::zvd, ShaperType::um_zv, ShaperType::um_ei};
  const BoxDesign d = design_for_box(hz_box(0.2, 0.3), o);
  ASSERT_FALSE(d.feasible);
  const auto worst = [](const BoxCandidate& c) { return std::max(c.linear.value, c.residual.value); };
  const BoxCandidate& chosen = d.candidates[d.chosen];
  EXPECT_LE(chosen.shaper.duration(), 2.0);
  bool longer_and_lower = false;
  for (const BoxCandidate& c : d.candidates) {
    if (c.shaper.duration() <= 2.0) EXPECT_LE(worst(chosen), worst(c)) << shaper_type_name(c.type);
    else longer_and_lower = longer_and_lower || worst(c) < worst(chosen);
  }
  EXPECT_TRUE(longer_and_lower);  // what the limit ruled out: the lowest worst of all is longer
}
