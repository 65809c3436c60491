// The real-time path against the exact path, and its allocation discipline.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/analysis/predict.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper_stream.hpp"
#include "posicast/rt/status.hpp"
#include "support.hpp"

#include "counting_new.hpp"  // this binary's allocations, counted

using namespace posicast;
constexpr double pi = std::numbers::pi;

namespace {
std::vector<double> staircase(std::size_t n, std::size_t hold) {
  std::vector<double> u(n);
  double level = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % hold == 0) level = test::uniform(-1.0, 1.0);
    u[k] = level;
  }
  return u;
}
std::vector<double> grid(std::size_t n, double dt) {
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k) * dt;
  return t;
}
}  // namespace

TEST(ShaperStream, OnGridEqualsExactShaping) {
  const double dt = 0.01;
  const Mode m(pi / 0.25);  // t2 = 0.25 s = 25 samples exactly
  const Shaper zv = zv_shaper(m);
  ShaperStream s(zv, dt);
  EXPECT_EQ(s.delay_samples(), 25u);
  const auto u = staircase(3000, 37);
  const auto t = grid(u.size(), dt);
  const PiecewiseLinear exact = shape(PiecewiseLinear::from_samples(t, u, Interp::hold), zv);
  // y_k holds over [t_k, t_k + dt): compare mid-sample, away from the jumps.
  for (std::size_t k = 0; k < u.size(); ++k) ASSERT_NEAR(s.step(u[k]), exact(t[k] + dt / 2), 1e-14) << k;
}

TEST(ShaperStream, OffGridRealizesTheDocumentedTaps) {
  const double dt = 0.013;
  const Mode m(3.0, 0.05);
  for (auto placement : {GridPlacement::nearest, GridPlacement::split}) {
    ShaperStream s(zv_shaper(m), dt, placement);
    const Shaper taps = zv_shaper(m).on_grid(dt, placement).value();
    const auto u = staircase(2000, 29);
    const auto t = grid(u.size(), dt);
    const PiecewiseLinear exact = shape(PiecewiseLinear::from_samples(t, u, Interp::hold), taps);
    for (std::size_t k = 0; k < u.size(); ++k) ASSERT_NEAR(s.step(u[k]), exact(t[k] + dt / 2), 1e-13);
    // What the grid leaves: split is second order in wn dt, nearest first order.
    const double v = residual_vibration(s.realized(), m);
    // nearest: 2 A2 |sin(wd delta / 2)| with |delta| <= dt/2; split: f(1-f) A2 (w dt)^2 / 2.
    const double a2 = zv_shaper(m).impulses()[1].a;
    EXPECT_LE(v, placement == GridPlacement::split ? a2 * std::pow(m.wn() * dt, 2) / 8 * 1.05 : a2 * m.wd() * dt / 2);
  }
  EXPECT_THROW(ShaperStream(zv_shaper(m), 1e-12), Error);  // > 1e8 samples of history
  ShaperStream a(zv_shaper(m), dt);
  double buf[4] = {1.0, 1.0, 1.0, 1.0};
  a.process(buf, buf, 4);  // in place
  EXPECT_NEAR(buf[0], zv_shaper(m).impulses()[0].a, 1e-15);
}

namespace {
// Residual / P_unit that the streaming chain leaves after a sampled step, and the exact one.
struct Both {
  double streamed, exact, bound;
};
Both sampled_step(double dt) {
  const Mode m = Mode::from_hz(0.25);  // t2 = 2 s: on the grid for the dt used below
  Move mv;
  mv.mode = m;
  mv.command = PiecewiseLinear::step(1.0);
  mv.drive.deadzone = 0.25;
  mv.drive.inverse = 0.2;
  mv.drive.rate_limit = 8.0 / m.period();  // K = 8
  const Prediction p = predict(mv);
  ShaperStream shaper(zv_shaper(m), dt);
  ChainStream drive(drive_chain(mv.drive), dt);
  const auto g = SecondOrderPlant::crane_payload(m);
  PlantStream plant(g, dt);
  double y = 0.0;
  const auto n = static_cast<std::size_t>(std::llround(10.0 / dt));
  for (std::size_t k = 0; k < n; ++k) {
    y = drive.step(shaper.step(1.0));
    plant.step(y);
  }
  // Undamped, so the residual amplitude is the same at any time after t_f.
  double tv = 0.0;  // total variation of the signal reaching G
  for (std::size_t i = 0; i + 1 < p.signal.knots().size(); ++i)
    tv += std::abs(p.signal.knots()[i + 1].y - p.signal.knots()[i].y);
  const double wdt = m.wn() * dt;
  return {g.residual(plant.state(), y).amplitude / g.p_unit(), p.r.magnitude(), wdt * wdt / 24.0 * tv};
}
}  // namespace

