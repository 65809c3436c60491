// The unity-magnitude families (um_zvd, um_ei, um_2hump_ei, um_3hump_ei, um_si) and SNA-ZVD
// (rt/shaper_families.hpp): every defining constraint checked on an independent evaluation of V
// (vibration_checks.hpp, not residual_vibration nor the solver's residuals), the undamped ones
// against Singhose's published solutions, durations against the positive counterparts, and the
// dead-zone statement of docs/theory.md ("Unity-magnitude and specified-negative-amplitude
// shapers") through predict() and rest_to_rest(), with where it fails.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/move.hpp"
#include "posicast/analysis/predict.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/shaper_families.hpp"
#include "posicast/rt/shaper_stream.hpp"
#include "vibration_checks.hpp"

using namespace posicast;
using posicast::test::check_family;
using posicast::test::residual_slope;
using posicast::test::vib;

namespace {
constexpr double pi = std::numbers::pi;

struct UmCase {
  ShaperType type;
  int humps;
  Expected<Shaper> (*design)(const Mode&, double);
  double zeta_max;  // the registry's
};
const std::vector<UmCase>& um_cases() {
  static const std::vector<UmCase> c{
      {ShaperType::um_ei, 1, design_um_ei, 0.5},
      {ShaperType::um_two_hump_ei, 2, design_um_two_hump_ei, 0.4},
      {ShaperType::um_three_hump_ei, 3, design_um_three_hump_ei, 0.3},
  };
  return c;
}

// V(1 + h)/V(1 + h/2) -> 2^k for a zero of order k at w_m (k = 2: a double zero, ZVD's).
double zero_order_ratio(const Shaper& s, double wn, double zeta) {
  const double h = 0.01;
  return vib(s, wn, zeta, 1.0 + h).v / vib(s, wn, zeta, 1.0 + h / 2).v;
}
}  // namespace

// ---- UM-ZVD ----

TEST(UmZvd, UndampedIsSinghosesSolution) {
  // Singhose's UM-ZVD at zeta = 0 (0, 0.08945, 0.36613, 0.64277, 0.73228 T, 4-5 digits): the
  // solution here is the exact one, V = 0 and dV/dw = 0 checked independently.
  const double wn = 3.0, T = 2 * pi / wn;
  const Shaper s = *design_um_zvd(Mode(wn));
  const double published[5] = {0.0, 0.08945, 0.36613, 0.64277, 0.73228};
  ASSERT_EQ(s.impulses().size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(s.impulses()[i].a, i % 2 == 0 ? 1.0 : -1.0);
    EXPECT_NEAR(s.impulses()[i].t / T, published[i], 2e-4) << i;
  }
  EXPECT_EQ(s.type(), ShaperType::um_zvd);
  EXPECT_EQ(s.gain(), 1.0);
  EXPECT_LT(vib(s, wn, 0.0, 1.0).v, 1e-12);
  EXPECT_LT(residual_slope(s, wn, 0.0, 1.0), 1e-11);
  EXPECT_NEAR(zero_order_ratio(s, wn, 0.0), 4.0, 0.05);
  // Undamped, the solution is symmetric about its middle impulse: t_1 + t_3 = t_4 = 2 t_2.
  EXPECT_NEAR(s.impulses()[1].t + s.impulses()[3].t, s.impulses()[4].t, 1e-12 * T);
  EXPECT_NEAR(2 * s.impulses()[2].t, s.impulses()[4].t, 1e-12 * T);
}

TEST(UmZvd, DampedHasADoubleZeroAtItsMode) {
  for (double zeta : {0.02, 0.1, 0.2, 0.3, 0.4, 0.5}) {
    SCOPED_TRACE(zeta);
    const double wn = 2 * pi * 1.7;
    const Expected<Shaper> s = design_um_zvd(Mode(wn, zeta));
    ASSERT_TRUE(s);
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(s->impulses()[i].a, i % 2 == 0 ? 1.0 : -1.0);
      if (i > 0) { EXPECT_GT(s->impulses()[i].t, s->impulses()[i - 1].t); }
    }
    EXPECT_LT(vib(*s, wn, zeta, 1.0).v, 1e-10);
    EXPECT_LT(residual_slope(*s, wn, zeta, 1.0), 1e-9);
    EXPECT_NEAR(zero_order_ratio(*s, wn, zeta), 4.0, 0.1);
  }
  EXPECT_EQ(design_um_zvd(Mode(1.0, 0.5 + 1e-9)).status(), Status::zeta_out_of_range);
}

// ---- UM-EI, 2-hump, 3-hump ----

