// Every closed form of the paper against the exact R-value of the actual command chain and
// against the exact time-domain simulation of G (eq. 15), at >= 1000 random points each.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/analysis/predict.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/shaper_families.hpp"
#include "posicast/rt/status.hpp"
#include "support.hpp"

using namespace posicast;
namespace cf = posicast::closed_form;
constexpr double pi = std::numbers::pi;
constexpr int kPoints = 1000;

namespace {
struct Measured {
  double r;          // exact |R| of the signal
  double simulated;  // residual of G at t_f / P_unit
};

Measured measure(const PiecewiseLinear& y, const Mode& m) {
  const RValue r = r_value(y, m);
  return {r.magnitude(), test::simulated_residual(y, r.tf, m)};
}

PiecewiseLinear zv_step(double H, const Mode& m) { return shape(PiecewiseLinear::step(H), zv_shaper(m)); }

// One random configuration: a damped mode, a step of H and a dead-zone of up to 1.5 H.
struct Draw {
  double zeta;
  Mode m;
  double H;
  double d;
};
Draw draw() {
  const double zeta = test::uniform(0.0, 0.9);
  const Mode m(test::uniform(0.5, 10.0), zeta);
  const double H = test::uniform(0.1, 10.0);
  return {zeta, m, H, test::uniform(0.0, 1.5 * H)};
}

// Both within 1e-12 H (measured 3.4e-16 H for eq. (12)).
void expect_agree(double closed, const Measured& got, double H, const char* what) {
  ASSERT_NEAR(got.r, closed, 1e-12 * H) << what << ": numeric R-value";
  ASSERT_NEAR(got.simulated, closed, 1e-12 * H) << what << ": simulation";
}
}  // namespace

TEST(ClosedForm, Eq12ZvStepThroughDeadZone) {
  for (int i = 0; i < kPoints; ++i) {
    const auto [zeta, m, H, d] = draw();
    const auto got = measure(static_map(DeadZone(d)).apply(zv_step(H, m)), m);
    expect_agree(cf::zv_step_deadzone(H, d, zeta), got, H, "eq. (12)");
  }
}

TEST(ClosedForm, Eq14UnshapedStepThroughDeadZone) {
  for (int i = 0; i < kPoints; ++i) {
    const Mode m(test::uniform(0.5, 10.0), test::uniform(0.0, 0.9));
    const double H = test::uniform(0.1, 10.0);
    const double d = test::uniform(0.0, 1.5 * H);
    const auto got = measure(static_map(DeadZone(d)).apply(PiecewiseLinear::step(H)), m);
    expect_agree(cf::step_deadzone(H, d), got, H, "eq. (14)");
  }
}

TEST(ClosedForm, Eq18RateLimitedStep) {
  for (int i = 0; i < kPoints; ++i) {
    const Mode m(test::uniform(0.5, 10.0));
    const double H = test::uniform(0.1, 10.0);
    const double K = test::uniform(0.3, 30.0);
    const double rate = H * K / m.period();  // eq. (19)
    const auto got = measure(exact_output(RateLimiter(rate), PiecewiseLinear::step(H)), m);
    expect_agree(cf::rate_limited_step(H, K), got, H, "eq. (18)");
    ASSERT_NEAR(cf::rate_limited_step(H, K), K * H / pi * std::abs(std::sin(pi / K)), 1e-12 * H);
  }
}

TEST(ClosedForm, Eq20RateLimitedZvStepThroughDeadZone) {
  for (int i = 0; i < kPoints; ++i) {
    const Mode m(test::uniform(0.5, 10.0));
    const double H = test::uniform(0.1, 10.0);
    const double d = test::uniform(0.0, 1.5 * H);
    const double K = std::pow(10.0, test::uniform(-0.7, 6.0));  // sluggish to nearly unlimited
    if (!cf::rate_limited_zv_step_deadzone_applies(H, d, K)) {
      ASSERT_THROW(cf::rate_limited_zv_step_deadzone(H, d, K), Error);  // the ramps overlap
      continue;
    }
    const double rate = H * K / m.period();
    const Chain drive({DeadZone(d), RateLimiter(rate)});  // the NP block of Fig. 6
    const auto got = measure(exact_output(drive, zv_step(H, m)), m);
    expect_agree(cf::rate_limited_zv_step_deadzone(H, d, K), got, H, "eq. (20)");
    // Eq. (16): the ratio of Fig. 9 from the chain, against (20)/(18).
    const double unit = measure(exact_output(RateLimiter(rate), PiecewiseLinear::step(H)), m).r;
    if (unit > 1e-3 * H) { ASSERT_NEAR(got.r / unit, cf::rate_limit_ratio(H, d, K), 1e-9 * H / unit); }
  }
}

