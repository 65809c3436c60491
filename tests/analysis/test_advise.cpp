// advise_inverse_deadzone (Sec. 4.1 as a minimax) against three independent computations:
// predict()'s exact R-value of the chain, the paper's closed form for ZV (eqs. 26/28) with the
// minimax derived from it by hand, and a brute-force grid over (d_m, d) of the exact chain.
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/advise.hpp"
#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/predict.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/status.hpp"
#include "support.hpp"

using namespace posicast;
namespace cf = posicast::closed_form;
constexpr double pi = std::numbers::pi;

namespace {
// The exact chain of predict() without the simulation: step H -> shaper -> inverse d_m -> dead-zone d.
double chain_R(const Shaper& s, const Mode& m, double H, double d_m, double d) {
  Drive drive;
  drive.inverse = d_m;
  drive.deadzone = d;
  return r_value(exact_output(drive_chain(drive), shape(PiecewiseLinear::step(H), s)), m).magnitude();
}

// ZV's g(D) of eq. (28), as the closed form gives it, with D = d_m - d.
double zv_closed(double H, double d_m, double d, double zeta) {
  if (d_m == d) return 0.0;
  return cf::zv_step_inverse_deadzone_abs(H, d_m - d, zeta);
}

// A custom shaper with a negative impulse whose staircase overshoots (1.5, 0.3, 1.0 of H):
// its |R| jumps when the last level is swallowed (zeta > 0).
Shaper overshooting(const Mode& m) {
  const double T = m.damped_period();
  return Shaper({{0.0, 1.5}, {0.3 * T, -1.2}, {0.7 * T, 0.7}});
}

std::vector<Shaper> shapers(const Mode& m) {
  return {zv_shaper(m),
          designed_shaper(ShaperType::zvd, m),
          designed_shaper(ShaperType::zvdd, m),
          designed_shaper(ShaperType::mzv, m),
          Shaper(),
          overshooting(m),
          zv_shaper(Mode(1.15 * m.wn(), m.zeta()))};
}
}  // namespace

TEST(Advise, TheEvaluationIsPredictsExactRValue) {
  int n = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Mode m = test::random_mode(0.4);
    const double H = test::uniform(0.2, 5.0) * (trial % 2 ? 1 : -1);
    const std::vector<Shaper> all = shapers(m);
    for (const Shaper& s : all) {
      double level = 0.0;
      std::vector<double> levels;
      for (const Impulse& p : s.impulses()) levels.push_back(std::abs(level += H * p.a));
      for (int k = 0; k < 4; ++k) {
        const double d_m = k == 0 ? 0.0 : test::uniform(0.0, 2.0 * std::abs(H));
        // random d, and d exactly at a breakpoint d_m + |s_k| (where a level is just swallowed)
        const double d = k == 3 ? d_m + levels[static_cast<std::size_t>(trial) % levels.size()]
                                : test::uniform(0.0, 2.0 * std::abs(H));
        const double mine = step_deadzone_vibration(s, m, H, d_m, d);
        if (k < 3) {
          EXPECT_NEAR(mine, chain_R(s, m, H, d_m, d), 1e-13 * std::abs(H)) << trial << " " << d_m << " " << d;
        } else {  // at a breakpoint |R| may jump (the overshooting shaper): either side, a few ulps away
          double err = INFINITY;
          for (double e : {d, std::nextafter(std::nextafter(d, 0.0), 0.0), std::nextafter(std::nextafter(d, 1e9), 1e9)})
            err = std::min(err, std::abs(mine - chain_R(s, m, H, d_m, e)));
          EXPECT_LT(err, 1e-13 * std::abs(H)) << trial << " " << d_m << " " << d;
        }
        if (trial < 10 && &s == &all[0]) {  // and predict() itself (ZV for m), once in a while
          Move mv{m, ShaperSpec{ShaperType::zv}, PiecewiseLinear::step(H), Drive{}};
          mv.drive.inverse = d_m;
          mv.drive.deadzone = d;
          EXPECT_NEAR(mine, predict(mv).r.magnitude(), 1e-13 * std::abs(H));
        }
        ++n;
      }
    }
  }
  EXPECT_EQ(n, 60 * 7 * 4);
}