TEST(ChainStream, SampledStepAgreesWithExactPathWithinSamplingError) {
  // The held rate-limiter output is the exact ramp sampled at t_{k+1}: on whole ramp samples
  // R_exact = R_stream (e^{lambda dt} - 1)/(lambda dt), whose magnitude differs from 1 by
  // (wn dt)^2/24; a pure half-sample delay changes only the phase. So the sampling error of the
  // per-sample path is second order: |dR| ~ (wn dt)^2/24 TV(y) (docs/theory.md).
  const Both coarse = sampled_step(0.01);
  std::printf("sampling error: dt=0.01 %.3g (bound %.3g)\n", std::abs(coarse.streamed - coarse.exact), coarse.bound);
  EXPECT_LE(std::abs(coarse.streamed - coarse.exact), coarse.bound);
  const Both fine = sampled_step(0.001);
  std::printf("sampling error: dt=0.001 %.3g (bound %.3g)\n", std::abs(fine.streamed - fine.exact), fine.bound);
  EXPECT_LE(std::abs(fine.streamed - fine.exact), fine.bound);
  // Ten times finer sampling: at least 20 times smaller error (measured: 47).
  EXPECT_LT(std::abs(fine.streamed - fine.exact), std::abs(coarse.streamed - coarse.exact) / 20.0);
}

TEST(RealTime, NoHeapAllocationPerSample) {
  const Mode m(5.0, 0.02);
  const double dt = 1e-3;
  ShaperStream shaper(convolve(zv_shaper(m), zv_shaper(m)), dt);
  const Chain chain({InverseDeadZone(0.1), DeadZone(0.12), RateLimiter(3.0), Saturation(2.0)});
  ChainStream drive(chain, dt);
  // The drive beyond the paper: an asymmetric dead-zone and backlashes on the general stages.
  const Chain beyond({InverseDeadZone(0.1), AsymmetricDeadZone(0.12, 0.2), Saturation(0.9), RateLimiter(3.0),
                      Backlash(0.05), DeadZone(0.01), Backlash(0.02)});
  ChainStream general(beyond, dt);
  double general_stages[7];
  PlantStream plant(SecondOrderPlant::crane_payload(m), dt);
  double stages[4];
  double sink = 0.0;
  std::vector<double> in(4096, 1.0), out(4096);
  ShaperStream block(zv_shaper(m), dt);
  const long before = test::allocations();
  for (int k = 0; k < 250; ++k) block.process(in.data(), out.data(), in.size());  // 10^6 samples
  for (int k = 0; k < 1000000; ++k) {
    const double u = (k / 1000) % 2 == 0 ? 1.0 : -0.5;
    sink += plant.step(drive.step(shaper.step(u), stages));
    sink += drive.step(u);
    sink += general.step(u) + general.step(-u, general_stages);
    if (k == 500000) general.reset();
  }
  const long after = test::allocations();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  const long before_count = test::allocations();
  void* probe = ::operator new(16);  // the counter does count
  ::operator delete(probe);
  EXPECT_EQ(test::allocations() - before_count, 1);
}