TEST(ClosedForm, RateLimitFormsKeepPrecisionAtLargeK) {
  // As K -> inf the rate limit disappears: eq. (20) -> eq. (12) and eq. (18) -> H.
  EXPECT_NEAR(cf::rate_limited_zv_step_deadzone(1.0, 0.01, 4e8), 0.01, 1e-12);
  EXPECT_NEAR(cf::rate_limited_zv_step_deadzone(1.0, 0.7, 4e12), 0.3, 1e-12);
  EXPECT_NEAR(cf::rate_limited_step(2.0, 1e12), 2.0, 1e-12);
  EXPECT_EQ(cf::rate_limited_zv_step_deadzone(1.0, 0.0, 1e300), 0.0);
  // One ramp (d >= H/2) is valid at any K, even a sluggish K < 1.
  EXPECT_TRUE(cf::rate_limited_zv_step_deadzone_applies(1.0, 0.6, 0.3));
  EXPECT_FALSE(cf::rate_limited_zv_step_deadzone_applies(1.0, 0.2, 0.5));
}

TEST(ClosedForm, Eq26InverseDeadZoneRelativeError) {
  for (int i = 0; i < kPoints; ++i) {
    const auto [zeta, m, H, d] = draw();
    const double E = test::uniform(-1.0, 1.0);
    const double dm = d * (1.0 + E);                        // eq. (27)
    const Chain drive({InverseDeadZone(dm), DeadZone(d)});  // Fig. 12
    const auto got = measure(exact_output(drive, zv_step(H, m)), m);
    expect_agree(cf::zv_step_inverse_deadzone(H, d, E, zeta), got, H, "eq. (26)");
    ASSERT_NEAR(cf::zv_step_inverse_deadzone_abs(H, dm - d, zeta), cf::zv_step_inverse_deadzone(H, d, E, zeta),
                1e-12 * H);
  }
}

TEST(ClosedForm, Eq28InverseDeadZoneAbsoluteError) {
  for (int i = 0; i < kPoints; ++i) {
    const auto [zeta, m, H, d] = draw();
    const double dm = test::uniform(0.0, 2.0 * H);
    const auto got = measure(exact_output(Chain({InverseDeadZone(dm), DeadZone(d)}), zv_step(H, m)), m);
    expect_agree(cf::zv_step_inverse_deadzone_abs(H, dm - d, zeta), got, H, "eq. (28)");  // eq. (29)
  }
}

TEST(ClosedForm, BoundariesAreContinuousAndPaperStatementsHold) {
  const double H = 2.0;
  for (double zeta : {0.0, 0.01, 0.3, 0.8}) {
    const double a1H = zv_shaper(Mode(1.0, zeta)).impulses()[0].a * H;
    EXPECT_NEAR(cf::zv_step_deadzone(H, std::nextafter(a1H, 0.0), zeta), cf::zv_step_deadzone(H, a1H, zeta), 1e-12);
    EXPECT_NEAR(cf::zv_step_inverse_deadzone_abs(H, -a1H, zeta),
                cf::zv_step_inverse_deadzone_abs(H, std::nextafter(-a1H, 0.0), zeta), 1e-12);
    for (double d = 0.0; d <= 1.2 * H; d += 0.01)  // Sec. 5: shaped never worse than unshaped
      EXPECT_LE(cf::zv_step_deadzone(H, d, zeta), cf::step_deadzone(H, d) + 1e-15);
  }
  EXPECT_DOUBLE_EQ(cf::zv_step_deadzone(H, H / 2, 0.0), H / 2);  // the maximum of Fig. 4
  EXPECT_EQ(cf::zv_step_deadzone(H, H, 0.0), 0.0);
  EXPECT_NEAR(cf::rate_limited_zv_step_deadzone(H, H / 2, 8.0),
              cf::rate_limited_zv_step_deadzone(H, std::nextafter(H / 2, 0.0), 8.0), 1e-12);
  // Sec. 3.3: for K >= 4 the rate limit hardly changes the ratio (Fig. 9b): by at most 0.0412
  // of H at K = 4 and 0.0098 at the crane's K = 8 (maxima over d, found on a 0.001 H grid).
  for (double d = 0.0; d <= H; d += 0.002 * H) {
    EXPECT_NEAR(cf::rate_limit_ratio(H, d, 8.0), cf::zv_step_deadzone(H, d, 0.0) / H, 0.0099);
    EXPECT_NEAR(cf::rate_limit_ratio(H, d, 4.0), cf::zv_step_deadzone(H, d, 0.0) / H, 0.0413);
  }
}

TEST(ClosedForm, PrintedTyposWouldDisagreeWithTheChain) {
  // Eq. (12) as printed has e^{-pi zeta sqrt(1 - zeta^2)}; the chain gives e^{-pi zeta/sqrt(...)}.
  const double zeta = 0.5;
  const Mode m(2.0, zeta);
  const double r = measure(static_map(DeadZone(0.2)).apply(zv_step(1.0, m)), m).r;
  EXPECT_NEAR(r, 0.2 * std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta)), 1e-12);
  EXPECT_GT(std::abs(r - 0.2 * std::exp(-pi * zeta * std::sqrt(1 - zeta * zeta))), 0.018);  // 0.0326 vs 0.0513
  // Eq. (23) as printed, t_c = (pi/K)(2 - 2d + K), is only right for H = 1.
  const double H = 3.0, d = 2.0, K = 5.0;
  const std::complex<double> j{0.0, 1.0};
  const double printed = std::abs(K * H / (2 * pi * j) * (1.0 + std::exp(j * (pi / K * (2 - 2 * d + K)))));
  EXPECT_NEAR(cf::rate_limited_zv_step_deadzone(H, d, K), 0.99270519960720, 1e-12);
  EXPECT_NEAR(printed, 2.80646785136592, 1e-12);  // what the printed t_c would claim
}

