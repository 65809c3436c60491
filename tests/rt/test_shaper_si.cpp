// SI shapers (rt/shaper_families.hpp): V <= vtol on the band by an independent formula,
// optimality evidence against ZV and ZVD, monotonicity in the band, statuses.
// tests/rt/si_crosscheck.py compares the durations of SiShaper.CrossCheckCases with an
// independent LP (scipy's HiGHS).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "../../src/rt/simplex.hpp"  // the LP only: the reference LP below is formulated here
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/shaper_families.hpp"

using namespace posicast;
constexpr double pi = std::numbers::pi;

namespace {

// V(w) = |sum a_i e^{-zeta w (t_n - t_i)} e^{i w sqrt(1 - zeta^2) t_i}| / sum a_i, in long
// double and written out with cos and sin (not residual_vibration).
long double vib(const Shaper& s, double w, double zeta) {
  const long double wd = w * std::sqrt(1.0L - static_cast<long double>(zeta) * zeta);
  const long double tn = s.impulses().back().t;
  long double re = 0, im = 0, gain = 0;
  for (const auto& p : s.impulses()) {
    const long double m = p.a * std::exp(-static_cast<long double>(zeta) * w * (tn - p.t));
    re += m * std::cos(wd * p.t);
    im += m * std::sin(wd * p.t);
    gain += p.a;
  }
  return std::sqrt(re * re + im * im) / gain;
}

// max V over ratios [lo, hi] of wn: a grid of 4001 points, each local maximum refined by
// ternary search on its two neighbouring intervals.
long double max_vib(const Shaper& s, double wn, double zeta, double lo, double hi) {
  constexpr int N = 4001;
  std::vector<long double> v(N);
  auto ratio = [&](int k) { return lo + (hi - lo) * k / (N - 1.0); };
  for (int k = 0; k < N; ++k) v[k] = vib(s, ratio(k) * wn, zeta);
  long double best = std::max(v[0], v[N - 1]);
  for (int k = 1; k + 1 < N; ++k) {
    if (!(v[k] >= v[k - 1] && v[k] >= v[k + 1])) continue;
    double a = ratio(k - 1), b = ratio(k + 1);
    for (int it = 0; it < 100; ++it) {
      const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
      if (vib(s, m1 * wn, zeta) < vib(s, m2 * wn, zeta)) a = m1;
      else b = m2;
    }
    best = std::max({best, v[k], vib(s, 0.5 * (a + b) * wn, zeta)});
  }
  return best;
}

struct Case {
  double wn, zeta, vtol, lo, hi;
};

// Checks the contract of one design and returns it.
Shaper check(const Case& c, bool equiripple = true) {
  const Mode m(c.wn, c.zeta);
  const Expected<Shaper> e = design_si(m, c.vtol, c.lo, c.hi);
  EXPECT_TRUE(e.ok()) << "zeta " << c.zeta << " vtol " << c.vtol << " band " << c.lo << ":" << c.hi << ": "
                      << message(e.status());
  if (!e.ok()) return Shaper();
  const Shaper& s = *e;
  EXPECT_EQ(s.type(), ShaperType::si);
  EXPECT_NEAR(s.gain(), 1.0, 1e-12);
  EXPECT_EQ(s.impulses().front().t, 0.0);
  for (std::size_t i = 0; i < s.impulses().size(); ++i) {
    EXPECT_GT(s.impulses()[i].a, 0.0);
    if (i > 0) { EXPECT_GT(s.impulses()[i].t, s.impulses()[i - 1].t); }
  }
  const long double vmax = max_vib(s, c.wn, c.zeta, c.lo, c.hi);
  EXPECT_LE(vmax, c.vtol * (1.0 + 1e-6)) << "band " << c.lo << ":" << c.hi << " zeta " << c.zeta;
  // Equiripple: V reaches vtol (a shorter shaper would exist otherwise).
  if (equiripple) { EXPECT_GE(vmax, c.vtol * (1.0 - 1e-6)); }
  return s;
}

}  // namespace