TEST(UmEi, MeetEveryDefiningConstraintUpToTheirZetaMax) {
  const double wn = 2 * pi * 3.7;
  for (const UmCase& c : um_cases())
    for (double vtol : {1e-3, 0.0125, 0.05, 0.1, 0.3})
      for (double zeta : {0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5}) {
        if (zeta > c.zeta_max) continue;
        const Expected<Shaper> s = c.design(Mode(wn, zeta), vtol);
        ASSERT_TRUE(s) << shaper_type_name(c.type) << " zeta " << zeta << " vtol " << vtol;
        check_family(*s, c.type, c.humps, wn, zeta, vtol, true);
      }
}

TEST(UmEi, BadInputsAndLimits) {
  for (const UmCase& c : um_cases()) {
    for (double v : {0.0, 1.0, -0.1, std::nan("")}) EXPECT_EQ(c.design(Mode(4.0), v).status(), Status::bad_vtol);
    EXPECT_EQ(c.design(Mode(4.0, c.zeta_max + 1e-9), 0.05).status(), Status::zeta_out_of_range);
    EXPECT_EQ(c.design(Mode(4.0, 0.1), 5e-4).status(), Status::no_solution);
    EXPECT_EQ(find_shaper_family(c.type)->zeta_max, c.zeta_max);
  }
}

// Singhose's published UM solutions as fits in zeta (the input-shaping toolbox of Vaughan et al.,
// InputShaping.py, times in units of T = 2 pi/wn; UM-EI family for Vtol = 0.05 and 0.0125): a
// check of the solutions against the literature, loose where the fits are loose. Measured max
// |dt|/T over zeta in [0, 0.3] (printed): see docs/theory.md.
TEST(UmShapers, CloseToSinghosesPublishedFits) {
  using C = std::array<double, 4>;
  struct Fit {
    ShaperType type;
    double vtol;
    std::vector<C> t;  // t_1..t_{n-1}: c0 + c1 z + c2 z^2 + c3 z^3
  };
  const std::vector<Fit> fits{
      {ShaperType::um_zvd,
       0.0,
       {{0.08945, 0.28411, 0.23013, 0.16401},
        {0.36613, -0.08833, 0.24048, 0.17001},
        {0.64277, 0.29103, 0.23262, 0.43784},
        {0.73228, 0.00992, 0.49385, 0.38633}}},
      {ShaperType::um_ei,
       0.05,
       {{0.09374, 0.31903, 0.13582, 0.65274},
        {0.36798, -0.05894, 0.13641, 0.63266},
        {0.64256, 0.28595, 0.26334, 0.24999},
        {0.73664, 0.00162, 0.52749, 0.19208}}},
      {ShaperType::um_ei,
       0.0125,
       {{0.09051, 0.29315, 0.20436, 0.29053},
        {0.36658, -0.081044, 0.21524, 0.27994},
        {0.64274, 0.28822, 0.25424, 0.34977},
        {0.73339, 0.006322, 0.51595, 0.29764}}},
      {ShaperType::um_two_hump_ei,
       0.05,
       {{0.059696, 0.3136, 0.31759, 1.5872},
        {0.40067, -0.085698, 0.14685, 1.6059},
        {0.59292, 0.38625, 0.34296, 1.2889},
        {0.78516, -0.088283, 0.54174, 1.3883},
        {1.1264, 0.20919, 0.44217, 0.30771},
        {1.1864, -0.029931, 0.79859, 0.10478}}},
      {ShaperType::um_three_hump_ei,
       0.05,
       {{0.042745, 0.31845, 0.46272, 3.3763},
        {0.42418, -0.05725, 0.049893, 3.9768},
        {0.56353, 0.48068, 0.38047, 4.2431},
        {0.83047, -0.097848, 0.34048, 4.4245},
        {1.0976, 0.38825, 0.3529, 2.9484},
        {1.2371, -0.08706, 0.81706, 2.8367},
        {1.6189, 0.099638, 0.4278, 1.3151},
        {1.6619, -0.097105, 0.80045, 1.0057}}},
  };
  for (const Fit& f : fits) {
    double worst = 0.0, worst_low = 0.0;
    for (int iz = 0; iz <= 30; ++iz) {
      const double z = iz * 0.01, wn = 5.0, T = 2 * pi / wn;
      const Shaper s = designed_shaper(f.type, Mode(wn, z), ShaperDesign{.vtol = f.vtol});
      ASSERT_EQ(s.impulses().size(), f.t.size() + 1);
      for (std::size_t i = 0; i < f.t.size(); ++i) {
        const C& c = f.t[i];
        const double fit = c[0] + z * (c[1] + z * (c[2] + z * c[3]));
        const double d = std::abs(s.impulses()[i + 1].t / T - fit);
        worst = std::max(worst, d);
        if (z <= 0.1 + 1e-12) worst_low = std::max(worst_low, d);
      }
    }
    std::printf("published %s (vtol %.4g): max |dt|/T %.2e over zeta [0, 0.3], %.2e over [0, 0.1]\n",
                std::string(shaper_type_name(f.type)).c_str(), f.vtol, worst, worst_low);
    EXPECT_LT(worst_low, 2e-3) << shaper_type_name(f.type);
    EXPECT_LT(worst, 1e-2) << shaper_type_name(f.type);
  }
}