TEST(ClosedForm, RejectsInvalidArguments) {
  EXPECT_THROW(cf::zv_step_deadzone(0.0, 0.1, 0.0), Error);
  EXPECT_THROW(cf::zv_step_deadzone(1.0, -0.1, 0.0), Error);
  EXPECT_THROW(cf::zv_step_deadzone(1.0, 0.1, 1.0), Error);
  EXPECT_THROW(cf::rate_limited_zv_step_deadzone(1.0, 0.1, 0.5), Error);  // K < 1 - 2d/H
  EXPECT_THROW(cf::rate_limit_ratio(1.0, 0.1, 1.0), Error);               // K = 1: the unit ramp leaves nothing
  EXPECT_THROW(cf::zv_step_inverse_deadzone(1.0, 0.1, -1.5, 0.0), Error);
}

TEST(Predict, DispatchesToThePapersEquations) {
  Move mv;
  mv.mode = Mode(2.0);
  mv.command = PiecewiseLinear::step(1.0);
  mv.drive.deadzone = 0.3;
  const auto expect_eq = [](const Move& m, int eq) {
    const Prediction p = predict(m);
    ASSERT_TRUE(p.closed_form.has_value()) << eq;
    EXPECT_EQ(p.closed_form->equation, eq);
    EXPECT_NEAR(p.closed_form->value, p.r.magnitude(), 1e-9);
    EXPECT_NEAR(p.simulated, p.r.magnitude(), 1e-9);
  };
  expect_eq(mv, 12);
  mv.shaper = ShaperType::none;
  expect_eq(mv, 14);
  mv.drive.rate_limit = 2.0;
  expect_eq(mv, 18);
  mv.shaper = ShaperType::zv;
  expect_eq(mv, 20);
  EXPECT_NEAR(*predict(mv).ratio, *predict(mv).closed_form_ratio, 1e-9);
  mv.drive.rate_limit.reset();
  mv.drive.inverse = 0.33;
  expect_eq(mv, 26);
  mv.drive.deadzone = 0.0;
  expect_eq(mv, 28);
  mv.mode = Mode(2.0, 0.1);
  mv.drive.rate_limit = 2.0;
  EXPECT_FALSE(predict(mv).closed_form.has_value());  // damped + rate limit: not in the paper
  mv.command = PiecewiseLinear({{0.0, 0.5}, {0.0, 1.0}, {1.0, 1.0}, {1.0, 0.0}});  // not a step
  mv.drive.rate_limit.reset();
  EXPECT_FALSE(predict(mv).closed_form.has_value());
}

TEST(Predict, EpochTimestampsKeepFullPrecision) {
  // |R| does not depend on when the move starts: a step at t = 1e9 s or 1e15 s (a log with epoch
  // times) gives eq. (12) as at t = 0. Before, 7.5e-8 and 0.054 came out where eq. (12) says 0.
  for (const double t0 : {0.0, 1e9, 1.7e9, 1e15}) {
    for (const double d : {0.0, 0.25}) {
      Move mv;
      mv.mode = Mode::from_hz(0.25, 0.01);
      mv.command = PiecewiseLinear({{t0, 0.0}, {t0, 1.0}});
      mv.drive.deadzone = d;
      const Prediction p = predict(mv);
      const double eq12 = closed_form::zv_step_deadzone(1.0, d, 0.01);
      EXPECT_NEAR(p.r.magnitude(), eq12, 1e-12) << "t0 = " << t0 << ", d = " << d;
      EXPECT_NEAR(p.simulated, eq12, 1e-12) << "t0 = " << t0;
      EXPECT_GE(p.r.tf, t0);
    }
  }
}

TEST(Predict, TfIsWhenTheSignalReachingGSettles) {
  // A late change of the command that stays inside the dead-zone never reaches G: same t_f, same R.
  Move a;
  a.mode = Mode(2.0, 0.2);
  a.drive.deadzone = 0.5;
  a.command = PiecewiseLinear({{0.0, 1.0}, {5.0, 1.0}, {5.0, 0.2}});
  Move b = a;
  b.command = PiecewiseLinear({{0.0, 1.0}, {5.0, 1.0}, {5.0, 0.2}, {10.0, 0.2}, {10.0, 0.1}});
  const Prediction pa = predict(a);
  const Prediction pb = predict(b);
  EXPECT_EQ(pa.r.tf, pb.r.tf);
  EXPECT_NEAR(pa.r.magnitude(), pb.r.magnitude(), 1e-15);
  EXPECT_NEAR(pa.simulated, pa.r.magnitude(), 1e-9);
  // A rate-limited move that returns to rest (H = 0) still has an R-value; K and eq. (16) do not.
  b.command = PiecewiseLinear({{0.0, 1.0}, {5.0, 1.0}, {5.0, 0.0}});
  b.drive.rate_limit = 2.0;
  const Prediction pc = predict(b);
  EXPECT_FALSE(pc.K.has_value());
  EXPECT_NEAR(pc.simulated, pc.r.magnitude(), 1e-9);
  EXPECT_THROW(zv_shaper(Mode(1.0, 0.9999)), Error);  // A2 vanishes in double precision
}

