// Point-to-point moves: every expected number from a hand derivation or an independent
// integration of the pendulum, not from the library's own formulas.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "posicast/analysis/move.hpp"
#include "posicast/rt/status.hpp"

using namespace posicast;

namespace {
constexpr double pi = std::numbers::pi;

// The relative sway x of the pendulum, x'' + 2 sigma x' + wn^2 x = -v'(t), integrated by RK4 at
// step h (v' from central differences of the exact velocity, piece by piece); returns the
// envelope sqrt(x^2 + ((x' + sigma x)/wd)^2) at t_end.
double integrated_sway(const PiecewiseLinear& v, const Mode& m, double t_end, double h) {
  double x = 0.0, xd = 0.0;
  const double s = m.sigma(), w2 = m.wn() * m.wn();
  // v is piecewise linear: on each step v' is the slope of the segment (steps start at knots).
  const auto& k = v.knots();
  for (std::size_t i = 1; i < k.size(); ++i) {
    const double dt_seg = k[i].t - k[i - 1].t;
    if (dt_seg == 0.0) {  // a jump of v: x' jumps by -dv (x'' has an impulse)
      xd -= k[i].y - k[i - 1].y;
      continue;
    }
    const double a = (k[i].y - k[i - 1].y) / dt_seg;
    const int n = static_cast<int>(std::ceil(dt_seg / h));
    const double hh = dt_seg / n;
    const auto f = [&](double px, double pv, double& dx, double& dv) {
      dx = pv;
      dv = -2.0 * s * pv - w2 * px - a;
    };
    for (int j = 0; j < n; ++j) {
      double k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
      f(x, xd, k1x, k1v);
      f(x + 0.5 * hh * k1x, xd + 0.5 * hh * k1v, k2x, k2v);
      f(x + 0.5 * hh * k2x, xd + 0.5 * hh * k2v, k3x, k3v);
      f(x + hh * k3x, xd + hh * k3v, k4x, k4v);
      x += hh / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
      xd += hh / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  // free decay from the last knot to t_end, exactly
  const double tau = t_end - k.back().t;
  const double wd = m.wd();
  const double A = x, B = (xd + s * x) / wd;
  const double e = std::exp(-s * tau);
  const double xe = e * (A * std::cos(wd * tau) + B * std::sin(wd * tau));
  const double xde = -s * xe + e * wd * (-A * std::sin(wd * tau) + B * std::cos(wd * tau));
  return std::hypot(xe, (xde + s * xe) / wd);
}
}  // namespace

TEST(PointToPoint, CommandsCoverTheDistance) {
  const PiecewiseLinear trap = point_to_point_command({2.0, 0.4, 0.5});  // ramps 0.8 s, cruise 4.2 s
  ASSERT_EQ(trap.knots().size(), 4u);
  EXPECT_DOUBLE_EQ(trap.knots()[1].t, 0.8);
  EXPECT_DOUBLE_EQ(trap.knots()[3].t, 0.8 + 4.2 + 0.8);
  EXPECT_NEAR(distance_at(trap, 100.0), 2.0, 1e-15);
  EXPECT_NEAR(distance_at(trap, 0.4), 0.5 * 0.5 * 0.4 * 0.4, 1e-16);     // a t^2 / 2 on the ramp
  const PiecewiseLinear tri = point_to_point_command({-0.1, 1.0, 0.4});  // too short: sqrt(0.04) = 0.2 peak
  ASSERT_EQ(tri.knots().size(), 3u);
  EXPECT_NEAR(tri.knots()[1].y, -0.2, 1e-16);
  EXPECT_NEAR(distance_at(tri, 10.0), -0.1, 1e-16);
  const PiecewiseLinear stepped = point_to_point_command({3.0, 1.5, std::nullopt});
  EXPECT_DOUBLE_EQ(stepped.knots().back().t, 2.0);
  EXPECT_THROW(point_to_point_command({0.0, 1.0, std::nullopt}), Error);
  EXPECT_THROW(point_to_point_command({1.0, 0.0, std::nullopt}), Error);
  EXPECT_THROW(point_to_point_command({1.0, 1.0, -1.0}), Error);
  EXPECT_THROW(point_to_point_command({1.0, 1.0, std::nan("")}), Error);
  const auto argument = [](const PointToPoint& p) {
    try {
      point_to_point_command(p);
    } catch (const ArgumentError& e) { return e.argument() + "|" + e.rest(); }
    return std::string("none");
  };
  EXPECT_EQ(argument({0.0, 1.0, std::nullopt}), "distance|: expected a distance other than 0");
  EXPECT_EQ(argument({1.0, -1.0, std::nullopt}), "speed|: must be a finite number > 0, got -1");
  EXPECT_EQ(argument({1.0, 1.0, 0.0}), "accel|: must be a finite number > 0, got 0");
}

TEST(RestToRest, ASpeedInsideTheDeadZoneIsRefusedNamingTheSpeed) {
  Move m;  // a ZV shaper (the default)
  m.mode = Mode(0.2 * 2.0 * pi);
  m.drive.deadzone = 0.06;
  const auto refusal = [&](const Move& move, double speed) {
    try {
      rest_to_rest(move, {2.0, speed, std::nullopt});
    } catch (const ArgumentError& e) { return e.argument() + "|" + e.what(); }
    return std::string("none");
  };
  const std::string inside =
      "speed|speed 0.05 is inside the dead-zone (d = 0.06): the drive passes nothing and the "
      "trolley does not move (raise the speed or add an inverse dead-zone)";
  EXPECT_EQ(refusal(m, 0.05), inside);
  EXPECT_EQ(refusal(m, 0.06).substr(0, 40), "speed|speed 0.06 is inside the dead-zone");  // d itself passes 0
  // Just outside, unshaped: a stepped speed v for 2/v s through d leaves v - d: the trolley travels 2 (v - d) / v.
  Move unshaped = m;
  unshaped.shaper = ShaperSpec(ShaperType::none);
  const MoveOutcome out = rest_to_rest(unshaped, {2.0, 0.1, std::nullopt});
  EXPECT_NEAR(out.travelled, 2.0 * (0.1 - 0.06) / 0.1, 1e-12);
  EXPECT_NEAR(out.position_error, 2.0 * (0.1 - 0.06) / 0.1 - 2.0, 1e-12);  // 1.2 of the 2 lost
  EXPECT_FALSE(out.triangular);
  unshaped.drive = {};  // 0.1 at 0.4/s^2 never reaches 1/s: a triangle peaking at sqrt(0.1 * 0.4) = 0.2
  const MoveOutcome short_move = rest_to_rest(unshaped, {0.1, 1.0, 0.4});
  EXPECT_TRUE(short_move.triangular);
  EXPECT_NEAR(short_move.peak_speed, 0.2, 1e-15);
  EXPECT_NEAR(short_move.position_error, 0.0, 1e-15);
  Move inverse = m;  // with the inverse the drive passes the command whole
  inverse.drive.inverse = 0.06;
  EXPECT_NEAR(rest_to_rest(inverse, {2.0, 0.05, std::nullopt}).travelled, 2.0, 1e-12);
}

TEST(RestToRest, AMoveWhoseNumbersOverflowIsRefusedNamingTheSpeed) {
  // fuzz_limits' case: -5.5e303 m at 1.8e308 m/s (the largest double) on a 10 rad/s mode: the
  // residual overflows to inf; refused, never reported.
  Move m;
  m.mode = Mode(10.0, 0.25);
  try {
    rest_to_rest(m, {-5.48633e303, 1.79769e308, std::nullopt});
    ADD_FAILURE() << "no refusal";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.argument(), "speed");
    EXPECT_NE(std::string(e.what()).find("overflows a double"), std::string::npos) << e.what();
  }
  const MoveOutcome fine = rest_to_rest(m, {2.0, 0.5, std::nullopt});  // and a plain move is not refused
  EXPECT_TRUE(std::isfinite(fine.whole.r.magnitude()));
}

TEST(RestToRest, UnshapedPulseResidualIsTwoSinesAndStartPlusStop) {
  // A stepped pulse of H for Tc, undamped: R = H (1 - e^{i w Tc}), |R| = 2 H |sin(w Tc / 2)|.
  Move m;
  m.mode = Mode(1.3);
  m.shaper = ShaperSpec(ShaperType::none);
  const double H = 0.5, X = 1.7;
  const double Tc = X / H;
  const MoveOutcome o = rest_to_rest(m, {X, H, std::nullopt});
  EXPECT_NEAR(o.whole.r.magnitude(), 2.0 * H * std::abs(std::sin(1.3 * Tc / 2.0)), 1e-13);
  EXPECT_NEAR(o.start.magnitude(), H, 1e-13);
  EXPECT_NEAR(o.stop.magnitude(), H, 1e-13);
  EXPECT_NEAR(std::abs(o.start.R + o.stop.R - o.whole.r.R), 0.0, 1e-13);
  EXPECT_NEAR(o.travelled, X, 1e-14);
}

TEST(RestToRest, ADeadZoneLosesDistanceAndTheInverseGivesItBack) {
  // ZV, undamped, d < H/2: each of the shaped pulse's levels H/2, H, H/2 loses d, so the trolley
  // covers H Tc - d (Tc + T/2) and the residual is |R| = d (start) + d (stop) in phase: 2 d |cos(w Tc / 2)|.
  Move m;
  m.mode = Mode(2.0 * pi / 5.0);  // T = 5 s
  m.drive.deadzone = 0.06;
  const double H = 0.3, X = 2.0, Tc = X / H, T = 5.0, d = 0.06;
  const MoveOutcome lossy = rest_to_rest(m, {X, H, std::nullopt});
  EXPECT_NEAR(lossy.travelled, H * Tc - d * (Tc + T / 2.0), 1e-13);
  EXPECT_NEAR(lossy.start.magnitude(), d, 1e-13);  // eq. (12) at zeta = 0
  EXPECT_NEAR(lossy.stop.magnitude(), d, 1e-13);
  EXPECT_NEAR(lossy.whole.r.magnitude(), 2.0 * d * std::abs(std::cos(m.mode.wn() * Tc / 2.0)), 1e-12);
  m.drive.inverse = 0.06;
  const MoveOutcome exact = rest_to_rest(m, {X, H, std::nullopt});
  EXPECT_NEAR(exact.travelled, X, 1e-13);
  EXPECT_LE(exact.whole.r.magnitude(), 1e-13);
}

TEST(RestToRest, SwayAmplitudeIsThePendulumsOwn) {
  // A ramped, ZVD-shaped move through a dead-zone and a rate limit on a damped mode: |R| / wd
  // against an RK4 integration of the pendulum driven by the drive's exact output.
  Move m;
  m.mode = Mode(1.1, 0.03);
  m.shaper = ShaperSpec(ShaperType::zvd);
  m.shaper.modes = {Mode(1.25, 0.03)};  // designed 14 % off: a residual is left
  m.drive.deadzone = 0.05;
  m.drive.rate_limit = 0.6;
  const MoveOutcome o = rest_to_rest(m, {1.5, 0.4, 0.8});
  ASSERT_TRUE(o.sway_amplitude.has_value());
  const double sway = integrated_sway(o.whole.signal, m.mode, o.whole.r.tf, 1e-3);
  EXPECT_GT(sway, 1e-3);
  EXPECT_NEAR(*o.sway_amplitude, sway, 1e-9 * sway + 1e-12);  // RK4 at h = 1 ms: ~1e-12 relative
  m.plant = PlantKind::oscillator;
  EXPECT_FALSE(rest_to_rest(m, {1.5, 0.4, 0.8}).sway_amplitude.has_value());
}

TEST(RestToRest, UsesTheShaperTheCallerDesigned) {
  // Move::designed is used as it is, never designed again. To tell the two apart, a ZVD for
  // 1.25 rad/s is handed in with the default spec, ZV for the plant (a mismatch no caller may
  // make: the closed form would be ZV's): the R-values and the trolley's stop are those of the
  // ZVD's own spec, bit for bit, the start's too (and not the ZV's).
  Move asked;
  asked.mode = Mode(1.1, 0.03);
  asked.drive.deadzone = 0.05;
  Move given = asked;
  asked.shaper = ShaperSpec(ShaperType::zvd);
  asked.shaper.modes = {Mode(1.25, 0.03)};
  given.designed = designed_shaper(asked.shaper, asked.mode);
  const MoveOutcome a = rest_to_rest(asked, {1.5, 0.4, 0.8});
  const MoveOutcome g = rest_to_rest(given, {1.5, 0.4, 0.8});
  const MoveOutcome zv = rest_to_rest(Move{asked.mode, ShaperSpec(ShaperType::zv), {}, asked.drive}, {1.5, 0.4, 0.8});
  EXPECT_EQ(g.whole.r.R, a.whole.r.R);
  EXPECT_EQ(g.start.R, a.start.R);
  EXPECT_EQ(g.stop.R, a.stop.R);
  EXPECT_EQ(g.whole.simulated, a.whole.simulated);
  EXPECT_EQ(g.travelled, a.travelled);
  EXPECT_GT(std::abs(g.start.R - zv.start.R), 1e-3);
  EXPECT_EQ(designed_shaper(given).impulses().size(), 3u);  // ZVD's, not ZV's 2
}
