#include "posicast/analysis/s_curve.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include <fmt/format.h>

#include "posicast/analysis/limits.hpp"
#include "posicast/rt/status.hpp"
#include "weight.hpp"

namespace posicast {

namespace {
using cplx = std::complex<double>;
using detail::weight;

void require_positive_limit(double v, const char* name) {
  if (!valid::positive(v)) throw ArgumentError(name, fmt::format(": must be a finite number > 0, got {}", v));
}

// The peak acceleration of a speed change 0 -> v: the accel, or sqrt(v J) if v < accel^2 / J.
double peak_accel_for(double v, double A, double J) { return std::min(A, std::sqrt(v * J)); }

// The distance a speed change 0 -> v covers: the ramp is point-symmetric about its middle (v/2),
// so D = v/2 times its duration v/a_p + a_p/J.
double ramp_distance(double v, double A, double J) {
  const double ap = peak_accel_for(v, A, J);
  return 0.5 * v * (v / ap + ap / J);
}

// The peak speed of a move too short to reach the speed: 2 D(v) = X. With a_p = A (v >= A^2/J):
// v^2 + (A^2/J) v - A X = 0, its positive root written without cancellation; below: 2 v^{3/2}/sqrt(J) = X.
double short_move_peak(double X, double A, double J) {
  const double b = A * A / J;
  if (X >= 2.0 * b * A / J) return 2.0 * A * X / (b + std::hypot(b, 2.0 * std::sqrt(A * X)));  // b^2 may overflow
  return std::cbrt(0.25 * X * X * J);
}

// (e^z - 1)/z and (e^z - 1 - z)/z^2 by their series, for |z| < 0.5 (terms below 1e-24 after 18).
void phi12(cplx z, cplx& phi1, cplx& phi2) {
  cplx term = 1.0;  // z^k / (k+1)!
  phi1 = phi2 = 0.0;
  for (int k = 0; k < 20; ++k) {
    if (k > 0) term *= z / static_cast<double>(k + 1);
    phi1 += term;
    phi2 += term / static_cast<double>(k + 2);
  }
}

// e^{-sigma tf} integral_p^q a(t) e^{lambda t} dt for a(t) straight from (p, alpha) to (q, beta):
// by parts, or for |lambda L| < 0.5 e^{lambda p} (alpha L phi1 + s L^2 (phi1 - phi2)), the series of
// integral_0^L e^{lambda u} du = L phi1 and integral_0^L u e^{lambda u} du = L^2 (phi1 - phi2).
cplx straight_piece(const Mode& m, double p, double alpha, double q, double beta, double tf) {
  const double L = q - p;
  if (L <= 0.0) return 0.0;
  const cplx lam = m.lambda(), z = lam * L;
  const double s = (beta - alpha) / L;
  if (std::abs(z) >= 0.5)  // by parts: [e^{lambda t} (a/lambda - s/lambda^2)] from p to q
    return weight(m, q, tf) * (beta / lam - s / (lam * lam)) - weight(m, p, tf) * (alpha / lam - s / (lam * lam));
  cplx phi1, phi2;
  phi12(z, phi1, phi2);
  return weight(m, p, tf) * L * (alpha * phi1 + s * L * (phi1 - phi2));  // integral u e^{zu/L} = L^2 (phi1 - phi2)
}
}  // namespace

SCurve s_curve(double distance, double speed, double accel, double jerk) {
  if (!valid::finite(distance))
    throw ArgumentError("distance", fmt::format(": must be a finite number, got {}", distance));
  if (distance == 0.0) throw ArgumentError("distance", ": expected a distance other than 0");
  require_positive_limit(speed, "speed");
  require_positive_limit(accel, "accel");
  require_positive_limit(jerk, "jerk");
  const double X = std::abs(distance), sign = distance > 0.0 ? 1.0 : -1.0;
  SCurve c;
  c.jerk = jerk;
  double cruise = 0.0;
  if (2.0 * ramp_distance(speed, accel, jerk) <= X) {
    c.peak_speed = speed;
    cruise = (X - 2.0 * ramp_distance(speed, accel, jerk)) / speed;
  } else {
    c.peak_speed = std::min(speed, short_move_peak(X, accel, jerk));
  }
  c.peak_accel = peak_accel_for(c.peak_speed, accel, jerk);
  const double tj = c.peak_accel / jerk;
  // 0 when a_p = sqrt(v J) (exactly: its rounding would leave a phase of 1e-17 s), and below 1e-14
  // of the jerk phases (a distance of 1e-14 relative).
  const double held_exact = c.peak_accel < accel ? 0.0 : c.peak_speed / c.peak_accel - tj;
  const double held = held_exact > 1e-14 * tj ? held_exact : 0.0;
  const double ap = sign * c.peak_accel;
  const double t[] = {0.0, tj, tj + held, 2.0 * tj + held};
  const double stop = t[3] + cruise;
  std::vector<Knot> k = {{t[0], 0.0}, {t[1], ap},         {t[2], ap},         {t[3], 0.0},
                         {stop, 0.0}, {stop + t[1], -ap}, {stop + t[2], -ap}, {stop + t[3], 0.0}};
  for (const Knot& p : k)
    if (!std::isfinite(p.t) || !std::isfinite(p.y) || !(c.peak_accel > 0.0))
      throw ArgumentError("jerk", fmt::format(" {} with accel {}: too small for double precision (jerk phases of "
                                              "{:.3g} s, a peak accel of {:.3g})",
                                              jerk, accel, tj, c.peak_accel));
  c.duration = k.back().t;
  c.acceleration = tidy(std::move(k));
  return c;
}

double s_curve_velocity(const SCurve& c, double t) noexcept {
  const std::vector<Knot>& k = c.acceleration.knots();
  double v = 0.0;  // trapezoids of a: exact for its straight pieces
  for (std::size_t i = 1; i < k.size() && k[i - 1].t < t; ++i) {
    const double end = std::min(t, k[i].t);
    const double a_end =
        k[i].t > k[i - 1].t ? k[i - 1].y + (k[i].y - k[i - 1].y) * (end - k[i - 1].t) / (k[i].t - k[i - 1].t) : k[i].y;
    v += 0.5 * (k[i - 1].y + a_end) * (end - k[i - 1].t);
  }
  return v;
}

double s_curve_position(const SCurve& c, double t) noexcept {
  const std::vector<Knot>& k = c.acceleration.knots();
  double x = 0.0;  // Simpson's rule on each piece: exact, v is quadratic there
  for (std::size_t i = 1; i < k.size() && k[i - 1].t < t; ++i) {
    const double a = k[i - 1].t, b = std::min(t, k[i].t);
    x += (b - a) / 6.0 * (s_curve_velocity(c, a) + 4.0 * s_curve_velocity(c, 0.5 * (a + b)) + s_curve_velocity(c, b));
  }
  if (!k.empty() && t > k.back().t) x += s_curve_velocity(c, k.back().t) * (t - k.back().t);
  return x;
}

namespace {
// Chords on the piece [a, b] of the acceleration: 1 for a held acceleration (v is straight there).
std::size_t chords_of(double a, double b, bool jerk_phase, double max_chord) {
  if (!jerk_phase || b <= a) return 1;
  return static_cast<std::size_t>(std::max(1.0, std::ceil((b - a) / max_chord * (1.0 - 1e-12))));
}
}  // namespace

PiecewiseLinear chordal_velocity(const SCurve& c, double max_chord) {
  require_positive_limit(max_chord, "chord");
  const std::vector<Knot>& k = c.acceleration.knots();
  double total = 1.0;
  for (std::size_t i = 1; i < k.size(); ++i)
    total += static_cast<double>(chords_of(k[i - 1].t, k[i].t, k[i].y != k[i - 1].y, max_chord));
  require_within("jerk", fmt::format("{} with chords of {:.3g} s", c.jerk, max_chord), total, "knots of the command",
                 "max_shaped_knots", limits::shaped_knots);
  std::vector<Knot> v = {{0.0, 0.0}};
  for (std::size_t i = 1; i < k.size(); ++i) {
    const double a = k[i - 1].t, b = k[i].t;
    const std::size_t n = chords_of(a, b, k[i].y != k[i - 1].y, max_chord);
    for (std::size_t j = 1; j <= n; ++j) {
      const double t = j == n ? b : a + (b - a) * static_cast<double>(j) / static_cast<double>(n);
      v.push_back({t, s_curve_velocity(c, t)});
    }
  }
  v.back().y = 0.0;  // at rest: the exact end (its trapezoids leave rounding of the peak's size)
  return tidy(std::move(v));
}

double chord_error(const SCurve& c, double max_chord) noexcept {
  const std::vector<Knot>& k = c.acceleration.knots();
  double h = 0.0;
  for (std::size_t i = 1; i < k.size(); ++i)
    if (k[i].y != k[i - 1].y && k[i].t > k[i - 1].t)
      h = std::max(h, (k[i].t - k[i - 1].t) / static_cast<double>(chords_of(k[i - 1].t, k[i].t, true, max_chord)));
  return c.jerk * h * h / 8.0;
}

RValue s_curve_r_value(const SCurve& c, const Shaper& shaper, const Mode& mode, double tf) {
  if (!(tf >= c.duration + shaper.duration()))
    throw Error(fmt::format("tf={} is before the shaped profile ends at t={}", tf, c.duration + shaper.duration()));
  const std::vector<Knot>& k = c.acceleration.knots();
  cplx sum = 0.0;
  for (const Impulse& p : shaper.impulses())
    for (std::size_t i = 1; i < k.size(); ++i)
      sum += p.a * straight_piece(mode, k[i - 1].t + p.t, k[i - 1].y, k[i].t + p.t, k[i].y, tf);
  if (!std::isfinite(std::abs(sum))) throw Error("the R-value overflows double precision");
  return {sum, tf};
}

}  // namespace posicast