TEST(ShaperStream, EveryTapLayoutIsExactAndTheBlockApiGivesTheSameBits) {
  // 0 to 18 delayed taps, with and without an undelayed one: the unrolled sizes (0-10), the loop
  // beyond them, and the block FIR's one-pass and chunked forms (the even/odd split from 4 taps).
  const double dt = 0.01;
  const Mode m(3.0, 0.05);
  const std::vector<Shaper> shapers = {
      Shaper(),                                                                   // lead only
      Shaper({{0.05, 1.0}}),                                                      // one delayed tap, no lead
      Shaper({{0.03, 0.25}, {0.2, 0.75}}),                                        // two delayed taps, no lead
      zv_shaper(Mode(pi / 0.25)),                                                 // lead + 1 (on the grid)
      zv_shaper(m),                                                               // lead + 2 (split)
      convolve(zv_shaper(m), zv_shaper(m)),                                       // lead + 4 (split)
      convolve(convolve(zv_shaper(m), zv_shaper(m)), zv_shaper(Mode(7.0, 0.1))),  // lead + 8
      designed_shaper(ShaperType::zvd, m, {.order = 3}),                          // 5 impulses: lead + 8 or more
      Shaper({{0.0, 0.2}, {0.05, 0.3}, {0.123, 0.25}, {0.3, 0.25}}),  // single, pair, single: the mixed form
      convolve(designed_shaper(ShaperType::zvd, m, {.order = 3}), zv_shaper(Mode(7.0, 0.1))),  // chunked
  };
  for (std::size_t i = 0; i < shapers.size(); ++i) {
    const Shaper& sh = shapers[i];
    ShaperStream a(sh, dt);
    ShaperStream b(sh, dt);
    if (i + 1 == shapers.size()) { EXPECT_GT(ShaperStream::realize(sh, dt, GridPlacement::split)->delay.size(), 10u); }
    const auto u = staircase(3000, 43);
    const auto t = grid(u.size(), dt);
    const PiecewiseLinear exact = shape(PiecewiseLinear::from_samples(t, u, Interp::hold), a.realized());
    std::vector<double> block(u.size());
    b.process(u.data(), block.data(), 1000);
    b.process(u.data() + 1000, block.data() + 1000, u.size() - 1000);
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double y = a.step(u[k]);
      ASSERT_NEAR(y, exact(t[k] + dt / 2), 1e-13) << "shaper " << i << " k=" << k;
      ASSERT_EQ(y, block[k]) << "shaper " << i << " k=" << k;
    }
  }
}

TEST(Streams, ResetStartsOverFromRest) {
  const Mode m(3.0, 0.05);
  const double dt = 0.01;
  ShaperStream s(zv_shaper(m), dt);
  ShaperStream s0(zv_shaper(m), dt);
  PlantStream p(SecondOrderPlant::crane_payload(m), dt);
  PlantStream p0(SecondOrderPlant::crane_payload(m), dt);
  const auto u = staircase(700, 37);
  for (double x : u) p.step(s.step(x));
  s.reset();
  p.reset();
  EXPECT_EQ(p.state().x1, 0.0);
  for (std::size_t k = 0; k < u.size(); ++k) {
    ASSERT_EQ(s.step(u[k]), s0.step(u[k])) << k;
    ASSERT_EQ(p.step(u[k]), p0.step(u[k])) << k;
  }
}

TEST(ShaperStream, BlockApiEqualsPerSampleCalls) {
  const Mode m(3.0, 0.05);
  const Shaper s = convolve(zv_shaper(m), zv_shaper(m));
  ShaperStream a(s, 0.01);
  ShaperStream b(s, 0.01);
  const auto u = staircase(10000, 61);
  std::vector<double> block(u.size());
  // Blocks of awkward sizes, shorter and longer than the shaper's delay, keep the state right.
  std::size_t k = 0;
  for (std::size_t len : {3u, 200u, 1u, 5000u, 17u, 4779u}) {
    b.process(u.data() + k, block.data() + k, len);
    k += len;
  }
  ASSERT_EQ(k, u.size());
  for (std::size_t i = 0; i < u.size(); ++i) ASSERT_DOUBLE_EQ(block[i], a.step(u[i])) << i;
}