TEST(SiShaper, StaysWithinVtolOverTheBand) {
  const Case cases[] = {
      {1.0, 0.0, 0.05, 0.7, 1.3}, {2.5, 0.1, 0.05, 0.7, 1.3},   {1.0, 0.0, 0.02, 0.5, 1.5},
      {0.7, 0.3, 0.01, 0.8, 1.2}, {4.0, 0.05, 0.1, 0.6, 1.1},   {1.0, 0.2, 0.05, 1.0, 2.0},
      {1.0, 0.0, 0.9, 0.5, 1.5},  {10.0, 0.0, 0.001, 0.9, 1.1}, {3.0, 0.15, 0.03, 0.75, 1.4},
      {1.0, 0.0, 0.05, 0.5, 2.0}, {1.0, 0.0, 0.05, 0.6, 1.6},
  };
  for (const Case& c : cases) check(c);
}

TEST(SiShaper, AVtolBelow1e10HasNoSolutionAtOnce) {
  // vtol = 1.4e-240 on a band of width 1e-4 just below 1 (fuzz_design's input) searched for
  // minutes and gigabytes; below 1e-10 it is refused at once. 1e-10 itself is still designed.
  const Mode m(0x1.92aea7a796dbep+5, 0.0);
  EXPECT_EQ(design_si(m, 0x1.ae70012100e1ap-798, 0x1.fff2e48e8a71ep-1, 0x1.fffffffffffffp-1).status(),
            Status::no_solution);
  EXPECT_EQ(design_si(m, 9.9e-11, 0.999, 1.001).status(), Status::no_solution);
  const Expected<Shaper> s = design_si(Mode(1.0, 0.0), 1e-10, 0.999, 1.001);
  ASSERT_TRUE(s.ok());
  for (const double r : {0.999, 1.0, 1.001}) EXPECT_LE(residual_vibration(*s, Mode(r, 0.0)), 1e-10 * (1 + 1e-9));
}

TEST(SiShaper, DesignShaperDispatchesToIt) {
  const Mode m(2.0, 0.05);
  ShaperDesign d;
  d.vtol = 0.05;
  d.band_low = 0.75;
  d.band_high = 1.3;
  const Shaper a = designed_shaper(ShaperType::si, m, d);
  const Shaper b = *design_si(m, 0.05, 0.75, 1.3);
  ASSERT_EQ(a.impulses().size(), b.impulses().size());
  for (std::size_t i = 0; i < a.impulses().size(); ++i) {
    EXPECT_EQ(a.impulses()[i].t, b.impulses()[i].t);
    EXPECT_EQ(a.impulses()[i].a, b.impulses()[i].a);
  }
  EXPECT_EQ(parse_shaper_type("si"), ShaperType::si);
}

TEST(SiShaper, NarrowBandIsZvLike) {
  // A band of +-1% about the mode: ZV keeps V <= 0.05 there, so SI is a two-impulse shaper no
  // longer than ZV's pi/wd, and (the band being narrow) within 6% of it (the slack ZV leaves at
  // zeta = 0.3 buys the most: 4.7% shorter).
  for (double zeta : {0.0, 0.1, 0.3}) {
    const Mode m(2.0, zeta);
    const Shaper zv = zv_shaper(m);
    ASSERT_LE(max_vib(zv, 2.0, zeta, 0.99, 1.01), 0.05L);
    const Shaper si = check({2.0, zeta, 0.05, 0.99, 1.01});
    EXPECT_EQ(si.impulses().size(), 2u);
    EXPECT_LE(si.duration(), zv.duration() * (1.0 + 1e-6));
    EXPECT_GT(si.duration(), 0.94 * pi / m.wd());
  }
}