TEST(UmShapers, AreShorterThanTheirPositiveCounterparts) {
  // Singhose: a UM shaper is shorter than the positive shaper of the same constraints.
  const struct {
    ShaperType um, positive;
    double zeta_max;
  } pairs[] = {{ShaperType::um_zv, ShaperType::zv, 0.8},
               {ShaperType::um_zvd, ShaperType::zvd, 0.5},
               {ShaperType::um_ei, ShaperType::ei, 0.3},
               {ShaperType::um_two_hump_ei, ShaperType::two_hump_ei, 0.3},
               {ShaperType::um_three_hump_ei, ShaperType::three_hump_ei, 0.3}};
  for (const auto& p : pairs)
    for (int i = 0; i <= 10; ++i) {
      const double zeta = p.zeta_max * i / 10;
      const Mode m(2.0, zeta);
      const ShaperDesign d{.vtol = 0.03};  // 3hump_ei reaches zeta 0.3 only below vtol 0.035
      const double um = designed_shaper(p.um, m, d).duration(), pos = designed_shaper(p.positive, m, d).duration();
      EXPECT_LT(um, pos) << shaper_type_name(p.um) << " zeta " << zeta;
      if (zeta == 0.0)
        std::printf("%-12s %.4f T against %-9s %.4f T\n", std::string(shaper_type_name(p.um)).c_str(), um / m.period(),
                    std::string(shaper_type_name(p.positive)).c_str(), pos / m.period());
    }
}

// ---- SNA-ZVD ----

TEST(SnaZvd, HasItsAmplitudesAndADoubleZeroForEveryN) {
  for (double N : {0.75, 0.8, 0.9, 1.0, 1.25, 1.5, 2.0})
    for (double zeta : {0.0, 0.1, 0.3, 0.5}) {
      SCOPED_TRACE(testing::Message() << "N " << N << " zeta " << zeta);
      const double wn = 7.0;
      const Expected<Shaper> s = design_sna_zvd(Mode(wn, zeta), N);
      ASSERT_TRUE(s);
      EXPECT_EQ(s->type(), ShaperType::sna_zvd);
      const double a[5] = {1.0, -N, N, -N, N};
      ASSERT_EQ(s->impulses().size(), 5u);
      for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(s->impulses()[i].a, a[i]);
        if (i > 0) { EXPECT_GT(s->impulses()[i].t, s->impulses()[i - 1].t); }
      }
      EXPECT_NEAR(s->gain(), 1.0, 1e-15);
      EXPECT_LT(vib(*s, wn, zeta, 1.0).v, 1e-10);
      EXPECT_LT(residual_slope(*s, wn, zeta, 1.0), 1e-9);
      EXPECT_NEAR(zero_order_ratio(*s, wn, zeta), 4.0, 0.1);
    }
  // N = 1 is UM-ZVD; the duration falls as N grows (more negative impulse, a shorter shaper).
  const Mode m(7.0, 0.2);
  const Shaper one = *design_sna_zvd(m, 1.0), um = designed_shaper(ShaperType::um_zvd, m);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(one.impulses()[i].t, um.impulses()[i].t, 1e-12);
  double last = 1e9;
  for (double N : {0.75, 1.0, 1.5, 2.0}) {
    const double d = design_sna_zvd(Mode(1.0), N)->duration() / (2 * pi);
    std::printf("sna_zvd N = %.2f: %.4f T\n", N, d);
    EXPECT_LT(d, last);
    last = d;
  }
  EXPECT_LT(designed_shaper(ShaperType::sna_zvd, Mode(1.0)).duration(),
            designed_shaper(ShaperType::zvd, Mode(1.0)).duration());
  for (double N : {0.7, 2.01, std::nan(""), -1.0})
    EXPECT_EQ(design_sna_zvd(Mode(1.0), N).status(), Status::bad_impulse) << N;
  EXPECT_EQ(design_sna_zvd(Mode(1.0, 0.51), 1.0).status(), Status::zeta_out_of_range);
  EXPECT_EQ(designed_shaper(ShaperType::sna_zvd, Mode(1.0)).impulses()[1].a, -sna_negative_default);
}

// ---- UM-SI ----

