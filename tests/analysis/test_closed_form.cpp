// Every closed form of the paper against the exact R-value of the actual command chain and
// against the exact time-domain simulation of G (eq. 15), at >= 1000 random points each.
#include <cmath>
#include <complex>
#include <numbers>

#include <gtest/gtest.h>

#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/analysis/predict.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper.hpp"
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
  const auto g = SecondOrderPlant::crane_payload(m);
  const double sim = g.residual(simulate(g, y, r.tf), y.final_value()).amplitude / g.p_unit();
  return {r.magnitude(), sim};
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

void expect_agree(double closed, const Measured& got, double H, const char* what) {
  ASSERT_NEAR(got.r, closed, 1e-9 * H) << what << ": numeric R-value";
  ASSERT_NEAR(got.simulated, closed, 1e-9 * H) << what << ": simulation";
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
    if (unit > 1e-3 * H) ASSERT_NEAR(got.r / unit, cf::rate_limit_ratio(H, d, K), 1e-9 * H / unit);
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
    const double dm = d * (1.0 + E);  // eq. (27)
    const Chain drive({InverseDeadZone(dm), DeadZone(d)});  // Fig. 12
    const auto got = measure(exact_output(drive, zv_step(H, m)), m);
    expect_agree(cf::zv_step_inverse_deadzone(H, d, E, zeta), got, H, "eq. (26)");
    ASSERT_NEAR(cf::zv_step_inverse_deadzone_abs(H, dm - d, zeta), cf::zv_step_inverse_deadzone(H, d, E, zeta), 1e-12 * H);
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
  EXPECT_THROW(cf::rate_limit_ratio(1.0, 0.1, 1.0), Error);  // K = 1: the unit ramp leaves nothing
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