TEST(SiShaper, NoLongerThanZvdOnZvdsOwnBand) {
  // At zeta = 0, ZVD (1/4, 1/2, 1/4 at 0, T/2, T = 2 pi/wn) has V = cos^2(pi r/2): V <= vtol for
  // r in [2 acos(sqrt vtol)/pi, 2 - 2 acos(sqrt vtol)/pi].
  for (double vtol : {0.02, 0.05, 0.1}) {
    const double lo = 2.0 * std::acos(std::sqrt(vtol)) / pi, hi = 2.0 - lo;
    const double wn = 3.0;
    const Shaper zvd({{0.0, 0.25}, {pi / wn, 0.5}, {2.0 * pi / wn, 0.25}});
    ASSERT_LE(max_vib(zvd, wn, 0.0, lo, hi), vtol * (1.0 + 1e-12));
    const Shaper si = check({wn, 0.0, vtol, lo, hi});
    EXPECT_LE(si.duration(), zvd.duration() * (1.0 + 1e-6)) << "vtol " << vtol;
  }
}

TEST(SiShaper, DurationGrowsWithTheBand) {
  // Non-decreasing: a wider band's shaper covers the narrower one. It can stay equal: at zeta = 0
  // the shortest shaper for 0.9:1.2 keeps V <= 0.05 up to 1.3 (scipy's LP agrees: 5.5895 for both).
  for (double zeta : {0.0, 0.1}) {
    double last = 0.0;
    for (double half : {0.01, 0.05, 0.1, 0.15, 0.25, 0.3, 0.4}) {
      const Shaper s = check({1.0, zeta, 0.05, 1.0 - half, 1.0 + half});
      EXPECT_GT(s.duration(), last) << "half width " << half;
      last = s.duration();
    }
    last = 0.0;
    for (double hi : {1.1, 1.2, 1.3, 1.5}) {  // widening one edge only
      const Shaper s = check({1.0, zeta, 0.05, 0.9, hi});
      // Equal durations agree to the search's 1e-7 on T (measured 3e-9 and 5e-9 apart).
      EXPECT_GE(s.duration(), last * (1.0 - 1e-7)) << "high edge " << hi;
      last = s.duration();
    }
  }
}

// Bands where the polish's active-set loop used not to certify a solution: certified now (by
// the polish or by the certified grid-LP fallback, which is not equiripple: V stays a little
// below vtol).
TEST(SiShaper, FormerPolishFailures) {
  const Case cases[] = {{1.0, 0.0, 0.05, 0.8, 1.2},
                        {1.0, 0.05, 0.05, 0.8, 1.25},
                        {1.0, 0.1, 0.05, 0.4, 1.6},
                        {1.0, 0.3, 0.05, 0.2, 4.0},
                        {1.0, 0.0, 0.05, 0.3, 3.0}};
  for (const Case& c : cases) check(c, false);
}