TEST(Advise, WorstOverDForZvIsTheClosedForm) {
  for (int trial = 0; trial < 300; ++trial) {
    const double zeta = test::uniform(0.0, 0.5);
    const Mode m(test::uniform(0.5, 10.0), zeta);
    const double H = test::uniform(0.5, 3.0);
    const double lo = test::uniform(0.0, 1.2) * H, hi = lo + test::uniform(0.0, 1.0) * H;
    const double d_m = trial % 5 == 0 ? 0.0 : test::uniform(0.0, 1.5) * H;
    const double q = std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta));
    const double A1 = 1.0 / (1.0 + q);
    // eq. (28) is piecewise linear in d with kinks at d = d_m (D = 0), d_m + A1 H and d_m + H: its
    // maximum over [lo, hi] is at an end or a kink.
    double expect = 0.0;
    for (double d : {lo, hi, d_m, d_m + A1 * H, d_m + H})
      if (d >= lo && d <= hi) expect = std::max(expect, zv_closed(H, d_m, d, zeta));
    const WorstCase w = worst_case_over_deadzone(zv_shaper(m), m, H, d_m, lo, hi);
    EXPECT_NEAR(w.value, expect, 1e-13 * H) << trial;
    EXPECT_NEAR(zv_closed(H, d_m, w.d, zeta), w.value, 1e-13 * H);  // it occurs where it says
    EXPECT_GE(w.d, lo);
    EXPECT_LE(w.d, hi);
    // and a dense grid of the closed form never exceeds it
    for (int i = 0; i <= 200; ++i) EXPECT_LE(zv_closed(H, d_m, lo + (hi - lo) * i / 200.0, zeta), w.value + 1e-13 * H);
  }
}

// The minimax for ZV by hand from eqs. (12)/(28): g(c), c = d - d_m, is kappa |c| for c <= A1 H
// (kappa = e^{-pi zeta / sqrt(1 - zeta^2)}), H - c on [A1 H, H], 0 beyond: a peak A2 H at A1 H.
// A window of width W = hi - lo left of the peak is best centred on c = 0 (d_m = (lo + hi)/2),
// worst kappa W / 2, possible when W / 2 <= A1 H; to the right of the peak the best is d_m = 0
// (worst U, no mitigation); covering the peak costs A2 H >= U. So M = min(kappa W/2, U).
TEST(Advise, ZvMinimaxIsTheMidpointOfTheRangeOrNoInverse) {
  int mitigated = 0, not_mitigated = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double zeta = trial % 4 == 0 ? 0.0 : test::uniform(0.0, 0.5);
    const Mode m(test::uniform(0.5, 10.0), zeta);
    const double H = test::uniform(0.5, 3.0);
    const double lo = test::uniform(0.0, 1.2) * H, hi = lo + test::uniform(0.0, 1.2) * H;
    const double kappa = std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta));
    const double A1 = 1.0 / (1.0 + kappa);
    const double W = hi - lo;
    double U = 0.0;  // the worst of eq. (12) over [lo, hi]
    for (double d : {lo, hi, A1 * H})
      if (d >= lo && d <= hi) U = std::max(U, cf::zv_step_deadzone(H, d, zeta));
    const bool centre = W / 2 <= A1 * H && kappa * W / 2 < U;
    const DeadzoneAdvice a = advise_inverse_deadzone(m, ShaperType::zv, H, lo, hi);
    const double S = std::max(H, hi);
    EXPECT_NEAR(a.unmitigated.value, U, 1e-13 * S) << trial;
    EXPECT_NEAR(a.mitigated.value, centre ? kappa * W / 2 : U, 2e-13 * S) << trial;
    EXPECT_EQ(a.mitigate, centre) << trial << " lo " << lo / H << " hi " << hi / H;
    if (centre) {
      EXPECT_NEAR(a.d_m, (lo + hi) / 2, 1e-12 * S) << trial;
      ++mitigated;
    } else {
      EXPECT_EQ(a.d_m, 0.0) << trial;
      ++not_mitigated;
    }
  }
  EXPECT_GT(mitigated, 100);
  EXPECT_GT(not_mitigated, 50);
}

// The paper's guidance (Sec. 4.1, Fig. 14): for d/H near 0 mitigate even with gross uncertainty;
// for d/H near 1 an uncertain inverse can do worse than none.
TEST(Advise, ThePapersGuidance) {
  const Mode m = Mode::from_hz(0.25);
  const DeadzoneAdvice small = advise_inverse_deadzone(m, ShaperType::zv, 1.0, 0.0, 0.2);  // d 0.1 H +- 100%
  EXPECT_TRUE(small.mitigate);
  EXPECT_NEAR(small.d_m, 0.1, 1e-13);
  EXPECT_NEAR(small.mitigated.value, 0.1, 1e-13);
  EXPECT_NEAR(small.unmitigated.value, 0.2, 1e-13);
  EXPECT_NEAR(small.unmitigated.d, 0.2, 1e-15);
  // d in [0.7 H, 1.5 H]: no inverse leaves 0.3 H (at d = 0.7 H), the best inverse 0.4 H.
  const DeadzoneAdvice near_one = advise_inverse_deadzone(m, ShaperType::zv, 1.0, 0.7, 1.5);
  EXPECT_FALSE(near_one.mitigate);
  EXPECT_EQ(near_one.d_m, 0.0);
  EXPECT_NEAR(near_one.unmitigated.value, 0.3, 1e-13);
  EXPECT_NEAR(near_one.unmitigated.d, 0.7, 1e-15);
  // A known width (lo = hi): d_m = d removes the vibration (Sec. 4: the blocks cancel).
  const DeadzoneAdvice known = advise_inverse_deadzone(m, ShaperType::zvd, 2.0, 0.3, 0.3);
  EXPECT_TRUE(known.mitigate);
  EXPECT_NEAR(known.d_m, 0.3, 1e-12);
  EXPECT_LT(known.mitigated.value, 1e-12);
}

