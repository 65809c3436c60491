// The closed-form families (ZV-D^n, MZV), the registry and multi-mode designs, against
// independent computations: the residual written out here, convolution, and the exact plant.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_plant.hpp"
#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/shaper_families.hpp"

using namespace posicast;
constexpr double pi = std::numbers::pi;

namespace {
// V(w) at damping zeta, written from its definition (not residual_vibration): the vibration the
// impulses leave after the last one, relative to one unit impulse.
double V(const Shaper& s, double w, double zeta) {
  const std::complex<double> lambda{zeta * w, w * std::sqrt(1.0 - zeta * zeta)};
  std::complex<double> sum = 0.0;
  for (const Impulse& p : s.impulses()) sum += p.a * std::exp(lambda * (p.t - s.duration()));
  return std::abs(sum);
}

// The residual the exact plant G = wn^2/(s^2 + 2 zeta wn s + wn^2) keeps after a unit step
// shaped by s, relative to an unshaped step's: the time-domain check of V = 0.
double plant_residual(const Shaper& s, const Mode& m) {
  std::vector<Knot> knots;
  double level = 0.0;
  for (const Impulse& p : s.impulses()) {
    knots.push_back({p.t, level});
    level += p.a;
    knots.push_back({p.t, level});
  }
  const PiecewiseLinear shaped(std::move(knots));
  const SecondOrderPlant plant = plant_for(PlantKind::oscillator, m);
  const PlantState x = simulate(plant, shaped, s.duration());
  return plant.residual(x, 1.0).amplitude / plant.p_unit();
}
}  // namespace

TEST(ZvdFamily, IsZvConvolvedWithItselfNPlusOneTimes) {
  for (double zeta : {0.0, 0.05, 0.3, 0.7}) {
    const Mode m(2.5, zeta);
    Shaper power = zv_shaper(m);
    for (unsigned n = 0; n <= 6; ++n) {
      const Shaper s = *design_zvd(m, n);
      ASSERT_EQ(s.impulses().size(), power.impulses().size()) << n;
      for (std::size_t i = 0; i < s.impulses().size(); ++i) {
        EXPECT_NEAR(s.impulses()[i].t, power.impulses()[i].t, 1e-14 * s.duration()) << n << " " << i;
        EXPECT_NEAR(s.impulses()[i].a, power.impulses()[i].a, 1e-15) << n << " " << i;
      }
      EXPECT_EQ(s.type(), n == 0 ? ShaperType::zv : n == 2 ? ShaperType::zvdd : ShaperType::zvd);
      power = convolve(power, zv_shaper(m));
    }
  }
  // The undamped ZVD and ZVDD: 1/4, 1/2, 1/4 and 1/8, 3/8, 3/8, 1/8 at half periods.
  const Shaper zvd = designed_shaper(ShaperType::zvd, Mode(pi));
  EXPECT_DOUBLE_EQ(zvd.impulses()[1].a, 0.5);
  EXPECT_DOUBLE_EQ(zvd.impulses()[2].t, 2.0);
  const Shaper zvdd = designed_shaper(ShaperType::zvdd, Mode(pi));
  EXPECT_DOUBLE_EQ(zvdd.impulses()[0].a, 0.125);
  EXPECT_DOUBLE_EQ(zvdd.impulses()[2].a, 0.375);
}

TEST(ZvdFamily, VanishesToOrderNPlusOneAtTheDesignFrequency) {
  // ZV-D^n: V and its first n derivatives in w vanish at w_m, so V(w_m (1 + h)) ~ C h^(n+1) and
  // halving h divides V by 2^(n+1).
  for (double zeta : {0.0, 0.1}) {
    const Mode m(4.0, zeta);
    for (unsigned n = 0; n <= 4; ++n) {
      const Shaper s = *design_zvd(m, n);
      EXPECT_LT(V(s, m.wn(), zeta), 1e-14);
      EXPECT_LT(plant_residual(s, m), 1e-12);
      const double h = 0.01;
      const double ratio = V(s, m.wn() * (1 + h), zeta) / V(s, m.wn() * (1 + h / 2), zeta);
      EXPECT_NEAR(ratio / std::pow(2.0, n + 1), 1.0, 0.03) << "n = " << n << " zeta = " << zeta;
    }
  }
  EXPECT_EQ(design_zvd(Mode(1.0), 33).status(), Status::bad_order);
  EXPECT_TRUE(design_zvd(Mode(1.0), 32).ok());
}