// The reference grid LP: amplitudes >= 0, sum 1, on M + 1 times j T / M (M = 30 per half period
// of the band's highest frequency), minimizing max over F ratios and K = 16 directions of
// Re(z(r) e^{-i theta}), z with the last impulse at T: the matrix game max sum x s.t.
// (C + 2) x <= 1, value 1/sum x - 2, solved by exchange over the full row set.
constexpr int ref_K = 16;
struct RefLp {
  double v;      // the LP's value
  double delta;  // the time grid step
};
RefLp reference_lp(double T, double zeta, double lo, double hi) {
  const double q = std::sqrt(1.0 - zeta * zeta);
  const int M = std::max(48, static_cast<int>(std::ceil(30.0 * T * q * hi / pi)));
  const int F = static_cast<int>(std::ceil(12.0 * T * q * (hi - lo) / pi)) + 32;
  const std::size_t n = static_cast<std::size_t>(M) + 1, rows = static_cast<std::size_t>(F) * ref_K;
  std::vector<double> C(rows * n);
  for (int k = 0; k < F; ++k) {
    const double r = lo + (hi - lo) * k / (F - 1.0);
    for (int l = 0; l < ref_K; ++l)
      for (int j = 0; j <= M; ++j) {
        const double t = T * j / M;
        C[(static_cast<std::size_t>(k) * ref_K + l) * n + j] =
            2.0 + std::exp(zeta * r * (t - T)) * std::cos(r * q * t - 2.0 * pi * l / ref_K);
      }
  }
  detail::GrowingLp lp(std::vector<double>(n, 1.0));
  std::vector<bool> in(rows, false);
  for (std::size_t i = 0; i < rows; i += 4) {
    lp.add_row(&C[i * n], 1.0);
    in[i] = true;
  }
  for (int round = 0; round < 200; ++round) {
    EXPECT_TRUE(lp.solve());
    const std::vector<double>& x = lp.x();
    int added = 0;
    for (std::size_t i = 0; i < rows; ++i) {
      if (in[i]) continue;
      double v = 0.0;
      for (std::size_t j = 0; j < n; ++j) v += C[i * n + j] * x[j];
      if (v > 1.0 + 1e-10) {
        lp.add_row(&C[i * n], 1.0);
        in[i] = true;
        ++added;
      }
    }
    if (added == 0) break;
  }
  return {1.0 / lp.value() - 2.0, T / M};
}

// Optimality evidence against the reference LP, D the design's duration (in 1/wn):
//  - no longer than 1.02x the LP's optimum: the conservative LP (|z| <= v / cos(pi/K) on the
//    ratios) cannot reach vtol at D / 1.02;
//  - no shorter than the LP's optimum minus its grid error: the design split onto the grid
//    (each impulse shared by its two neighbouring grid times, the mean kept) moves z by at most
//    hi^2 delta^2 / 8, so the relaxed LP (Re(z e^{-i theta}) <= vtol + that) is feasible at D.
void check_optimality(const Case& c, const Shaper& s) {
  const double D = s.duration() * c.wn;
  const RefLp up = reference_lp(D / 1.02, c.zeta, c.lo, c.hi);
  EXPECT_GT(up.v, c.vtol * std::cos(pi / ref_K)) << "band " << c.lo << ":" << c.hi << " zeta " << c.zeta << " vtol "
                                                 << c.vtol << ": longer than 1.02x the grid LP";
  const RefLp low = reference_lp(D, c.zeta, c.lo, c.hi);
  EXPECT_LE(low.v, c.vtol + c.hi * c.hi * low.delta * low.delta / 8.0)
      << "band " << c.lo << ":" << c.hi << " zeta " << c.zeta << " vtol " << c.vtol
      << ": shorter than the grid LP allows";
}

// Every band of a grid gives a certified shaper (V <= vtol by the independent long-double
// formula), positive, of gain 1; at vtol 0.05 also the optimality evidence.
TEST(SiShaper, SweepOfBandsIsCertified) {
  for (double zeta : {0.0, 0.1, 0.3})
    for (double vtol : {0.02, 0.05, 0.1})
      for (double lo : {0.5, 0.7, 0.8, 0.9, 0.95})
        for (double hi : {1.05, 1.1, 1.2, 1.3, 1.5, 2.0}) {
          const Case c{1.0, zeta, vtol, lo, hi};
          const Shaper s = check(c, false);
          if (vtol == 0.05 && s.type() == ShaperType::si) check_optimality(c, s);
        }
}

// Issue 25: bands up to max_band_ratio (20:1) are designed at vtol 0.05 (past 17:1 they were refused
// by a duration limit of 40 half periods of the highest frequency). The reviewer's band at zeta 0,
// and 20:1 undamped and damped: V <= vtol by the independent formula, equiripple; at zeta 0.1 the
// duration within 0.05 % of the independent LP's (tests/rt/si_crosscheck.py's shortest() at 100
// times per period, 975 s: 24.402007934; the design was 8.7e-8 longer).
TEST(SiShaper, DesignsBandsUpToTwentyToOne) {
  check({1.0, 0.0, 0.05, 0.2425, 4.1231});
  check({1.0, 0.0, 0.05, 0.25, 5.0});
  const Shaper damped = check({1.0, 0.1, 0.05, 0.25, 5.0});
  EXPECT_NEAR(damped.duration(), 24.402007934, 5e-4 * 24.402007934);
}