// ---- Eqs. (11)-(12), (14), (26), (28) generalized to every shaper (docs/theory.md) ----
namespace {
// A shaper of every family of the registry (guarded: a family that does not design at this mode
// is skipped), ZV-D^n also at the orders beyond its own up to 4, plus custom sequences, positive
// and mixed-sign.
struct Family {
  std::string name;
  ShaperType type;
  unsigned order = 0;
};
std::vector<Family> every_family() {
  std::vector<Family> out;
  for (const ShaperFamily& f : shaper_families()) {
    out.push_back({std::string(f.name), f.type});
    for (unsigned n = f.order + 1; f.order == 1 && n <= 4; ++n)
      out.push_back({std::string(f.name) + std::to_string(n), f.type, n});
  }
  out.push_back({"custom+", ShaperType::custom});
  out.push_back({"custom+-", ShaperType::custom, 1});
  return out;
}

// Design mode: the plant's, or off by up to 30% in frequency and 0.1 in zeta.
Expected<Shaper> draw_shaper(const Family& f, const Mode& plant) {
  if (f.type == ShaperType::custom) {
    const int n = 1 + static_cast<int>(test::uniform(0.0, 6.0));
    std::vector<Impulse> imp;
    double t = test::uniform(0.0, 0.3);
    for (int i = 0; i < n; ++i) {
      imp.push_back({t, f.order == 0 ? test::uniform(0.05, 1.0) : test::uniform(-1.0, 1.0)});
      t += test::uniform(0.01, 2.0);
    }
    if (f.order == 0) {  // positive, unity gain
      double sum = 0.0;
      for (const Impulse& p : imp) sum += p.a;
      for (Impulse& p : imp) p.a /= sum;
    }
    return Shaper::make(std::move(imp));
  }
  const bool exact = test::uniform(0.0, 1.0) < 0.3;
  const double err = exact ? 0.0 : test::uniform(-0.3, 0.3);
  const double zeta = exact ? plant.zeta() : std::clamp(plant.zeta() + test::uniform(-0.1, 0.1), 0.0, 0.9);
  ShaperDesign design = find_shaper_family(f.type)->example;  // si: its band
  design.order = f.order;
  return design_shaper(f.type, Mode(plant.wn() * (1.0 + err), zeta), design);
}

// The exact R-value and the simulated residual of the chain, for one drive.
struct Exact {
  RValue r;
  double simulated;
};
Exact exact(const Shaper& s, const Mode& m, double H, const Drive& drive) {
  const PiecewiseLinear y = exact_output(drive_chain(drive), shape(PiecewiseLinear::step(H), s));
  const RValue r = r_value(y, m);
  const auto g = SecondOrderPlant::crane_payload(m);
  return {r, g.residual(simulate(g, y, r.tf), y.final_value()).amplitude / g.p_unit()};
}

void expect_same(const RValue& closed, const Exact& got, double H, const std::string& what) {
  ASSERT_NEAR(closed.R.real(), got.r.R.real(), 1e-12 * H) << what << ": Re R against the chain";
  ASSERT_NEAR(closed.R.imag(), got.r.R.imag(), 1e-12 * H) << what << ": Im R against the chain";
  if (closed.magnitude() != 0.0) { ASSERT_EQ(closed.tf, got.r.tf) << what << ": t_f"; }
  ASSERT_NEAR(closed.magnitude(), got.simulated, 1e-12 * H) << what << ": simulation";
}

// The explicit form of docs/theory.md for a positive shaper and H > 0: the first level that
// passes, k0, has L_k0 + c > 0 with c = d_m - d; then
// R = e^{-sigma t_n} [H V + c e^{lambda t_k0} + H sum_{k<k0} a_k (e^{lambda t_k0} - e^{lambda t_k})],
// V = sum a_k e^{lambda t_k} (the levels below k0 all reach G at t_k0, raised by c).
std::complex<double> explicit_positive(const Shaper& s, const Mode& m, double H, double c) {
  const auto& imp = s.impulses();
  double level = 0.0;
  std::size_t k0 = imp.size();
  for (std::size_t k = 0; k < imp.size() && k0 == imp.size(); ++k) {
    level += H * imp[k].a;
    if (level + c > 0.0) k0 = k;
  }
  if (k0 == imp.size()) return 0.0;
  const std::complex<double> at_k0 = std::exp(m.lambda() * imp[k0].t);
  std::complex<double> V = 0.0, late = 0.0;
  for (std::size_t k = 0; k < imp.size(); ++k) {
    const std::complex<double> w = std::exp(m.lambda() * imp[k].t);
    V += imp[k].a * w;
    if (k < k0) late += imp[k].a * (at_k0 - w);
  }
  return std::exp(-m.sigma() * imp.back().t) * (H * V + c * at_k0 + H * late);
}
}  // namespace