namespace {
struct UmSiBand {
  double vtol, lo, hi;
};
// The family fallback um_si was before it was optimized, computed here on its own: each UM family
// designed at the unit mode, its V <= vtol interval [a, b] around r = 1 found with vib() (steps of
// 1e-4 outward, then bisection), placed with a on the band's low edge when b/a covers the band;
// the shortest placed duration (s, for the mode wn). +inf when none covers.
double family_fallback(const UmSiBand& b, double wn, double zeta) {
  double best = INFINITY;
  for (ShaperType t : {ShaperType::um_zv, ShaperType::um_zvd, ShaperType::um_ei, ShaperType::um_two_hump_ei,
                       ShaperType::um_three_hump_ei}) {
    const Expected<Shaper> s = design_shaper(t, Mode(1.0, zeta), ShaperDesign{.vtol = b.vtol});
    if (!s) continue;
    const auto inside = [&](double r) { return vib(*s, 1.0, zeta, r).v <= b.vtol * (1 + 1e-9); };
    double edge[2];
    for (int side = 0; side < 2; ++side) {
      const double step = side == 0 ? -1e-4 : 1e-4;
      double in = 1.0, out = 1.0 + step;
      while (inside(out) && out > 0.05 && out < 5.0) in = out, out += step;
      for (int k = 0; k < 50; ++k) (inside(0.5 * (in + out)) ? in : out) = 0.5 * (in + out);
      edge[side] = in;
    }
    if (edge[1] / edge[0] >= b.hi / b.lo) best = std::min(best, s->duration() * edge[0] / b.lo / wn);
  }
  return best;
}
}  // namespace

TEST(UmSi, MeetsItsBandWithUnityMagnitudeAndIsNoLongerThanTheFamilyFallback) {
  const UmSiBand bands[] = {{0.05, 0.95, 1.05}, {0.05, 0.9, 1.1},   {0.05, 0.8, 1.2},
                            {0.05, 0.7, 1.4},   {0.02, 0.85, 1.15}, {0.1, 0.6, 1.5}};
  for (const auto& b : bands)
    for (double zeta : {0.0, 0.05, 0.3}) {
      SCOPED_TRACE(testing::Message() << b.lo << ":" << b.hi << " vtol " << b.vtol << " zeta " << zeta);
      const double wn = 3.0;
      const Expected<Shaper> s = design_um_si(Mode(wn, zeta), b.vtol, b.lo, b.hi);
      ASSERT_TRUE(s);
      EXPECT_EQ(s->type(), ShaperType::um_si);
      const auto& imp = s->impulses();
      ASSERT_EQ(imp.size() % 2, 1u);
      double gain = 0.0;
      for (std::size_t i = 0; i < imp.size(); ++i) {
        EXPECT_EQ(imp[i].a, i % 2 == 0 ? 1.0 : -1.0);  // unity magnitude, exactly
        gain += imp[i].a;
      }
      EXPECT_EQ(gain, 1.0);
      EXPECT_EQ(imp[0].t, 0.0);
      for (std::size_t i = 1; i < imp.size(); ++i)  // (U2): 0.005 of the period apart at least
        EXPECT_GE(imp[i].t - imp[i - 1].t, 0.005 * 2 * pi / wn * (1 - 1e-9));
      double worst = 0.0;
      for (int i = 0; i <= 20000; ++i) worst = std::max(worst, vib(*s, wn, zeta, b.lo + (b.hi - b.lo) * i / 20000).v);
      EXPECT_LE(worst, b.vtol * (1 + 1e-9));
      EXPECT_GT(worst, b.vtol * (1 - 1e-3));  // the band is met with no room to spare
      const double fallback = family_fallback(b, wn, zeta);
      EXPECT_LE(s->duration(), fallback * (1 + 1e-6));
      std::printf("um_si %.2f:%.2f vtol %.2f zeta %.2f: %zu impulses, %.5f T (family fallback %.5f T)\n", b.lo, b.hi,
                  b.vtol, zeta, imp.size(), s->duration() * wn / (2 * pi), fallback * wn / (2 * pi));
      const Expected<Shaper> si = design_si(Mode(wn, zeta), b.vtol, b.lo, b.hi);
      ASSERT_TRUE(si);
      EXPECT_LT(s->duration(), si->duration());
    }
}

TEST(UmSi, IsStrictlyShorterThanTheFamiliesBetweenTheirNaturalWidths) {
  // Bands no family fits exactly: each covering family is placed with room to spare, which the
  // optimization takes back (measured 5-15 %; asserted 2 %).
  const struct {
    UmSiBand b;
    double zeta;
  } cases[] = {{{0.05, 0.95, 1.05}, 0.0}, {{0.05, 0.8, 1.2}, 0.0}, {{0.05, 0.8, 1.2}, 0.05}, {{0.02, 0.85, 1.15}, 0.1}};
  for (const auto& c : cases) {
    SCOPED_TRACE(testing::Message() << c.b.lo << ":" << c.b.hi << " zeta " << c.zeta);
    const Expected<Shaper> s = design_um_si(Mode(1.0, c.zeta), c.b.vtol, c.b.lo, c.b.hi);
    ASSERT_TRUE(s);
    EXPECT_LT(s->duration(), 0.98 * family_fallback(c.b, 1.0, c.zeta));
  }
}

