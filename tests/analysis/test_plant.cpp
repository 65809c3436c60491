#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/plant.hpp"
#include "support.hpp"

using namespace posicast;

namespace {
// Closed-form unit-step response of G = (b1 s + b0)/(s^2 + 2 sigma s + wn^2).
double step_response(const Mode& m, double b1, double b0, double t) {
  const double w2 = m.wn() * m.wn();
  const double sg = m.sigma();
  const double wd = m.wd();
  // y = b0/w2 (1 - e^{-sg t}(cos + sg/wd sin)) + b1 e^{-sg t} sin(wd t)/wd
  const double e = std::exp(-sg * t);
  return b0 / w2 * (1.0 - e * (std::cos(wd * t) + sg / wd * std::sin(wd * t))) + b1 * e * std::sin(wd * t) / wd;
}
}  // namespace

TEST(Plant, StepResponseMatchesClosedForm) {
  for (int i = 0; i < 200; ++i) {
    const Mode m = test::random_mode();
    const auto g = SecondOrderPlant::crane_payload(m);
    const double t0 = test::uniform(0.0, 1.0);
    std::vector<double> times;
    for (int k = 0; k < 20; ++k) times.push_back(t0 + 0.3 * k);
    const auto y = response(g, PiecewiseLinear::step(2.0, t0), times);
    for (int k = 0; k < 20; ++k)
      ASSERT_NEAR(y[k], 2.0 * step_response(m, 2.0 * m.sigma(), m.wn() * m.wn(), 0.3 * k), 1e-12);
  }
}

TEST(Plant, PUnitIsWnOverWd) {
  for (int i = 0; i < 100; ++i) {
    const Mode m = test::random_mode();
    EXPECT_NEAR(SecondOrderPlant::crane_payload(m).p_unit(), m.wn() / m.wd(), 1e-12);
    EXPECT_NEAR(SecondOrderPlant::oscillator(m).p_unit(), m.wn() / m.wd(), 1e-12);
  }
}

TEST(Plant, ResidualOverPUnitIsTheRValueEq8) {
  // Eq. (8): residual amplitude at t_f / P_unit = |R|, for any command and either plant.
  for (int i = 0; i < 1000; ++i) {
    const Mode m = test::random_mode();
    const PiecewiseLinear x = test::random_command();
    const RValue r = r_value(x, m);
    for (const auto& g : {SecondOrderPlant::crane_payload(m), SecondOrderPlant::oscillator(m)}) {
      const Residual res = g.residual(simulate(g, x, r.tf), x.final_value());
      ASSERT_NEAR(res.amplitude / g.p_unit(), r.magnitude(), 1e-12 * (1.0 + std::abs(x.final_value())))
          << i;  // measured 8.4e-15
    }
  }
}

TEST(Plant, ResidualDescribesTheFreeOscillation) {
  const Mode m(2.0, 0.1);
  const auto g = SecondOrderPlant::crane_payload(m);
  const PiecewiseLinear x({{0.0, 0.0}, {0.4, 1.0}});
  const PlantState s = simulate(g, x, 1.0);
  const Residual r = g.residual(s, 1.0);
  for (double tau : {0.0, 0.3, 1.1, 2.5}) {
    const double y = g.output(simulate(g, x, 1.0 + tau));
    ASSERT_NEAR(y - 1.0, r.amplitude * std::exp(-m.sigma() * tau) * std::cos(m.wd() * tau + r.phase), 1e-12);
  }
}

TEST(Plant, StreamIsExactForHeldInput) {
  const Mode m(4.0, 0.05);
  const auto g = SecondOrderPlant::crane_payload(m);
  const double dt = 0.002;
  std::vector<double> t;
  std::vector<double> u;
  for (int k = 0; k < 3000; ++k) {
    t.push_back(k * dt);
    u.push_back(k < 1500 ? std::floor(k / 250.0) * 0.2 : 0.3);
  }
  const auto exact = response(g, PiecewiseLinear::from_samples(t, u, Interp::hold), t);
  PlantStream s(g, dt);
  for (std::size_t k = 0; k < t.size(); ++k) ASSERT_NEAR(s.step(u[k]), exact[k], 1e-11) << k;
}

