#include <cmath>

#include <gtest/gtest.h>

#include "posicast/rt/status.hpp"
#include "posicast/sim/ode.hpp"

using namespace posicast;

TEST(DormandPrince, HarmonicOscillatorToItsTolerance) {
  // y'' = -w^2 y over 20 periods: the global error stays near the requested tolerance.
  const double w = 3.0;
  DormandPrince ode(2, {1e-10, 1e-12, 1e-3, 0.05, 1000000});
  double y[2] = {1.0, 0.0};
  const DormandPrince::Rhs f = [w](double, const double* s, double* ds) {
    ds[0] = s[1];
    ds[1] = -w * w * s[0];
  };
  double t = 0.0;
  for (int k = 1; k <= 200; ++k) {  // many short calls, as the crane makes them
    const double t1 = k * 0.2;
    ode.integrate(f, t, t1, y);
    t = t1;
    ASSERT_NEAR(y[0], std::cos(w * t), 2e-8) << t;
    ASSERT_NEAR(y[1], -w * std::sin(w * t), 6e-8) << t;
  }
  EXPECT_GT(ode.stats().accepted, 200u);
}

TEST(DormandPrince, ErrorShrinksWithTolerance) {
  const DormandPrince::Rhs f = [](double t, const double* s, double* ds) { ds[0] = -2.0 * t * s[0]; };
  double errs[2];
  const double tols[2] = {1e-6, 1e-10};
  for (int i = 0; i < 2; ++i) {
    DormandPrince ode(1, {tols[i], tols[i] * 1e-2, 1e-2, 0.5, 100000});
    double y = 1.0;
    ode.integrate(f, 0.0, 2.0, &y);
    errs[i] = std::abs(y - std::exp(-4.0));
  }
  EXPECT_LT(errs[0], 1e-6);
  EXPECT_LT(errs[1], 1e-10);
  EXPECT_LT(errs[1], errs[0] / 100.0);
}

TEST(DormandPrince, RejectsBadInput) {
  EXPECT_THROW(DormandPrince(1, {0.0}), Error);
  DormandPrince ode(1);
  double y = 1.0;
  const DormandPrince::Rhs f = [](double t, const double* s, double* ds) { ds[0] = t < 0.5 ? s[0] : NAN; };
  EXPECT_THROW(ode.integrate(f, 1.0, 0.0, &y), Error);
  EXPECT_THROW(ode.integrate(f, 0.0, 2.0, &y), Error);  // the right-hand side turns NaN
}

// The step cap ends any integration with a message saying how far it got; steps of at least 16
// ulps of t let an integration at t = 1e15 advance (a step of 1e-3 s would leave t where it was
// until the step cap), and one whose accuracy needs a finer step stops with the reason.
TEST(DormandPrince, EndsAtAnyScale) {
  OdeOptions o;
  o.max_steps = 10;
  DormandPrince capped(1, o);
  double y = 1.0;
  const auto decay = [](double, const double* s, double* ds) { ds[0] = -s[0]; };
  try {
    capped.integrate(decay, 0.0, 1e6, &y);
    ADD_FAILURE() << "no refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ODE: more than 10 steps from t = 0 to 1e+06 s"), std::string::npos)
        << e.what();
  }
  DormandPrince late(1);
  y = 1.0;
  late.integrate([](double, const double*, double* ds) { ds[0] = 1.0; }, 1e15, 1e15 + 1000.0, &y);
  EXPECT_NEAR(y, 1001.0, 1e-9);  // a constant rate, in steps of 2 s
  EXPECT_LE(late.stats().accepted, 500u);
  y = 1.0;
  EXPECT_THROW(DormandPrince(1).integrate(decay, 1e15, 1e15 + 1000.0, &y), Error);  // needs steps < 10 s
}
