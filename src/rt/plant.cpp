#include "posicast/rt/plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace posicast {

Expected<SecondOrderPlant> SecondOrderPlant::make(const Mode& mode, double b1, double b0) noexcept {
  if (!valid::finite(b1)) return {Status::bad_plant_numerator, b1};
  if (!valid::finite(b0)) return {Status::bad_plant_numerator, b0};
  if (b1 == 0.0 && b0 == 0.0) return {Status::bad_plant_numerator, 0.0};  // no output: nothing to stream
  return SecondOrderPlant(Valid{}, mode, b1, b0);
}

// wn <= 1e9 keeps both numerators finite.
SecondOrderPlant SecondOrderPlant::crane_payload(const Mode& mode) noexcept {  // eq. (15)
  return SecondOrderPlant(Valid{}, mode, 2.0 * mode.sigma(), mode.wn() * mode.wn());
}

SecondOrderPlant SecondOrderPlant::oscillator(const Mode& mode) noexcept {
  return SecondOrderPlant(Valid{}, mode, 0.0, mode.wn() * mode.wn());
}

SecondOrderPlant plant_for(PlantKind kind, const Mode& mode) noexcept {
  return kind == PlantKind::oscillator ? SecondOrderPlant::oscillator(mode) : SecondOrderPlant::crane_payload(mode);
}

// x(tau) = e^{A tau} (x0 - xp(0)) + xp(tau), with xp the exact response to the affine input
// u0 + m s: xp = [(u0 + m s)/wn^2 - 2 sigma m/wn^4, m/wn^2], and for eigenvalues -sigma +- i wd
// e^{A tau} = e^{-sigma tau} [cos(wd tau) I + sin(wd tau)/wd (A + sigma I)].
namespace {
PlantState propagate(const PlantState& x, double sg, double wd, double w2, double tau, double u0, double m) noexcept {
  const double p1 = u0 / w2 - 2.0 * sg * m / (w2 * w2);
  const double p2 = m / w2;
  const double d1 = x.x1 - p1;
  const double d2 = x.x2 - p2;
  const double e = std::exp(-sg * tau);
  const double c = e * std::cos(wd * tau);
  const double s = e * std::sin(wd * tau) / wd;
  return {c * d1 + s * (sg * d1 + d2) + p1 + m * tau / w2, c * d2 + s * (-w2 * d1 - sg * d2) + p2};
}
}  // namespace

PlantState advance_companion(const PlantState& x, double sg, double wd, double tau, double u0, double m) noexcept {
  return propagate(x, sg, wd, sg * sg + wd * wd, tau, u0, m);
}

PlantState SecondOrderPlant::advance(const PlantState& x, double tau, double u0, double m) const noexcept {
  return propagate(x, mode_.sigma(), mode_.wd(), mode_.wn() * mode_.wn(), tau, u0, m);
}

Residual SecondOrderPlant::residual(const PlantState& x, double u_final) const noexcept {
  const double w2 = mode_.wn() * mode_.wn();
  const double sg = mode_.sigma();
  const double d1 = x.x1 - u_final / w2;  // deviation from the steady state [u/wn^2, 0]
  const double d2 = x.x2;
  const double alpha = b0_ * d1 + b1_ * d2;
  const double beta = (b0_ * (sg * d1 + d2) + b1_ * (-w2 * d1 - sg * d2)) / mode_.wd();
  return {std::hypot(alpha, beta), std::atan2(-beta, alpha)};
}

double SecondOrderPlant::p_unit() const noexcept { return residual(PlantState{}, 1.0).amplitude; }

Expected<PlantStream> PlantStream::make(const SecondOrderPlant& plant, double dt) noexcept {
  const Expected<Recurrence> k = recurrence(plant, dt);
  if (!k) return {k.status(), k.got()};
  return PlantStream(*k);
}

