#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/status.hpp"
#include "support.hpp"

using namespace posicast;
using cplx = std::complex<double>;

TEST(RValue, UnitStepIsOne) {
  for (int i = 0; i < 100; ++i) {
    const Mode m = test::random_mode();
    const RValue r = r_value(PiecewiseLinear::step(1.0), m);
    EXPECT_NEAR(r.magnitude(), 1.0, 1e-15);
    EXPECT_EQ(r.tf, 0.0);
    // A later t_f sees the oscillation decayed (eq. 7's e^{-sigma t_f}).
    EXPECT_NEAR(r_value(PiecewiseLinear::step(1.0), m, 2.0).magnitude(), std::exp(-2.0 * m.sigma()), 1e-15);
  }
  EXPECT_THROW(r_value(PiecewiseLinear::step(1.0, 1.0), Mode(1.0), 0.5), Error);
}

TEST(RValue, ZvShapedStepLeavesNoVibration) {
  for (int i = 0; i < 1000; ++i) {
    const Mode m = test::random_mode();
    const double H = test::uniform(0.1, 10.0);
    EXPECT_LE(r_value(shape(PiecewiseLinear::step(H), zv_shaper(m)), m).magnitude(), 1e-12 * H);
  }
}

TEST(RValue, RampMatchesItsIntegral) {
  // Ramp from 0 to H over [0, h]: R = e^{-sigma h} H (e^{lambda h} - 1)/(lambda h).
  for (int i = 0; i < 500; ++i) {
    const Mode m = test::random_mode();
    const double h = std::pow(10.0, test::uniform(-9.0, 1.0));  // down to near-jumps
    const double H = test::uniform(0.1, 3.0);
    const cplx lh = m.lambda() * h;
    cplx phi = (std::exp(lh) - 1.0) / lh;  // accurate for |lh| >= 1; else its Taylor series
    if (std::abs(lh) < 1.0) {
      cplx term = 1.0;
      phi = 0.0;
      for (int n = 1; n < 30; ++n) {
        phi += term;
        term *= lh / static_cast<double>(n + 1);
      }
    }
    const cplx expected = std::exp(-m.sigma() * h) * H * phi;
    const RValue r = r_value(PiecewiseLinear({{0.0, 0.0}, {h, H}}), m);
    EXPECT_NEAR(std::abs(r.R - expected), 0.0, 1e-12 * H) << h;
  }
}

TEST(RValue, LaplaceFormEq9EqualsSegmentSum) {
  for (int i = 0; i < 1000; ++i) {
    const Mode m = test::random_mode();
    LaplaceCommand c;
    const int n = 1 + static_cast<int>(test::uniform(0.0, 4.0));
    double slope_sum = 0.0;
    for (int j = 0; j < n; ++j) {
      c.steps.push_back({test::uniform(0.0, 3.0), test::uniform(-2.0, 2.0)});
      const double s = test::uniform(-2.0, 2.0);
      c.ramps.push_back({test::uniform(0.0, 3.0), s});
      slope_sum += s;
    }
    c.ramps.push_back({test::uniform(0.0, 4.0), -slope_sum});  // settles (eq. 6)
    const RValue laplace = r_value_laplace(c, m);
    const PiecewiseLinear pwl = c.to_piecewise_linear();
    const RValue exact = r_value(pwl, m, laplace.tf);
    const double scale = 1.0 + std::abs(pwl.final_value());
    ASSERT_NEAR(std::abs(laplace.R - exact.R), 0.0, 1e-12 * scale) << i;  // measured 1.3e-15
  }
  LaplaceCommand never;
  never.ramps.push_back({0.0, 1.0});
  EXPECT_THROW(r_value_laplace(never, Mode(1.0)), Error);
}

TEST(RValue, SampledHoldIsASumOfDelayedSteps) {
  const Mode m(3.0, 0.2);
  std::vector<double> t;
  std::vector<double> u;
  for (int k = 0; k < 300; ++k) {
    t.push_back(0.01 * k);
    u.push_back(k < 299 ? test::uniform(-1.0, 1.0) : 0.5);
  }
  const double tf = t.back();
  cplx sum = 0.0;
  double prev = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    sum += (u[k] - prev) * std::exp(m.lambda() * t[k]);
    prev = u[k];
  }
  sum *= std::exp(-m.sigma() * tf);
  EXPECT_NEAR(std::abs(r_value(t, u, Interp::hold, m).R - sum), 0.0, 1e-12);
}

TEST(RValue, LongDampedCommandsStayFinite) {
  // e^{sigma t} alone would overflow at sigma t > 709; eq. (7) is evaluated as e^{sigma (t - t_f)}.
  const Mode m(10.0, 0.9);
  const PiecewiseLinear x({{0.0, 1.0}, {1000.0, 1.0}, {1000.0, 2.0}});
  const RValue r = r_value(x, m);
  EXPECT_TRUE(std::isfinite(r.magnitude()));
  EXPECT_NEAR(r.magnitude(), 1.0, 1e-12);  // only the last step is still ringing at t_f
}