TEST(SiShaper, ScalesWithTheNaturalFrequency) {
  const Shaper a = check({1.0, 0.1, 0.05, 0.75, 1.3});
  const Shaper b = check({8.0, 0.1, 0.05, 0.75, 1.3});
  ASSERT_EQ(a.impulses().size(), b.impulses().size());
  for (std::size_t i = 0; i < a.impulses().size(); ++i) {
    EXPECT_NEAR(b.impulses()[i].t * 8.0, a.impulses()[i].t, 1e-9 * a.duration());
    EXPECT_NEAR(b.impulses()[i].a, a.impulses()[i].a, 1e-9);
  }
}

TEST(SiShaper, CrossCheckCases) {
  // Printed for tests/rt/si_crosscheck.py: zeta vtol lo hi and the duration in units of 1/wn.
  const Case cases[] = {{1.0, 0.0, 0.05, 0.7, 1.3}, {1.0, 0.1, 0.05, 0.7, 1.3}, {1.0, 0.0, 0.02, 0.5, 1.5}};
  for (const Case& c : cases) {
    const Shaper s = check(c);
    std::printf("SI_CROSSCHECK %.17g %.17g %.17g %.17g %.17g\n", c.zeta, c.vtol, c.lo, c.hi, s.duration());
  }
}

// The LP optimum, independently: scipy's linprog (HiGHS) on a grid of 200 times per period of the
// band's highest damped frequency, constraints |z_T(r)| <= vtol exchanged on the continuous band
// (tangent cuts at golden-section maxima), the shortest T by regula falsi to 1e-8, the LP's train
// verified over 200001 ratios (tests/rt/si_crosscheck.py PATH/TO/test_shaper_si --table, which
// prints these lines; 2026-12-24). Durations in 1/wn. The grid makes them upper bounds of the
// continuous optimum, by O(grid^2): 400 times per period gave 8e-6 and 1e-5 shorter on two of
// them; the design is within 1.3e-5 of every one (docs/performance.md, "SI design").
struct LpOptimum {
  double lo, hi, vtol, zeta, T;
};
constexpr LpOptimum kLpOptima[] = {
    {0.8, 1.2, 0.05, 0.0, 6.295613628},   {0.8, 1.2, 0.05, 0.05, 6.178465834},  {0.8, 1.2, 0.01, 0.0, 9.240676288},
    {0.8, 1.2, 0.01, 0.05, 9.068794508},  {0.7, 1.3, 0.05, 0.0, 8.586435330},   {0.7, 1.3, 0.05, 0.05, 8.279029440},
    {0.7, 1.3, 0.01, 0.0, 12.011432692},  {0.7, 1.3, 0.01, 0.05, 11.621379118}, {0.5, 1.5, 0.05, 0.0, 13.343487326},
    {0.5, 1.5, 0.05, 0.05, 12.403184445}, {0.5, 1.5, 0.01, 0.0, 18.897965356},  {0.5, 1.5, 0.01, 0.05, 17.937975704},
    {1.0, 3.0, 0.05, 0.0, 6.671743682},   {1.0, 3.0, 0.05, 0.05, 6.201592222},  {1.0, 3.0, 0.01, 0.0, 9.448982674},
    {1.0, 3.0, 0.01, 0.05, 8.968987852},
};