namespace {
// The seeded set of the determinism test: five fixed cases (the bench's, the explorer's design
// box, the band where a 1-ulp change used to move the duration by 8 %, a narrow one, and one the
// explorer's log box asks, where a 1-ulp change moved it by 9e-4: its KKT point's V was above
// Vtol by its rounding, 1.8e-12 relative, and refused) and 20 from
// a fixed-seed LCG: zeta 0 (one in four) or in [0, 0.3], vtol in [0.01, 0.1], band ratio in
// [1.05, 1.8] around a centre in [0.8, 1.2].
std::vector<std::pair<UmSiBand, double>> um_si_seeded_cases() {
  std::vector<std::pair<UmSiBand, double>> out = {
      {{0.05, 0.8, 1.2}, 0.05},
      {{0.05, 1 / std::sqrt(1.5), std::sqrt(1.5)}, 0.0},
      {{0.02, 0.85, 1.15}, 0.1},
      {{0.05, 0.95, 1.05}, 0.0},
      {{0.003125, 0.90453403110828279, 1.1055415999934763}, 0.011997456338248988}};
  unsigned state = 20261224u;
  const auto uniform = [&state] {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / 16777216.0;
  };
  for (int i = 0; i < 20; ++i) {
    const double zeta = uniform() < 0.25 ? 0.0 : 0.3 * uniform();
    const double vtol = 0.01 + 0.09 * uniform(), rho = 1.05 + 0.75 * uniform(), centre = 0.8 + 0.4 * uniform();
    out.push_back({{vtol, centre / std::sqrt(rho), centre * std::sqrt(rho)}, zeta});
  }
  return out;
}
}  // namespace

TEST(UmSi, IsTheSameShaperUnderOneUlpChangesOfItsInputs) {
  // The design is a KKT point solved to machine precision from an SLP whose iterates are on a
  // lattice: a 1-ulp change of a band edge, zeta or vtol (or libm's last bits) must give the same
  // impulses. The SLP path it replaced moved the duration by more than 1e-9 on most of these.
  for (const auto& [b, zeta] : um_si_seeded_cases()) {
    SCOPED_TRACE(testing::Message() << b.lo << ":" << b.hi << " vtol " << b.vtol << " zeta " << zeta);
    const Expected<Shaper> s = design_um_si(Mode(1.0, zeta), b.vtol, b.lo, b.hi);
    ASSERT_TRUE(s);
    const double up = std::nextafter(zeta, 1.0);
    const struct {
      double zeta, vtol, lo, hi;
    } moved[] = {{zeta, b.vtol, std::nextafter(b.lo, 0.0), b.hi},
                 {zeta, b.vtol, std::nextafter(b.lo, 2.0), b.hi},
                 {zeta, b.vtol, b.lo, std::nextafter(b.hi, 0.0)},
                 {zeta, b.vtol, b.lo, std::nextafter(b.hi, 2.0)},
                 {zeta, std::nextafter(b.vtol, 0.0), b.lo, b.hi},
                 {zeta, std::nextafter(b.vtol, 1.0), b.lo, b.hi},
                 {up, b.vtol, b.lo, b.hi}};
    for (const auto& q : moved) {
      const Expected<Shaper> t = design_um_si(Mode(1.0, q.zeta), q.vtol, q.lo, q.hi);
      ASSERT_TRUE(t);
      ASSERT_EQ(t->impulses().size(), s->impulses().size());
      EXPECT_NEAR(t->duration(), s->duration(), 1e-9 * s->duration());
      for (std::size_t j = 0; j < s->impulses().size(); ++j) {
        EXPECT_NEAR(t->impulses()[j].t, s->impulses()[j].t, 1e-9 * s->duration()) << j;
        EXPECT_EQ(t->impulses()[j].a, s->impulses()[j].a);
      }
    }
  }
}