TEST(Mzv, HasTheIssuesAmplitudesAndTimesAndCancelsTheMode) {
  for (double zeta : {0.0, 0.02, 0.2, 0.5}) {
    const Mode m(3.0, zeta);
    const Shaper s = designed_shaper(ShaperType::mzv, m);
    ASSERT_EQ(s.impulses().size(), 3u);
    const double K = std::exp(-0.75 * pi * zeta / std::sqrt(1 - zeta * zeta));
    const double w[3] = {1 - 1 / std::sqrt(2.0), (std::sqrt(2.0) - 1) * K, (1 - 1 / std::sqrt(2.0)) * K * K};
    const double sum = w[0] + w[1] + w[2];
    const double Td = 2 * pi / (3.0 * std::sqrt(1 - zeta * zeta));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(s.impulses()[i].a, w[i] / sum, 1e-15);
      EXPECT_NEAR(s.impulses()[i].t, Td * (i * 0.375), 1e-15);
    }
    EXPECT_LT(V(s, m.wn(), zeta), 1e-14);
    EXPECT_LT(plant_residual(s, m), 1e-12);
    // Shorter than ZVD (3/4 against 1 damped period), and more robust than ZV.
    EXPECT_LT(s.duration(), designed_shaper(ShaperType::zvd, m).duration());
    EXPECT_LT(V(s, 1.1 * m.wn(), zeta), V(zv_shaper(m), 1.1 * m.wn(), zeta));
  }
}

TEST(ShaperRegistry, NamesRoundTripAndEveryFamilyDispatches) {
  for (ShaperType t : designable_shaper_types()) EXPECT_EQ(parse_shaper_type(shaper_type_name(t)), t);
  EXPECT_EQ(parse_shaper_type("2hump_ei"), ShaperType::two_hump_ei);
  EXPECT_EQ(parse_shaper_type("3hump_ei"), ShaperType::three_hump_ei);
  EXPECT_EQ(parse_shaper_type("custom"), std::nullopt);
  EXPECT_EQ(design_shaper(ShaperType::custom, Mode(1.0)).status(), Status::not_designable);
  ShaperDesign d;
  d.order = 3;
  EXPECT_EQ(design_shaper(ShaperType::zvd, Mode(1.0), d)->impulses().size(), 5u);
  EXPECT_EQ(design_shaper(ShaperType::zvdd, Mode(1.0))->impulses().size(), 4u);
}

TEST(ShaperRegistry, EachDescriptorSaysWhatItsDesignTakesAndRefuses) {
  // One descriptor per ShaperType but custom, each found by its type and its name.
  EXPECT_EQ(shaper_families().size(), static_cast<std::size_t>(ShaperType::custom));
  EXPECT_EQ(find_shaper_family(ShaperType::custom), nullptr);
  for (const ShaperFamily& f : shaper_families()) {
    EXPECT_EQ(find_shaper_family(f.type), &f) << f.name;
    EXPECT_EQ(shaper_type_name(f.type), f.name);
    EXPECT_FALSE(f.help.empty()) << f.name;
    // Its example designs at zeta 0, and at its zeta limit (the EI family with vtol <= 0.035, which
    // each solves for every zeta to the limit: rt/shaper_families.hpp), and is refused just above
    // the limit (a closed form, zeta_max 1, designs up to Status::zeta_too_close_to_one's limit).
    const double top = f.zeta_max == 1.0 ? 0.9 : f.zeta_max;
    ShaperDesign at_top = f.example;
    at_top.vtol = std::min(at_top.vtol, 0.03);
    EXPECT_TRUE(design_shaper(f.type, Mode(2.0), f.example).ok()) << f.name;
    EXPECT_TRUE(design_shaper(f.type, Mode(2.0, top), at_top).ok()) << f.name << " at zeta " << top;
    if (f.zeta_max < 1.0) {
      const Expected<Shaper> above = design_shaper(f.type, Mode(2.0, f.zeta_max + 1e-9), at_top);
      EXPECT_EQ(above.status(), Status::zeta_out_of_range) << f.name;
      EXPECT_EQ(refused_parameter(f, above.status()), ShaperParameter::zeta);
    }
    // A parameter it does not take is ignored: a nonsense value changes nothing.
    ShaperDesign wild = f.example;
    if (!f.takes(ShaperParameter::order)) wild.order = 1000;
    if (!f.takes(ShaperParameter::vtol)) wild.vtol = -1.0;
    if (!f.takes(ShaperParameter::band)) wild.band_low = wild.band_high = -1.0;
    const Expected<Shaper> plain = design_shaper(f.type, Mode(2.0), f.example);
    const Expected<Shaper> ignored = design_shaper(f.type, Mode(2.0), wild);
    ASSERT_TRUE(ignored.ok()) << f.name;
    EXPECT_EQ(ignored->impulses().size(), plain->impulses().size()) << f.name;
    for (std::size_t i = 0; i < plain->impulses().size(); ++i) {
      EXPECT_EQ(ignored->impulses()[i].t, plain->impulses()[i].t) << f.name;
      EXPECT_EQ(ignored->impulses()[i].a, plain->impulses()[i].a) << f.name;
    }
    // One it takes is checked: out of range, the Status that blames it.
    if (f.vtol) {
      ShaperDesign bad = f.example;
      bad.vtol = 1.0;
      const Expected<Shaper> s = design_shaper(f.type, Mode(2.0), bad);
      EXPECT_EQ(s.status(), Status::bad_vtol) << f.name;
      EXPECT_EQ(refused_parameter(f, s.status()), ShaperParameter::vtol);
      bad.vtol = f.vtol_min / 2.0;  // below what it solves for
      EXPECT_EQ(design_shaper(f.type, Mode(2.0), bad).status(), Status::no_solution) << f.name;
    }
    if (f.band) {
      ShaperDesign bad = f.example;
      bad.band_high = bad.band_low * (max_band_ratio * (1.0 + 1e-12));
      const Expected<Shaper> s = design_shaper(f.type, Mode(2.0), bad);
      EXPECT_EQ(s.status(), Status::bad_band) << f.name;
      EXPECT_EQ(refused_parameter(f, s.status()), ShaperParameter::band);
    }
    if (f.order > 0) {
      ShaperDesign bad = f.example;
      bad.order = max_design_order + 1;
      const Expected<Shaper> s = design_shaper(f.type, Mode(2.0), bad);
      EXPECT_EQ(s.status(), Status::bad_order) << f.name;
      EXPECT_EQ(refused_parameter(f, s.status()), ShaperParameter::order);
      bad.order = max_design_order;  // ZV-D^n has n + 2 impulses
      EXPECT_EQ(design_shaper(f.type, Mode(2.0), bad)->impulses().size(), max_design_order + 2);
      EXPECT_EQ(design_shaper(f.type, Mode(2.0))->impulses().size(), f.order + 2);  // its own order by default
    }
  }
}