TEST(ClosedForm, GeneralizedEq12And28EveryShaperAgreeWithChainAndSimulation) {
  constexpr int kPerFamily = 300;
  const std::vector<Family> families = every_family();
  ASSERT_EQ(families.size(), shaper_families().size() + 5);  // zvd at orders 2, 3, 4; two custom
  for (const Family& f : families) {
    int ran = 0;
    double worst_chain = 0.0, worst_sim = 0.0, worst_explicit = 0.0;  // relative to |H|
    for (int i = 0; i < kPerFamily; ++i) {
      const Mode m = test::random_mode();
      const Expected<Shaper> s = draw_shaper(f, m);
      const double H = (test::uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * test::uniform(0.1, 10.0);
      const double h = std::abs(H);
      const double d = test::uniform(0.0, 1.5 * h);
      const double dm = test::uniform(0.0, 2.0 * h);
      if (!s) continue;  // a family being implemented, or this design mode is outside its range
      ++ran;
      const std::string what = f.name + " #" + std::to_string(i);
      const RValue dz = cf::shaped_step_deadzone(*s, m, H, d);
      const RValue inv = cf::shaped_step_inverse_deadzone(*s, m, H, d, dm);
      const Exact dz_chain = exact(*s, m, H, Drive{.deadzone = d});
      const Exact inv_chain = exact(*s, m, H, Drive{.inverse = dm, .deadzone = d});
      expect_same(dz, dz_chain, h, what + " eq. (12)g");
      expect_same(inv, inv_chain, h, what + " eq. (28)g");
      worst_chain = std::max({worst_chain, std::abs(dz.R - dz_chain.r.R) / h, std::abs(inv.R - inv_chain.r.R) / h});
      worst_sim = std::max({worst_sim, std::abs(dz.magnitude() - dz_chain.simulated) / h,
                            std::abs(inv.magnitude() - inv_chain.simulated) / h});
      // d_m = 0 is no inverse at all; a step of -H has R of the step of H, negated (odd maps).
      ASSERT_EQ(cf::shaped_step_inverse_deadzone(*s, m, H, d, 0.0).R, dz.R);
      ASSERT_EQ(cf::shaped_step_deadzone(*s, m, -H, d).R, -dz.R);
      bool positive = true;
      for (const Impulse& p : s->impulses()) positive = positive && p.a > 0.0;
      if (positive) {  // the explicit branch form of the derivation (H > 0 by oddness)
        const double e1 = std::abs(explicit_positive(*s, m, h, -d) - cf::shaped_step_deadzone(*s, m, h, d).R);
        const double e2 =
            std::abs(explicit_positive(*s, m, h, dm - d) - cf::shaped_step_inverse_deadzone(*s, m, h, d, dm).R);
        ASSERT_LT(e1, 1e-12 * h) << what;
        ASSERT_LT(e2, 1e-12 * h) << what;
        worst_explicit = std::max({worst_explicit, e1 / h, e2 / h});
      }
    }
    // The closed forms design for every damping the draw makes (zeta <= 0.9); the solved ones not.
    const bool designs_today = f.type == ShaperType::custom || find_shaper_family(f.type)->zeta_max == 1.0;
    if (designs_today) { EXPECT_EQ(ran, kPerFamily) << f.name; }
    std::printf("  %-9s %3d/%d designed; max error/|H|: chain %.1e, simulation %.1e, explicit form %.1e\n",
                f.name.c_str(), ran, kPerFamily, worst_chain, worst_sim, worst_explicit);
  }
}

TEST(ClosedForm, GeneralizedFormsReproduceThePapersOwn) {
  for (int i = 0; i < kPoints; ++i) {
    const auto [zeta, m, H, d] = draw();
    const double dm = test::uniform(0.0, 2.0 * H);
    const Shaper zv = zv_shaper(m);
    ASSERT_NEAR(cf::shaped_step_deadzone(zv, m, H, d).magnitude(), cf::zv_step_deadzone(H, d, zeta), 1e-12 * H);
    ASSERT_NEAR(cf::shaped_step_inverse_deadzone(zv, m, H, d, dm).magnitude(),
                cf::zv_step_inverse_deadzone_abs(H, dm - d, zeta), 1e-12 * H);
    if (d > 0.0) {
      ASSERT_NEAR(cf::shaped_step_inverse_deadzone(zv, m, H, d, dm).magnitude(),
                  cf::zv_step_inverse_deadzone(H, d, (dm - d) / d, zeta), 1e-12 * H);
    }
    // Eq. (14): no shaper is one unit impulse at 0; t_f = 0.
    const RValue one = cf::shaped_step_deadzone(Shaper(), m, H, d);
    ASSERT_NEAR(one.magnitude(), cf::step_deadzone(H, d), 1e-12 * H);
    ASSERT_EQ(one.tf, 0.0);
    ASSERT_NEAR(cf::shaped_step_inverse_deadzone(Shaper(), m, H, d, dm).magnitude(), std::max(H + dm - d, 0.0),
                1e-12 * H);
  }
  // The branch structure of eq. (12): d < A1 H leaves d e^{-x}, t_f = t2; d >= H leaves nothing.
  const Mode m(2.0, 0.3);
  const Shaper zv = zv_shaper(m);
  const double t2 = zv.impulses()[1].t;
  EXPECT_EQ(cf::shaped_step_deadzone(zv, m, 1.0, 0.2).tf, t2);
  EXPECT_EQ(cf::shaped_step_deadzone(zv, m, 1.0, 1.0).R, std::complex<double>(0.0, 0.0));
  EXPECT_NEAR(cf::shaped_step_deadzone(zv, m, 1.0, 0.0).magnitude(), 0.0, 1e-15);  // ZV alone: no residual
}

TEST(ClosedForm, GeneralizedFormsKeepALevelOfZeroAtZero) {
  // Mixed signs: levels H, 0, H (UM-ZV's amplitudes). The inverse dead-zone maps the level 0 to 0
  // (eq. 25), not to +-(d_m - d): with d_m > d the signal drops back to 0 and rises again.
  const Mode m(1.0);
  const Shaper s({{0.0, 1.0}, {1.0, -1.0}, {2.0, 1.0}});
  const double H = 1.0, d = 0.2, dm = 0.5;
  const RValue r = cf::shaped_step_inverse_deadzone(s, m, H, d, dm);
  const std::complex<double> j{0.0, 1.0};
  const double top = H + dm - d;
  EXPECT_NEAR(std::abs(r.R - top * (1.0 - std::exp(j * 1.0) + std::exp(j * 2.0))), 0.0, 1e-15);
  EXPECT_EQ(r.tf, 2.0);
  expect_same(r, exact(s, m, H, Drive{.inverse = dm, .deadzone = d}), H, "levels H, 0, H");
  // Non-finite or out-of-range arguments are refused.
  EXPECT_THROW(cf::shaped_step_deadzone(s, m, std::nan(""), d), Error);
  EXPECT_THROW(cf::shaped_step_deadzone(s, m, H, -0.1), Error);
  EXPECT_THROW(cf::shaped_step_inverse_deadzone(s, m, H, d, -0.1), Error);
  EXPECT_THROW(cf::shaped_step_inverse_deadzone(s, m, H, d, 1e200), Error);
  EXPECT_EQ(cf::shaped_step_deadzone(s, m, 0.0, d).R, std::complex<double>(0.0, 0.0));
}

TEST(Predict, GeneralizesTheClosedFormToAnyShaperOfASingleStep) {
  Move mv;
  mv.mode = Mode(2.0, 0.1);
  mv.command = PiecewiseLinear::step(1.5);
  mv.drive.deadzone = 0.3;
  const auto expect_gen = [](const Move& m, int eq) {
    const Prediction p = predict(m);
    ASSERT_TRUE(p.closed_form.has_value()) << eq;
    EXPECT_EQ(p.closed_form->equation, eq);
    EXPECT_TRUE(p.closed_form->generalized);
    EXPECT_NEAR(p.closed_form->value, p.r.magnitude(), 1e-12);
    EXPECT_NEAR(p.simulated, p.r.magnitude(), 1e-9);
  };
  mv.shaper = ShaperSpec(ShaperType::zvd);
  expect_gen(mv, 12);
  mv.shaper = ShaperSpec(ShaperType::zv);
  mv.shaper.modes = {Mode(2.4, 0.1)};  // a ZV for another frequency: the form uses the plant's mode
  expect_gen(mv, 12);
  mv.drive.inverse = 0.25;
  expect_gen(mv, 28);
  mv.shaper = ShaperType::none;  // the paper has no unshaped inverse dead-zone
  expect_gen(mv, 28);
  mv.shaper = ShaperSpec(ShaperType::custom);
  mv.shaper.impulses = {{0.0, 0.7}, {0.4, -0.2}, {1.1, 0.5}};
  expect_gen(mv, 28);
  mv.command = PiecewiseLinear::step(-1.5, 3.0);  // sign and start time do not matter
  expect_gen(mv, 28);
  // The paper's own cases keep their labels and values.
  mv.shaper = ShaperType::zv;
  const Prediction p = predict(mv);
  EXPECT_EQ(p.closed_form->equation, 26);
  EXPECT_FALSE(p.closed_form->generalized);
  mv.drive.rate_limit = 2.0;  // rate limited: no generalized form
  mv.shaper = ShaperSpec(ShaperType::zvd);
  EXPECT_FALSE(predict(mv).closed_form.has_value());
}

TEST(ClosedForm, UmZvAtItsModePassesAnyDeadZoneWithoutVibration) {
  // Levels H, 0, H become H + D, 0, H + D (D = d_m - d, eq. 25 keeps 0 at 0): the same staircase
  // scaled, so UM-ZV's zero at its design mode survives every dead-zone and inverse (docs/theory.md).
  int ran = 0;
  for (int i = 0; i < kPoints; ++i) {
    const Mode m = test::random_mode(0.8);
    const double H = test::uniform(0.1, 10.0);
    const double d = test::uniform(0.0, 1.5 * H);
    const double dm = test::uniform(0.0, 2.0 * H);
    const Expected<Shaper> s = design_shaper(ShaperType::um_zv, m);
    if (!s) continue;  // being implemented, or zeta past its range
    ++ran;
    // The scaled staircase leaves (H + D) times the shaper's own residual (gain 1), ~0 by design.
    const double expected = std::max(H + dm - d, 0.0) * residual_vibration(*s, m);
    ASSERT_LT(residual_vibration(*s, m), 1e-9);
    ASSERT_NEAR(cf::shaped_step_inverse_deadzone(*s, m, H, d, dm).magnitude(), expected, 1e-12 * H);
    ASSERT_NEAR(exact(*s, m, H, Drive{.inverse = dm, .deadzone = d}).simulated, expected, 1e-12 * H);
  }
  std::printf("  um_zv designed at %d of %d modes\n", ran, kPoints);
}

// ---- The drive beyond the paper: an asymmetric dead-zone, saturation, backlash ----

TEST(Predict, ZvStepThroughAnAsymmetricDeadZoneIsEq12WithTheSidesWidth) {
  // A ZV step of H (either sign) only ever meets the side of its sign: its levels A1 H and H are
  // both of that sign. So eq. (12) holds with d = d_pos for H > 0 and d = d_neg for H < 0, the
  // independent value here; predict's generalized form, its exact R-value and the simulation of
  // the plant must all give it.
  double worst = 0.0;
  int both_regimes[3] = {0, 0, 0};
  for (int i = 0; i < 300; ++i) {
    Move mv;
    mv.mode = test::random_mode(0.5);
    const double H = (i % 2 ? -1.0 : 1.0) * test::uniform(0.2, 3.0);
    mv.command = PiecewiseLinear::step(H, test::uniform(0.0, 2.0));
    mv.drive.deadzone = test::uniform(0.0, 1.2 * std::abs(H));
    mv.drive.deadzone_negative = test::uniform(0.0, 1.2 * std::abs(H));
    const double side = H > 0 ? *mv.drive.deadzone : *mv.drive.deadzone_negative;
    const double expected = closed_form::zv_step_deadzone(std::abs(H), side, mv.mode.zeta());
    const double A1 =
        1.0 / (1.0 + std::exp(-std::numbers::pi * mv.mode.zeta() / std::sqrt(1.0 - mv.mode.zeta() * mv.mode.zeta())));
    ++both_regimes[side < A1 * std::abs(H) ? 0 : side < std::abs(H) ? 1 : 2];
    const Prediction p = predict(mv);
    ASSERT_TRUE(p.closed_form.has_value());
    EXPECT_EQ(p.closed_form->equation, 12);
    EXPECT_TRUE(p.closed_form->generalized);
    ASSERT_NEAR(p.closed_form->value, expected, 1e-12 * std::abs(H)) << i;
    ASSERT_NEAR(p.r.magnitude(), expected, 1e-9 * std::abs(H)) << i;
    ASSERT_NEAR(p.simulated, expected, 1e-9 * std::abs(H)) << i;
    worst = std::max({worst, std::abs(p.r.magnitude() - expected), std::abs(p.simulated - expected)});
  }
  std::printf("asymmetric dead-zone, ZV step: worst |R| vs eq. 12 of its side %.3g\n", worst);
  for (int n : both_regimes) EXPECT_GT(n, 20);  // d < A1 H, A1 H <= d < H, d >= H all met
}

TEST(Predict, AnyShaperThroughAnAsymmetricDeadZoneLevelByLevel) {
  // A shaper with impulses of both signs crosses zero, so its staircase meets both sides: the
  // levels L_k through 0 on [-d_neg, d_pos], L - d_pos above, L + d_neg below, computed here
  // independently, give the jumps D_k of R = sum D_k e^{sigma (t_k - t_f)} e^{i wd t_k}.
  const Mode m(2.0, 0.05);
  const std::vector<Impulse> imp = {{0.0, 0.9}, {0.3, -1.2}, {0.8, 0.6}, {1.4, 0.7}};
  for (int i = 0; i < 200; ++i) {
    Move mv;
    mv.mode = m;
    mv.shaper = ShaperSpec(ShaperType::custom);
    mv.shaper.impulses = imp;
    const double H = (i % 2 ? -1.0 : 1.0) * test::uniform(0.5, 2.0);
    mv.command = PiecewiseLinear::step(H);
    const double dp = test::uniform(0.0, 1.0), dn = test::uniform(0.0, 1.0);
    mv.drive.deadzone = dp;
    mv.drive.deadzone_negative = dn;
    std::complex<double> R = 0.0;
    double level = 0.0, out = 0.0, tf = 0.0;
    std::vector<std::pair<double, double>> jumps;
    for (const Impulse& p : imp) {
      level += H * p.a;
      const double f = level > dp ? level - dp : level < -dn ? level + dn : 0.0;
      if (f != out) jumps.push_back({p.t, f - out}), tf = p.t;
      out = f;
    }
    for (const auto& [t, D] : jumps) R += D * std::polar(std::exp(m.sigma() * (t - tf)), m.wd() * t);
    const Prediction p = predict(mv);
    ASSERT_TRUE(p.closed_form.has_value());
    ASSERT_NEAR(p.closed_form->value, std::abs(R), 1e-12) << i;
    ASSERT_NEAR(p.r.magnitude(), std::abs(R), 1e-9 * std::abs(H)) << i;
    ASSERT_NEAR(p.simulated, std::abs(R), 1e-9 * std::abs(H)) << i;
  }
}

TEST(Predict, SaturationAndBacklashRValueAgreesWithThePlantSimulation) {
  // The R-value of the exact signal against the exact simulation of G, on steps and random
  // commands, with and without a rate limit; without one, a step's generalized form too.
  double worst = 0.0;
  int with_form = 0;
  for (int i = 0; i < 240; ++i) {
    Move mv;
    mv.mode = test::random_mode(0.3);
    const ShaperType types[] = {ShaperType::zv, ShaperType::zvd, ShaperType::ei, ShaperType::none};
    mv.shaper = ShaperSpec(types[i % 4]);
    const bool step = i % 3 != 0;
    const double H = step ? (i % 2 ? -1.0 : 1.0) * test::uniform(0.5, 2.5) : 0.0;
    mv.command = step ? PiecewiseLinear::step(H) : test::random_command(5);
    const double scale = step ? std::abs(H) : 2.0;
    if (i % 4 != 1) mv.drive.saturation = test::uniform(0.2, 2.0);
    if (i % 4 != 2) mv.drive.backlash = test::uniform(0.0, 0.5);
    if (i % 5 < 2) mv.drive.deadzone = test::uniform(0.0, 0.4);
    if (i % 5 == 1) mv.drive.deadzone_negative = test::uniform(0.0, 0.4);
    if (i % 7 < 2) mv.drive.inverse = test::uniform(0.0, 0.4);
    if (i % 2 == 0) mv.drive.rate_limit = test::uniform(0.5, 5.0);
    const Prediction p = predict(mv);
    ASSERT_NEAR(p.r.magnitude(), p.simulated, 1e-9 * scale) << i;
    worst = std::max(worst, std::abs(p.r.magnitude() - p.simulated) / scale);
    if (step && !mv.drive.rate_limit) {
      ASSERT_TRUE(p.closed_form.has_value()) << i;
      ASSERT_TRUE(p.closed_form->generalized);
      ASSERT_NEAR(p.closed_form->value, p.r.magnitude(), 1e-12 * scale) << i;
      ++with_form;
    } else {
      ASSERT_FALSE(p.closed_form.has_value()) << i;  // no form for a rate-limited or general command
    }
    // The signal never leaves the speed limit, and never ends farther than b from the step.
    if (mv.drive.saturation) {
      for (const Knot& k : p.signal.knots()) ASSERT_LE(std::abs(k.y), *mv.drive.saturation * (1.0 + 1e-15)) << i;
    }
  }
  std::printf("saturation/backlash: worst |R| - simulated %.3g of H\n", worst);
  EXPECT_GT(with_form, 40);
}

TEST(ClosedForm, ShapedStepDriveBacklashKeepsItsStateFromLevelToLevel) {
  // ZV levels A1 H then H through backlash b alone: y1 = A1 H - b (if A1 H > b), y2 = H - b:
  // jumps A1 H - b and A2 H, so |R| = b K with K = e^{-pi zeta/sqrt(1 - zeta^2)} (eq. 12's form,
  // a backlash on a first monotone move being a dead-zone of the same width).
  const Mode m(3.0, 0.1);
  const Shaper zv = zv_shaper(m);
  for (double b : {0.0, 0.1, 0.3}) {
    const RValue r = closed_form::shaped_step_drive(zv, m, 1.0, {.backlash = b});
    EXPECT_NEAR(r.magnitude(), closed_form::zv_step_deadzone(1.0, b, 0.1), 1e-15) << b;
  }
  // Up and back down: a shaper whose staircase returns by less than 2b leaves the output held.
  const Shaper back({{0.0, 1.0}, {0.5, -0.3}, {1.0, 0.3}});
  const RValue held = closed_form::shaped_step_drive(back, m, 1.0, {.backlash = 0.2});
  EXPECT_NEAR(held.magnitude(), 0.8, 1e-15);  // one jump to 0.8 at t = 0, then nothing moves
  EXPECT_EQ(held.tf, 0.0);
  EXPECT_THROW(closed_form::shaped_step_drive(zv, m, 1.0, {.rate_limit = 1.0}), Error);
  EXPECT_THROW(closed_form::shaped_step_drive(zv, m, 1.0, {.backlash = -1.0}), Error);
}