// Brute force: a grid of (d_m, d) through the exact chain. The grid's minimax is within
// L (delta_dm + delta_d) / 2 of the true one, L = 2 sum |a_k| bounding the slope of |R| in d and
// d_m; and the exact worst case at the grid's best d_m is no better than the advice.
TEST(Advise, AgainstABruteForceGridOfTheExactChain) {
  const int N = 120;
  double worst_gap = 0.0;  // |advice - grid| / the grid's bound, recorded
  for (int trial = 0; trial < 12; ++trial) {
    const Mode m(test::uniform(0.5, 5.0), test::uniform(0.0, 0.3));
    const std::vector<Shaper> all = shapers(m);
    const Shaper& s = all[1 + static_cast<std::size_t>(trial) % 6];  // zvd zvdd mzv none overshooting off-design zv
    const double H = 1.0;
    const double lo = test::uniform(0.0, 0.8), hi = lo + test::uniform(0.05, 0.6);
    const double dm_max = hi + 1.6 * H;
    double L = 0.0;
    for (const Impulse& p : s.impulses()) L += 2.0 * std::abs(p.a);
    const double ddm = dm_max / N, dd = (hi - lo) / N;
    double grid = INFINITY, grid_dm = 0.0;
    for (int i = 0; i <= N; ++i) {
      const double d_m = i * ddm;
      double w = 0.0;
      for (int j = 0; j <= N; ++j) w = std::max(w, chain_R(s, m, H, d_m, lo + j * dd));
      if (w < grid) grid = w, grid_dm = d_m;
    }
    const DeadzoneAdvice a = advise_inverse_deadzone(s, m, H, lo, hi);
    EXPECT_LE(a.d_m, dm_max);
    EXPECT_NEAR(a.mitigated.value, grid, L * (ddm + dd) / 2) << trial;
    worst_gap = std::max(worst_gap, std::abs(a.mitigated.value - grid) / (L * (ddm + dd) / 2));
    EXPECT_GE(worst_case_over_deadzone(s, m, H, grid_dm, lo, hi).value, a.mitigated.value - 1e-13) << trial;
    // the advice's worst case is its own: a dense d grid at d_m never exceeds it, and comes close
    double at = 0.0;
    for (int j = 0; j <= 4 * N; ++j) at = std::max(at, chain_R(s, m, H, a.d_m, lo + j * dd / 4));
    EXPECT_LE(at, a.mitigated.value + 1e-13) << trial;
    EXPECT_GE(at, a.mitigated.value - L * dd / 8) << trial;
    EXPECT_NEAR(chain_R(s, m, H, 0.0, a.unmitigated.d), a.unmitigated.value, 1e-13);
    EXPECT_EQ(a.mitigate, a.mitigated.value < a.unmitigated.value);
  }
  RecordProperty("grid_gap_over_bound", std::to_string(worst_gap));
}

TEST(Advise, IsFast) {
  const Mode m(1.0, 0.05);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 100; ++i) advise_inverse_deadzone(m, ShaperType::zvdd, 1.0, 0.01 * i, 0.01 * i + 0.4);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms / 100, 50.0);
  RecordProperty("zvdd_advice_ms", std::to_string(ms / 100));
}

TEST(Advise, BadArgumentsThrow) {
  const Mode m(1.0);
  EXPECT_THROW(advise_inverse_deadzone(m, ShaperType::zv, 1.0, 0.5, 0.2), Error);
  EXPECT_THROW(advise_inverse_deadzone(m, ShaperType::zv, 0.0, 0.1, 0.2), Error);
  EXPECT_THROW(advise_inverse_deadzone(m, ShaperType::zv, NAN, 0.1, 0.2), Error);
  EXPECT_THROW(advise_inverse_deadzone(m, ShaperType::zv, 1.0, -0.1, 0.2), Error);
  EXPECT_THROW(advise_inverse_deadzone(m, ShaperType::zv, 1.0, 0.1, 2e150), Error);
  EXPECT_THROW(worst_case_over_deadzone(zv_shaper(m), m, 1.0, -1.0, 0.1, 0.2), Error);
  // The argument that failed is named, so a front end can say it its way (--step, step=).
  const auto argument = [&](double H, double lo, double hi) {
    try {
      advise_inverse_deadzone(m, ShaperType::zv, H, lo, hi);
    } catch (const ArgumentError& e) { return e.argument() + "|" + e.rest(); }
    return std::string("none");
  };
  EXPECT_EQ(argument(0.0, 0.1, 0.2), "step| must be a finite nonzero height, got 0");
  EXPECT_EQ(argument(1.0, 0.5, 0.2), "deadzone_range| must be LO:HI with 0 <= LO <= HI <= 1e150, got 0.5:0.2");
  EXPECT_EQ(argument(1.0, -0.1, 0.2), "deadzone_range| must be LO:HI with 0 <= LO <= HI <= 1e150, got -0.1:0.2");
}