TEST(Plant, StreamIsTheTextbookDiscretizationForAnyNumeratorAndStep) {
  // PlantStream runs (z1, z2) = (c~ x, c~ (Phi - I) x); the textbook x <- x + (Phi - I) x + Gamma u,
  // y = c x, run here in long double from the same rounded coefficients, must give the same
  // outputs, and state() the same x (to its conditioning: state() inverts z = T x), for numerators
  // of any sign and scale (1e-200 and 1e200 included) and steps from 1e4 samples per period down
  // to heavily damped plants sampled far below their frequency.
  for (int i = 0; i < 120; ++i) {
    const Mode m = test::random_mode(0.95);
    double b1 = test::uniform(-3.0, 3.0), b0 = test::uniform(-3.0, 3.0);
    if (i % 10 == 0) b1 = 0.0;
    const double scale = i % 7 == 0 ? 1e-200 : i % 7 == 1 ? 1e200 : 1.0;
    const SecondOrderPlant g = SecondOrderPlant::make(m, b1 * scale, b0 * scale).value();
    const double dt = std::pow(10.0, test::uniform(-4.0, 0.5)) / m.wn();  // wn dt up to 3.16: both forms
    const PlantStream::Coefficients k = PlantStream::coefficients(g, dt).value();
    PlantStream s(g, dt);
    long double x1 = 0, x2 = 0, peak = 0, u = 0;
    double worst = 0.0, worst_exact = 0.0;
    PlantState xa{};  // and the exact plant (SecondOrderPlant::advance, the analysis's closed form), not
                      // these coefficients: a wrong Phi - I or Gamma would pass the comparison above
    for (int n = 0; n < 2000; ++n) {
      if (n % 150 == 0) u = test::uniform(-1.0, 1.0);
      const long double want = k.c[0] * x1 + k.c[1] * x2;
      const double got = s.step(static_cast<double>(u));
      peak = std::max(peak, std::abs(want));
      worst = std::max(worst, static_cast<double>(std::abs(got - want)));
      worst_exact = std::max(worst_exact, std::abs(got - g.output(xa)));
      xa = g.advance(xa, dt, static_cast<double>(u), 0.0);
      const long double n1 = x1 + (k.d[0][0] * x1 + k.d[0][1] * x2 + k.gamma[0] * u);
      x2 = x2 + (k.d[1][0] * x1 + k.d[1][1] * x2 + k.gamma[1] * u);
      x1 = n1;
    }
    ASSERT_LE(worst, 1e-11 * static_cast<double>(peak)) << "plant " << i << ", wn dt = " << m.wn() * dt;
    ASSERT_LE(worst_exact, 1e-10 * static_cast<double>(peak))
        << "plant " << i << ", wn dt = " << m.wn() * dt;  // measured 6.5e-12
    // state(): x recovered from z, measured as the check in fuzz_streams does (x1 wn^2, x2 wn)
    const PlantState x = s.state();
    const double w = m.wn(), kappa = 1.0 / std::abs(std::sin(m.wd() * dt)) + std::exp(m.sigma() * dt);
    const double err =
        std::max(std::abs(x.x1 - static_cast<double>(x1)) * w * w, std::abs(x.x2 - static_cast<double>(x2)) * w);
    const double size = std::max(std::abs(static_cast<double>(x1)) * w * w, std::abs(static_cast<double>(x2)) * w);
    ASSERT_LE(err, 1e-11 * kappa * size) << "plant " << i << ", wn dt = " << w * dt;
  }
}