TEST(UmSi, IsTheSameWhateverWasDesignedBeforeItOnItsThread) {
  // Each thread keeps the last (zeta, vtol)'s family starts (the box walk asks one pair at many
  // bands): a design must not depend on it. The seeded set in order on this thread (each pair
  // new, one band then another at the same pair), against each design alone on a thread of its own.
  std::vector<Shaper> in_order;
  const auto cases = um_si_seeded_cases();
  for (const auto& [b, zeta] : cases) {
    in_order.push_back(*design_um_si(Mode(1.0, zeta), b.vtol, b.lo, b.hi));
    ASSERT_TRUE(design_um_si(Mode(1.0, zeta), b.vtol, b.lo, 0.5 * (b.lo + b.hi)));  // the same pair, another band
  }
  for (std::size_t i = cases.size(); i-- > 0;) {
    const UmSiBand b = cases[i].first;
    const double zeta = cases[i].second;
    std::optional<Shaper> alone;
    std::thread([&] { alone = *design_um_si(Mode(1.0, zeta), b.vtol, b.lo, b.hi); }).join();
    const Expected<Shaper> again = design_um_si(Mode(1.0, zeta), b.vtol, b.lo, b.hi);  // after another pair
    ASSERT_TRUE(alone && again);
    ASSERT_EQ(alone->impulses().size(), in_order[i].impulses().size()) << i;
    ASSERT_EQ(again->impulses().size(), in_order[i].impulses().size()) << i;
    for (std::size_t j = 0; j < alone->impulses().size(); ++j) {
      EXPECT_EQ(alone->impulses()[j].t, in_order[i].impulses()[j].t) << i << " " << j;
      EXPECT_EQ(again->impulses()[j].t, in_order[i].impulses()[j].t) << i << " " << j;
    }
  }
}

TEST(UmSi, MeetsItsBandOnADenseIndependentEvaluation) {
  // V by vibration_checks.hpp's long-double formula on 20001 ratios of the band, each local
  // maximum refined by bisection on its slope: at most vtol (1 + 1e-9), and met at vtol (the
  // optimum sits on its active constraints, to rounding).
  for (const auto& [b, zeta] : um_si_seeded_cases()) {
    SCOPED_TRACE(testing::Message() << b.lo << ":" << b.hi << " vtol " << b.vtol << " zeta " << zeta);
    const Expected<Shaper> s = design_um_si(Mode(2.0, zeta), b.vtol, b.lo, b.hi);
    ASSERT_TRUE(s);
    constexpr int kGrid = 20000;
    const double h = (b.hi - b.lo) / kGrid;
    std::vector<double> v(kGrid + 1);
    for (int i = 0; i <= kGrid; ++i) v[static_cast<std::size_t>(i)] = vib(*s, 2.0, zeta, b.lo + h * i).v;
    double worst = std::max(v.front(), v.back());
    for (std::size_t i = 1; i < kGrid; ++i) {
      if (!(v[i] >= v[i - 1] && v[i] >= v[i + 1])) continue;
      double x0 = b.lo + h * static_cast<double>(i - 1), x1 = x0 + 2 * h;
      for (int k = 0; k < 60; ++k) {
        const double m = 0.5 * (x0 + x1);
        (vib(*s, 2.0, zeta, m).slope > 0 ? x0 : x1) = m;
      }
      worst = std::max(worst, vib(*s, 2.0, zeta, 0.5 * (x0 + x1)).v);
    }
    EXPECT_LE(worst, b.vtol * (1 + 1e-9));
    EXPECT_GT(worst, b.vtol * (1 - 1e-6));
  }
}

TEST(UmSi, ItsStreamIsTheSumOfItsImpulses) {
  // ShaperStream (split placement) against the impulse sum written out: each impulse a at t
  // delays the input by t/dt samples, shared linearly between the two neighbouring samples.
  const Shaper s = *design_um_si(Mode(2.0, 0.05), 0.05, 0.8, 1.2);
  const double dt = 0.01;
  ShaperStream stream(s, dt);
  std::vector<double> u(3000);
  unsigned state = 12345u;  // a fixed-seed LCG
  for (double& x : u) {
    state = state * 1664525u + 1013904223u;
    x = static_cast<double>(state >> 8) / 16777216.0 - 0.5;
  }
  for (std::size_t k = 0; k < u.size(); ++k) {
    double want = 0.0;
    for (const Impulse& p : s.impulses()) {
      const double d = p.t / dt;
      const auto k0 = static_cast<std::size_t>(std::floor(d));
      const double f = d - static_cast<double>(k0);
      if (k >= k0) want += p.a * (1 - f) * u[k - k0];
      if (k >= k0 + 1) want += p.a * f * u[k - k0 - 1];
    }
    ASSERT_NEAR(stream.step(u[k]), want, 1e-13) << k;
  }
}

TEST(UmSi, RefusesWhatNoUnityMagnitudeShaperHereMeets) {
  // wider than um_3hump_ei covers at vtol (ratio ~2.1 at 0.05): no start, no design
  EXPECT_EQ(design_um_si(Mode(1.0), 0.05, 0.5, 1.8).status(), Status::no_solution);
  EXPECT_EQ(design_um_si(Mode(1.0, 0.2), 0.01, 0.4, 1.6).status(), Status::no_solution);
  EXPECT_EQ(design_um_si(Mode(1.0), 0.05, 1.2, 1.1).status(), Status::bad_band);
  EXPECT_EQ(design_um_si(Mode(1.0), 0.05, 0.1, 2.1).status(), Status::bad_band);
  EXPECT_EQ(design_um_si(Mode(1.0), 0.05, 0.9, std::nan("")).status(), Status::bad_band);
  EXPECT_EQ(design_um_si(Mode(1.0), 1.0, 0.9, 1.1).status(), Status::bad_vtol);
  EXPECT_EQ(design_um_si(Mode(1.0), 5e-4, 0.9, 1.1).status(), Status::no_solution);
  EXPECT_EQ(design_um_si(Mode(1.0, 0.51), 0.05, 0.9, 1.1).status(), Status::zeta_out_of_range);
}