// Issue 25 item 3: the design within 0.05% of the LP optimum (either side: longer is the gap the
// issue measured, 0.32% on 0.8:1.2 at zeta 0 before; shorter than the grid's error allows would be
// a V the check misses), V <= vtol by the independent formula.
TEST(SiShaper, ReachesTheLpOptimum) {
  for (const LpOptimum& o : kLpOptima) {
    const Shaper s = check({1.0, o.zeta, o.vtol, o.lo, o.hi});
    EXPECT_NEAR(s.duration(), o.T, 5e-4 * o.T)
        << "band " << o.lo << ":" << o.hi << " vtol " << o.vtol << " zeta " << o.zeta;
    std::printf("SI_CROSSCHECK %.17g %.17g %.17g %.17g %.17g\n", o.zeta, o.vtol, o.lo, o.hi, s.duration());
  }
}

// GrowingLp's pricing in 8 lanes (src/rt/simplex.hpp: first_largest, harris_bound, harris_entering)
// picks what the sequential loops pick, ties (the first index) and short rows included.
TEST(SiShaper, LpPricingLanesMatchTheSequentialLoops) {
  unsigned seed = 12345;
  const auto uniform = [&seed] {
    seed = seed * 1103515245u + 12345u;
    return static_cast<double>((seed >> 8) % 2001) / 1000.0 - 1.0;  // a grid of 2001 values: ties
  };
  for (std::size_t n : {1u, 5u, 8u, 13u, 64u, 141u}) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> row(n), d(n);
      for (std::size_t j = 0; j < n; ++j) {
        row[j] = uniform();
        d[j] = uniform();
      }
      std::size_t s = n;
      double best = 0.3;
      for (std::size_t j = 0; j < n; ++j)
        if (d[j] > best) {
          best = d[j];
          s = j;
        }
      EXPECT_EQ(detail::first_largest(d.data(), n, 0.3), s);
      double bound = INFINITY;
      for (std::size_t j = 0; j < n; ++j)
        if (row[j] < -1e-9) bound = std::min(bound, (std::min(d[j], 0.0) - 1e-12) / row[j]);
      EXPECT_EQ(detail::harris_bound(row.data(), d.data(), n, 1e-9, 1e-12), bound);
      s = n;
      double largest = 0.0;
      for (std::size_t j = 0; j < n; ++j)
        if (row[j] < -1e-9 && std::min(d[j], 0.0) / row[j] <= bound && -row[j] > largest) {
          largest = -row[j];
          s = j;
        }
      EXPECT_EQ(detail::harris_entering(row.data(), d.data(), n, 1e-9, bound), s);
    }
  }
}

TEST(SiShaper, RefusesBadParameters) {
  const Mode m(1.0, 0.05);
  for (double v : {0.0, 1.0, -0.1, 1.5, std::nan("")}) EXPECT_EQ(design_si(m, v, 0.8, 1.2).status(), Status::bad_vtol);
  const double bands[][2] = {{0.0, 1.0},  {-0.5, 1.0},         {1.2, 0.8},          {1.0, 1.0},
                             {0.1, 2.01}, {std::nan(""), 1.0}, {0.5, std::nan("")}, {0.5, INFINITY}};
  for (const auto& b : bands)
    EXPECT_EQ(design_si(m, 0.05, b[0], b[1]).status(), Status::bad_band) << b[0] << ":" << b[1];
  EXPECT_TRUE(design_si(m, 0.05, 0.1, 2.0).status() != Status::bad_band);  // HI = 20 LO is allowed
  EXPECT_EQ(design_si(Mode(1.0, 0.31), 0.05, 0.8, 1.2).status(), Status::zeta_out_of_range);
  EXPECT_TRUE(design_si(Mode(1.0, 0.3), 0.05, 0.8, 1.2).ok());
  // A vtol so small that the certificate's grid count overflows size_t (UB before the fix, caught
  // by fuzz_design under UBSan): no solution, not a crash.
  EXPECT_EQ(design_si(m, 1e-300, 0.5, 1.5).status(), Status::no_solution);
}