TEST(Plant, StreamStaysExactNearTwoSamplesAPeriod) {
  // Where cos(wd dt) < 0 the poles are near -1 and the stream runs on Phi + I: within 1e-11 of the
  // exact propagation (SecondOrderPlant::advance) up to 1e-7 from pi, where Phi - I's trace and
  // determinant (a nearly double root) lost 3.5e-8 (found by review).
  for (const double wdt : {2.0, 3.0, 3.141592653589793 - 1e-3, 3.141592653589793 - 1e-5, 3.141592653589793 - 1e-7})
    for (const double zeta : {0.0, 1e-3}) {
      const Mode m = Mode::make(1.0, zeta).value();
      const auto g = SecondOrderPlant::crane_payload(m);
      const double dt = wdt / m.wd();
      PlantStream s(g, dt);
      PlantState x{};
      double worst = 0.0, peak = 0.0;
      for (int n = 0; n < 100'000; ++n) {
        const double u = (n / 37) % 2 ? 1.0 : -0.5;
        const double want = g.output(x);
        worst = std::max(worst, std::abs(s.step(u) - want));
        peak = std::max(peak, std::abs(want));
        x = g.advance(x, dt, u, 0.0);
      }
      EXPECT_LE(worst, 1e-11 * peak) << "wd dt = " << wdt << ", zeta = " << zeta;
    }
}

TEST(Plant, ANumeratorOfZeroIsRefused) {
  const Mode m(3.0, 0.1);
  EXPECT_EQ(SecondOrderPlant::make(m, 0.0, 0.0).status(), Status::bad_plant_numerator);
  EXPECT_EQ(SecondOrderPlant::make(m, -0.0, 0.0).status(), Status::bad_plant_numerator);
  EXPECT_TRUE(SecondOrderPlant::make(m, 0.0, 1e-300).ok());
  EXPECT_TRUE(SecondOrderPlant::make(m, 1e-300, 0.0).ok());
}

TEST(Plant, StreamStaysExactOver1e9Samples) {
  // An undamped plant ringing for 10^9 samples (11.6 days at 1 kHz): no drift of amplitude or
  // phase beyond its coefficients' rounding. A phase error d shows in the output as d sin(wn t),
  // nothing at whole periods, so the output is checked over the whole last period, against
  // 1 - cos(wn t) in long double (in double, wn t alone would carry 2e-10 of rounding at 10^6 s).
  // Measured: 5.7e-11 at 10^9 samples (growing as the samples: 5.7e-12 at 10^8), the textbook
  // increment form the same, Phi rounded to double 2.7e-8 (bench/plant_drift: DF2T 1.5e-5).
  const Mode m(2.0 * 3.141592653589793 * 0.5);
  const auto g = SecondOrderPlant::crane_payload(m);
  const double dt = 1e-3;
  const long period = 2000;
#if defined(__SANITIZE_ADDRESS__)
  const long n = 100'000'000;  // the instrumented build is ten times slower
#else
  const long n = 1'000'000'000;
#endif
  PlantStream s(g, dt);
  const double kick = s.step(1.0);  // a unit step: the output rings between 0 and 2 for ever
  EXPECT_EQ(kick, 0.0);
  for (long k = 1; k < n - period; ++k) s.step(1.0);
  double worst = 0.0;
  for (long k = n - period; k < n; ++k) {
    const long double t = static_cast<long double>(k) * static_cast<long double>(dt);
    const long double exact = 1.0L - std::cos(static_cast<long double>(m.wn()) * t);
    worst = std::max(worst, static_cast<double>(std::abs(static_cast<long double>(s.step(1.0)) - exact)));
  }
  EXPECT_LE(worst, 2e-10 * static_cast<double>(n) / 1e9);
  const PlantState exact = g.advance({}, static_cast<double>(n) * dt, 1.0, 0.0);
  EXPECT_NEAR(g.residual(s.state(), 1.0).amplitude, g.residual(exact, 1.0).amplitude, 1e-9);
}