// ---- The dead-zone statement ----

namespace {
// Every UM family's shaper at the plant's mode (its defaults; um_si on 0.9:1.1).
std::vector<Shaper> um_shapers(const Mode& m) {
  std::vector<Shaper> out;
  for (ShaperType t : {ShaperType::um_zv, ShaperType::um_zvd, ShaperType::um_ei, ShaperType::um_two_hump_ei,
                       ShaperType::um_three_hump_ei, ShaperType::um_si})
    out.push_back(designed_shaper(t, m, find_shaper_family(t)->example));
  return out;
}

// |R|/H of a step of H shaped by s (designed for the plant's mode) through the drive.
double step_r(const Shaper& s, const Mode& m, double H, const Drive& drive) {
  Move mv;
  mv.mode = m;
  mv.command = PiecewiseLinear::step(H);
  mv.drive = drive;
  mv.shaper = ShaperSpec(ShaperType::custom);
  mv.shaper.impulses = s.impulses();
  mv.designed = s;
  return predict(mv).r.magnitude() / std::abs(H);
}

std::string name(const Shaper& s) { return std::string(shaper_type_name(s.type())); }
}  // namespace

TEST(UmDeadZone, AStepThroughAnyStaticMapLeavesTheLinearResidualScaled) {
  // The staircase of a UM shaper for a step has levels 0 and H: a static map f with f(0) = 0
  // makes it f(H)/H times itself, so |R| = |f(H)| V(w_m): zero at the design mode for the
  // families with V(w_m) = 0 (um_zv, um_zvd, um_2hump_ei), (H - d) Vtol for um_ei and um_3hump_ei.
  // Through predict (the exact chain): a symmetric dead-zone at every d < H, an inverse dead-zone,
  // an asymmetric one, a saturation below H, a one-sided drive (nothing negative passes).
  const double H = 1.5;
  struct Case {
    Drive drive;
    double f_of_H;  // f(H)/H
  };
  std::vector<Case> cases;
  for (double d : {0.1, 0.5, 0.9, 1.2, 1.45}) cases.push_back({Drive{.deadzone = d}, (H - d) / H});
  cases.push_back({Drive{.inverse = 0.2, .deadzone = 0.3}, (H + 0.2 - 0.3) / H});
  cases.push_back({Drive{.deadzone = 0.2, .deadzone_negative = 0.6}, (H - 0.2) / H});
  cases.push_back({Drive{.saturation = 0.5}, 0.5 / H});
  cases.push_back({Drive{.deadzone = 0.0, .deadzone_negative = 1e6}, 1.0});
  cases.push_back({Drive{.deadzone = 0.4, .saturation = 0.8}, 0.8 / H});
  double worst_zero = 0.0, worst_scaled = 0.0;
  for (double zeta : {0.0, 0.05, 0.2}) {
    const Mode m(2.0, zeta);
    for (const Shaper& s : um_shapers(m)) {
      const double linear = step_r(s, m, H, {});
      EXPECT_NEAR(linear, residual_vibration(s, m), 1e-12) << name(s);
      const bool zero =
          s.type() == ShaperType::um_zv || s.type() == ShaperType::um_zvd || s.type() == ShaperType::um_two_hump_ei;
      if (zero) { EXPECT_LT(linear, 1e-12) << name(s); }
      for (const Case& c : cases) {
        const double r = step_r(s, m, H, c.drive);
        EXPECT_NEAR(r, c.f_of_H * linear, 1e-13) << name(s) << " " << describe(c.drive);
        worst_scaled = std::max(worst_scaled, std::abs(r - c.f_of_H * linear));
        if (zero) worst_zero = std::max(worst_zero, r);
      }
      // A step down meets only the negative side.
      EXPECT_NEAR(step_r(s, m, -H, Drive{.deadzone = 0.4, .deadzone_negative = 0.1}), (H - 0.1) / H * linear, 1e-13);
    }
  }
  std::printf("UM step through static maps: |R|/H <= %.1e (V(w_m) = 0 families), |R/H - f(H)/H V| <= %.1e\n",
              worst_zero, worst_scaled);
  EXPECT_LT(worst_zero, 1e-14);  // measured 1.1e-15
}