TEST(RValue, UniformSamplesMatchThePiecewiseLinearPath) {
  for (int i = 0; i < 200; ++i) {
    const Mode m = test::random_mode();
    const double dt = test::uniform(1e-3, 0.05);
    const double t0 = test::uniform(-1.0, 1.0);
    std::vector<double> t, u;
    double level = 0.0;
    for (int k = 0; k < 500; ++k) {
      if (k % 37 == 0) level = test::uniform(-1.0, 1.0);
      t.push_back(t0 + k * dt);
      u.push_back(k < 450 ? level + 0.1 * std::sin(0.1 * k) : 0.3);
    }
    for (Interp interp : {Interp::hold, Interp::linear}) {
      const RValue exact = r_value(t, u, interp, m);
      const RValue fast = r_value_uniform(t0, dt, u, interp, m);
      ASSERT_NEAR(fast.tf, exact.tf, 1e-12);
      ASSERT_NEAR(std::abs(fast.R - exact.R), 0.0, 1e-12) << i;
    }
  }
  const std::vector<double> zeros(10, 0.0);
  EXPECT_EQ(r_value_uniform(0.0, 0.1, zeros, Interp::hold, Mode(1.0)).magnitude(), 0.0);
}

TEST(PhasorSequence, ReanchoredRecurrenceStaysExactOver1e9Samples) {
  // Undamped is the worst case: nothing decays the accumulated rounding of w *= e^{lambda dt}.
  const Mode m(2.0 * 3.141592653589793 * 0.5);
#if defined(__SANITIZE_ADDRESS__)
  const std::uint64_t n = 100'000'000;  // the instrumented build is ten times slower
#else
  const std::uint64_t n = 1'000'000'000;
#endif
  PhasorSequence w(m, 0.0, 1e-3, 0.0);
  std::complex<double> last;
  double worst = 0.0;
  for (std::uint64_t k = 0; k < n; ++k) {
    last = w.next();
    if ((k & 0xFFFFFF) == 0xFFFFFF) worst = std::max(worst, std::abs(last - w.at(k)));
  }
  worst = std::max(worst, std::abs(last - w.at(n - 1)));
  EXPECT_LT(worst, 1e-12);  // an R-value summed from these is good to ~1e-12 H per unit of variation
}

TEST(RValue, UniformSamplesAcrossManyBlocksDenseAndSparse) {
  // 10 blocks of 1024 samples: blocks where every sample changes use the phasor recurrences,
  // blocks with few changes weigh those directly; both must match the exact path.
  const Mode m(2.0, 0.03);
  const double dt = 2e-3;
  std::vector<double> t, u;
  for (int k = 0; k < 10240; ++k) {
    t.push_back(k * dt);
    const bool dense = (k / 1024) % 2 == 0;
    u.push_back(dense ? std::sin(0.01 * k) : std::floor(k / 300.0) * 0.1);
  }
  for (Interp interp : {Interp::hold, Interp::linear}) {
    const RValue exact = r_value(t, u, interp, m);
    const RValue fast = r_value_uniform(0.0, dt, u, interp, m);
    EXPECT_NEAR(std::abs(fast.R - exact.R), 0.0, 1e-12 * std::abs(exact.R) + 1e-13);
  }
}

namespace {
// n held samples whose level changes at random about once in 700 (its own LCG: the same samples
// whatever ran before), dense where dense(k), ending on a last change.
template <class Dense>
std::vector<double> sparse_levels(std::size_t n, std::uint64_t state, Dense dense) {
  std::vector<double> u(n);
  double level = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    if ((state >> 33) % 700 == 0) level = static_cast<double>(state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
    u[k] = dense(k) ? std::sin(0.003 * static_cast<double>(k)) : level;
  }
  u.back() = 0.25;
  return u;
}

// Eq. (7) of held samples u_k at t_k = k dt, each change weighed in long double.
std::complex<double> long_double_r_value(const std::vector<double>& u, double dt, const Mode& m) {
  using ld = long double;
  const ld tf = static_cast<ld>(u.size() - 1) * dt;
  std::complex<ld> sum = u[0];
  for (std::size_t k = 1; k < u.size(); ++k) {
    const ld du = static_cast<ld>(u[k]) - static_cast<ld>(u[k - 1]);
    if (du == 0) continue;
    const ld t = static_cast<ld>(k) * dt;
    const ld mag = std::exp(static_cast<ld>(m.sigma()) * (t - tf));
    sum +=
        du * std::complex<ld>(mag * std::cos(static_cast<ld>(m.wd()) * t), mag * std::sin(static_cast<ld>(m.wd()) * t));
  }
  return {static_cast<double>(sum.real()), static_cast<double>(sum.imag())};
}
}  // namespace