namespace {
using extended = long double;
// e^{A dt} - I = (e^{-sigma dt} cos(wd dt) - 1) I + e^{-sigma dt} sin(wd dt)/wd (A + sigma I), in
// long double and without cancellation: e cos - 1 = expm1(-sigma dt) cos - 2 sin^2(wd dt/2), and
// det D = |e^{lambda dt} - 1|^2 = expm1(-sigma dt)^2 + 4 e^{-sigma dt} sin^2(wd dt/2).
struct Exact {
  extended d[2][2];
  extended gamma[2];           // Gamma = A^{-1}(Phi - I) B
  extended det;                // det(Phi - I)
  extended tr_plus, det_plus;  // tr(Phi + I), det(Phi + I)
  extended theta;              // wd dt
};
Exact exact_zoh(const Mode& m, double dt) noexcept {
  const extended w2 = static_cast<extended>(m.wn()) * static_cast<extended>(m.wn());
  const extended sg = m.sigma();
  const extended th = static_cast<extended>(m.wd()) * static_cast<extended>(dt);
  const extended half = std::sin(th / 2);
  const extended em1 = std::expm1(-sg * static_cast<extended>(dt)), e1 = std::exp(-sg * static_cast<extended>(dt));
  const extended cm1 = em1 * std::cos(th) - 2 * half * half;
  const extended s = e1 * std::sin(th) / static_cast<extended>(m.wd());
  Exact e{};
  e.d[0][0] = cm1 + s * sg;
  e.d[0][1] = s;
  e.d[1][0] = -s * w2;
  e.d[1][1] = cm1 - s * sg;
  e.gamma[0] = -(cm1 + s * sg) / w2;
  e.gamma[1] = s;
  e.det = em1 * em1 + 4 * e1 * half * half;
  // Phi + I near 2 samples a period, where Phi is near -I: tr = 2 e cos + 2, det = |e^{lambda dt} + 1|^2,
  // each without cancellation there (cos th + 1 = 2 cos^2(th/2)).
  const extended chalf = std::cos(th / 2);
  e.tr_plus = 2 * (em1 * std::cos(th) + 2 * chalf * chalf);  // 2 (e cos th + 1)
  e.det_plus = em1 * em1 + 4 * e1 * chalf * chalf;
  e.theta = th;
  return e;
}
}  // namespace

Expected<PlantStream::Coefficients> PlantStream::coefficients(const SecondOrderPlant& plant, double dt) noexcept {
  if (!valid::positive(dt)) return {Status::bad_dt, dt};
  const Exact e = exact_zoh(plant.mode(), dt);
  Coefficients k{};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) k.d[i][j] = static_cast<double>(e.d[i][j]);
    k.gamma[i] = static_cast<double>(e.gamma[i]);
  }
  k.c[0] = plant.output({1.0, 0.0});
  k.c[1] = plant.output({0.0, 1.0});
  return k;
}

Expected<PlantStream::Recurrence> PlantStream::recurrence(const SecondOrderPlant& plant, double dt) noexcept {
  if (!valid::positive(dt)) return {Status::bad_dt, dt};
  const Exact e = exact_zoh(plant.mode(), dt);
  // c~ = c / 2^k with its larger entry in [1, 2): exact, and z stays in range for any numerator
  // (SecondOrderPlant refuses c = 0).
  const double c0 = plant.output({1.0, 0.0}), c1 = plant.output({0.0, 1.0});
  const int k = std::ilogb(std::max(std::abs(c0), std::abs(c1)));
  const extended a = std::scalbn(static_cast<extended>(c0), -k), b = std::scalbn(static_cast<extended>(c1), -k);
  // M = Phi - sign I: Phi - I (its eigenvalues near 0 when sampling fast), or Phi + I past a
  // quarter period a sample (near -2 they would be a nearly double root of tr and det).
  const bool plus = std::cos(e.theta) < 0;  // the poles nearer -1 than 1 (wd dt past pi/2, mod 2 pi)
  const extended shift = plus ? 2 : 0;      // M = D + shift I
  const extended m00 = e.d[0][0] + shift, m11 = e.d[1][1] + shift, m01 = e.d[0][1], m10 = e.d[1][0];
  const extended q0 = a * m00 + b * m10, q1 = a * m01 + b * m11;  // c~ M
  // T = [c~; c~ M] is invertible for an underdamped mode (c~ would have to be a real left
  // eigenvector of A): det T = dt ((a - sigma b)^2 + wd^2 b^2) to first order in dt.
  const extended det_t = a * q1 - b * q0;
  Recurrence r{};
  r.sign = plus ? -1.0 : 1.0;
  r.tr = static_cast<double>(plus ? e.tr_plus : e.d[0][0] + e.d[1][1]);
  r.det = static_cast<double>(plus ? e.det_plus : e.det);
  r.g1 = static_cast<double>(a * e.gamma[0] + b * e.gamma[1]);
  r.g2 = static_cast<double>(q0 * e.gamma[0] + q1 * e.gamma[1]);
  r.out = std::scalbn(1.0, k);
  r.to_x[0][0] = static_cast<double>(q1 / det_t);
  r.to_x[0][1] = static_cast<double>(-b / det_t);
  r.to_x[1][0] = static_cast<double>(-q0 / det_t);
  r.to_x[1][1] = static_cast<double>(a / det_t);
  return r;
}

}  // namespace posicast