TEST(UmDeadZone, FailsWhereTheStaircaseIsNoLongerZeroOrH) {
  // Measured |R|/H at the design mode (H = 1, d = 0.3, zeta = 0.05) for the families with
  // V(w_m) = 0, each against its ~1e-16 without the failing element; printed, and quoted in
  // docs/theory.md.
  const Mode m(2.0, 0.05);
  const double T = m.period();
  for (ShaperType t : {ShaperType::um_zv, ShaperType::um_zvd, ShaperType::um_two_hump_ei}) {
    const Shaper s = designed_shaper(t, m);
    double gap = 1e9;
    for (std::size_t i = 1; i < s.impulses().size(); ++i)
      gap = std::min(gap, s.impulses()[i].t - s.impulses()[i - 1].t);
    // A rate limit after the dead-zone: every jump of the dead-zone's output is +-(H - d), so each
    // becomes the same ramp of (H - d)/rate and the residual stays 0 while the ramps do not
    // overlap (ramp < shortest interval between impulses); once they do, it is not.
    const double fast = 0.7 / (0.5 * gap), slow = 0.7 / (3.0 * gap);  // ramps of half and 3x the gap
    const double r_fast = step_r(s, m, 1.0, Drive{.deadzone = 0.3, .rate_limit = fast});
    const double r_slow = step_r(s, m, 1.0, Drive{.deadzone = 0.3, .rate_limit = slow});
    EXPECT_LT(r_fast, 1e-12) << name(s);
    EXPECT_GT(r_slow, 1e-3) << name(s);
    // Backlash: the levels become H - b, b, H - b, ...: not a scaled copy.
    const double r_backlash = step_r(s, m, 1.0, Drive{.backlash = 0.1});
    EXPECT_GT(r_backlash, 1e-3) << name(s);
    // A trapezoidal velocity move (rest to rest, 3 periods long, ramps of T/2): the shaped ramps'
    // levels are not 0 and v, so the dead-zone's output is not a scaled copy.
    Move mv;
    mv.mode = m;
    mv.shaper = ShaperSpec(ShaperType::custom);
    mv.shaper.impulses = s.impulses();
    mv.designed = s;
    const PointToPoint p2p{.distance = 3.0 * T, .speed = 1.0, .accel = 2.0 / T};
    const double move_linear = rest_to_rest(mv, p2p).whole.r.magnitude();
    mv.drive = Drive{.deadzone = 0.3};
    const double move_dz = rest_to_rest(mv, p2p).whole.r.magnitude();
    EXPECT_LT(move_linear, 1e-9) << name(s);
    EXPECT_GT(move_dz, 1e-3) << name(s);
    // A brief move (a velocity pulse of 0.1 T, stepped) whose shaped velocity goes negative
    // (pulse, -pulse, ...), through a drive that cannot reverse (nothing below 0 passes).
    mv.command = point_to_point_command({.distance = 0.1 * T, .speed = 1.0, .accel = std::nullopt});
    mv.drive = Drive{};
    const double brief_linear = predict(mv).r.magnitude();
    mv.drive = Drive{.deadzone = 0.0, .deadzone_negative = 1e6};
    const double brief_one_sided = predict(mv).r.magnitude();
    EXPECT_LT(brief_linear, 1e-9) << name(s);
    EXPECT_GT(brief_one_sided, 1e-3) << name(s);
    std::printf(
        "%-12s rate limit after d = 0.3, ramp 0.5x the shortest interval %.1e, 3x %.4f; backlash 0.1: %.4f; "
        "trapezoid move |R|: linear %.1e, d = 0.3 %.4f; brief move, one-sided drive %.4f\n",
        name(s).c_str(), r_fast, r_slow, r_backlash, move_linear, move_dz, brief_one_sided);
  }
  // SNA-ZVD (N = 0.8): levels 1, 0.2, 1, 0.2, 1 times H, not 0 and H: a dead-zone leaves
  // residual at the design mode (d = 0.1 < 0.2 H shifts every level by d: |R| = d e^{-sigma t_n};
  // d = 0.3 swallows the low levels).
  const Shaper sna = designed_shaper(ShaperType::sna_zvd, m);
  EXPECT_LT(step_r(sna, m, 1.0, {}), 1e-9);
  const double sna_small = step_r(sna, m, 1.0, Drive{.deadzone = 0.1});
  const double sna_large = step_r(sna, m, 1.0, Drive{.deadzone = 0.3});
  EXPECT_NEAR(sna_small, 0.1 * std::exp(-m.sigma() * sna.duration()), 1e-12);
  EXPECT_GT(sna_large, 1e-2);
  std::printf("sna_zvd (N = 0.8) step: d = 0.1: %.4f (0.1 e^{-sigma t_n}), d = 0.3: %.4f\n", sna_small, sna_large);
}