TEST(RValue, UniformSamplesMatchALongDoubleSumOverHundredsOfBlocks) {
  // 400 blocks of 1024: the anchors follow one another by e^{lambda dt 1024} between the exact
  // ones every 64 blocks; the result stays within 1e-12 of the sum done in long double.
  for (const Mode& m : {Mode(2.0 * 3.141592653589793 * 0.5, 0.0), Mode(3.0, 0.002), Mode(0.7, 0.05)}) {
    const double dt = 1e-3;
    const auto u = sparse_levels(400 * 1024 + 77, 12345,
                                 [](std::size_t k) { return (k / 1024) % 50 == 7; });  // a few dense blocks
    const std::complex<double> want = long_double_r_value(u, dt, m);
    const RValue fast = r_value_uniform(0.0, dt, u, Interp::hold, m);
    EXPECT_LE(std::abs(fast.R - want), 1e-12 * std::abs(want)) << m.wn() << " " << m.zeta();
  }
}

TEST(RValue, UniformSamplesStayExactOver1e7SamplesOfSparseChanges) {
  // 10^7 samples (9766 blocks, the exact anchor every 64 of them) of an undamped mode, where
  // every change weighs as much as the last. Measured: 5.6e-15 and 3.6e-15 of |R|; with the
  // chain anchor <- anchor e^{lambda dt 1024} never re-anchored, 6.6e-13 at wn = pi (the 400-block
  // test above cannot tell: there it stays below 1e-13 either way).
  for (const Mode& m : {Mode(2.0 * 3.141592653589793 * 0.5, 0.0), Mode(3.0, 0.0)}) {
    const double dt = 1e-3;
    const auto u = sparse_levels(10'000'000, 987654321, [](std::size_t) { return false; });
    const std::complex<double> want = long_double_r_value(u, dt, m);
    const RValue fast = r_value_uniform(0.0, dt, u, Interp::hold, m);
    EXPECT_LE(std::abs(fast.R - want), 2e-13 * std::abs(want))
        << m.wn() << ": " << std::abs(fast.R - want) / std::abs(want);
  }
}

TEST(RValue, UniformSamplesRefuseNonFiniteSamplesWhereverTheyAre) {
  // The finiteness check rides along the weighting pass: a NaN or infinity must be caught in
  // the first sample, a dense block, a sparse block, the last change and a held tail.
  const Mode m(2.0, 0.05);
  std::vector<double> u(5000);
  for (std::size_t k = 0; k < u.size(); ++k)
    u[k] = k < 1024 ? std::sin(0.01 * static_cast<double>(k)) : (k < 3000 ? 0.5 : 0.25);
  EXPECT_NO_THROW(r_value_uniform(0.0, 0.01, u, Interp::hold, m));
  for (std::size_t at : {0u, 17u, 2000u, 3000u, 4999u}) {
    for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
      std::vector<double> v = u;
      v[at] = bad;
      if (at == 4999u) std::fill(v.begin() + 4000, v.end(), bad);  // a held non-finite tail
      const std::size_t first = at == 4999u ? 4000u : at;
      try {
        r_value_uniform(0.0, 0.01, v, Interp::hold, m);
        ADD_FAILURE() << "no error for a non-finite sample at " << at;
      } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "sample " + std::to_string(first) + " is not finite");
      }
    }
  }
}

TEST(RValue, AFiniteCommandWithoutAFiniteRIsRefused) {
  // Fuzz finding K1 (tests/fuzz/README.md): a change past DBL_MAX, or a phase wd t past DBL_MAX,
  // gave NaN or inf without an error. Every path must refuse them, and stay finite just inside.
  const Mode m(2.0, 0.0);
  const double big = 1e308;
  const std::vector<double> t = {0.0, 1.0};
  const std::vector<double> wide = {-big, big};     // a change of 2e308
  const std::vector<double> late_t = {0.0, 1e308};  // wd t = 2e308 at the second sample
  const std::vector<double> step = {0.0, 1.0};
  const auto refused = [](auto&& f) {
    try {
      const RValue r = f();
      ADD_FAILURE() << "no error, R = " << r.R;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("R-value overflows"), std::string::npos) << e.what();
    }
  };
  refused([&] { return r_value(t, wide, Interp::hold, m); });
  refused([&] { return r_value(t, wide, Interp::linear, m); });
  refused([&] { return r_value(late_t, step, Interp::hold, m); });
  refused([&] { return r_value_uniform(0.0, 1.0, wide, Interp::hold, m); });
  refused([&] { return r_value_laplace({{{0.0, big}, {std::numbers::pi, big}}, {}}, m); });  // phases 0 and 2 pi
  // Just inside: a change of 1e308 at wd t = 1e300 has |R| = 1e308 (zeta = 0: no decay).
  const std::vector<double> inside = {0.0, big};
  EXPECT_NEAR(r_value(std::vector<double>{0.0, 0.5e300}, inside, Interp::hold, m).magnitude() / big, 1.0, 1e-15);
}