TEST(ShaperSpec, ARefusalSaysTheParameterAndTheModeRefused) {
  // Three design modes, the second too damped for ei: the refusal blames zeta, at 0.4.
  ShaperSpec spec{ShaperType::ei};
  spec.modes = {Mode(2.0, 0.1), Mode(3.0, 0.4), Mode(4.0, 0.5)};
  DesignRefusal why;
  const Expected<Shaper> s = design_shaper(spec, Mode(1.0), &why);
  EXPECT_EQ(s.status(), Status::zeta_out_of_range);
  EXPECT_EQ(why.parameter, ShaperParameter::zeta);
  EXPECT_EQ(why.zeta, 0.4);
  // si's no_solution blames the band (too wide for the vtol), 3hump_ei's the vtol.
  ShaperSpec si{ShaperType::si};
  si.design = {.vtol = 0.01, .band_low = 0.1, .band_high = 1.9};
  EXPECT_EQ(design_shaper(si, Mode(1.0), &why).status(), Status::no_solution);
  EXPECT_EQ(why.parameter, ShaperParameter::band);
  EXPECT_EQ(design_shaper(ShaperSpec{ShaperType::three_hump_ei}, Mode(1.0, 0.29), &why).status(), Status::no_solution);
  EXPECT_EQ(why.parameter, ShaperParameter::vtol);
  EXPECT_EQ(why.zeta, 0.29);
  // A custom spec's impulses are no family parameter.
  ShaperSpec given{ShaperType::custom};
  EXPECT_EQ(design_shaper(given, Mode(1.0), &why).status(), Status::no_impulse);
  EXPECT_EQ(why.parameter, std::nullopt);
}

TEST(ShaperSpec, OneShaperPerModeConvolvedCancelsEveryMode) {
  // A double pendulum's hook and payload: ZVD for each, convolved.
  ShaperSpec spec{ShaperType::zvd};
  spec.modes = {Mode(2.0, 0.02), Mode(5.3, 0.1)};
  const Shaper s = *design_shaper(spec, Mode(9.0));  // the plant's mode does not matter here
  EXPECT_EQ(s.type(), ShaperType::custom);
  EXPECT_EQ(s.impulses().size(), 9u);
  EXPECT_NEAR(s.gain(), 1.0, 1e-15);
  for (const Mode& m : spec.modes) {
    EXPECT_LT(V(s, m.wn(), m.zeta()), 1e-14);
    EXPECT_LT(plant_residual(s, m), 1e-12);
  }
  const Shaper product =
      convolve(designed_shaper(ShaperType::zvd, spec.modes[0]), designed_shaper(ShaperType::zvd, spec.modes[1]));
  ASSERT_EQ(product.impulses().size(), s.impulses().size());
  for (std::size_t i = 0; i < s.impulses().size(); ++i) EXPECT_EQ(product.impulses()[i].a, s.impulses()[i].a);
  // Without modes: the plant's; custom: the impulses as given.
  EXPECT_EQ(design_shaper(ShaperSpec{ShaperType::zv}, Mode(2.0))->duration(), zv_shaper(Mode(2.0)).duration());
  ShaperSpec custom{ShaperType::custom};
  custom.impulses = {{0.5, 0.5}, {0.0, 0.5}};
  EXPECT_EQ(design_shaper(custom, Mode(1.0))->impulses()[1].t, 0.5);
  custom.impulses.clear();
  EXPECT_EQ(design_shaper(custom, Mode(1.0)).status(), Status::no_impulse);
  spec.modes.clear();
  spec.design.order = 40;
  EXPECT_EQ(design_shaper(spec, Mode(1.0)).status(), Status::bad_order);
}
