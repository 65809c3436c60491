#include "forced_modes.hpp"

#include <cmath>
#include <numbers>

#include "posicast/rt/plant.hpp"

namespace posicast::detail {

namespace {
// One step's coefficients: x_{i+1} = Phi x_i + g0 u_i + gm (u_{i+1} - u_i) / dt, exact for u
// linear over the step (advance_companion on the unit states and inputs).
struct Step {
  PlantState c1, c2, g0, gm;
  Step(double s, double w, double dt) noexcept
      : c1(advance_companion({1.0, 0.0}, s, w, dt, 0.0, 0.0)),
        c2(advance_companion({0.0, 1.0}, s, w, dt, 0.0, 0.0)),
        g0(advance_companion({}, s, w, dt, 1.0, 0.0)),
        gm(advance_companion({}, s, w, dt, 0.0, 1.0)) {}
  PlantState operator()(const PlantState& x, double u, double m) const noexcept {
    return {c1.x1 * x.x1 + c2.x1 * x.x2 + g0.x1 * u + gm.x1 * m, c1.x2 * x.x1 + c2.x2 * x.x2 + g0.x2 * u + gm.x2 * m};
  }
};

bool inside(double s, double w, double max_step) {
  return w > 0.0 && w * max_step < std::numbers::pi && s > -0.5 * std::hypot(s, w);
}
}  // namespace

bool ForcedModes::response(double s, double w, Eigen::VectorXd& q) const {
  const std::size_t n = t.size();
  q.resize(static_cast<Eigen::Index>(n));
  const double w2 = s * s + w * w;
  PlantState x{};  // x1 answers u; x2 = x1' answers u'; u - w2 x1 - 2 s x2 = x1'' answers u''
  double dt_cached = -1.0;
  Step step(s, w, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    q(static_cast<Eigen::Index>(i)) = input == InputKind::acceleration ? x.x1
                                      : input == InputKind::velocity   ? x.x2
                                                                       : u[i] - w2 * x.x1 - 2.0 * s * x.x2;
    if (i + 1 == n) break;
    const double dt = t[i + 1] - t[i];
    if (std::abs(dt - dt_cached) > 1e-9 * dt) step = Step(s, w, dt_cached = dt);
    x = step(x, u[i], (u[i + 1] - u[i]) / dt);
  }
  return q.allFinite();
}

bool ForcedModes::basis(std::span<const double> s, std::span<const double> w, Eigen::MatrixXd& X) const {
  const auto n = static_cast<Eigen::Index>(t.size());
  X.resize(n, linear_count());
  Eigen::VectorXd q;
  for (Eigen::Index i = 0; i < n; ++i) X(i, 0) = 1.0, X(i, 1) = t[static_cast<std::size_t>(i)] - t[0];
  for (std::size_t k = 0; k < modes; ++k) {
    const Eigen::Index c = 2 + 3 * static_cast<Eigen::Index>(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double tau = X(i, 1), e = std::exp(-s[k] * tau);
      X(i, c) = e * std::cos(w[k] * tau);
      X(i, c + 1) = e * std::sin(w[k] * tau);
    }
    if (!response(s[k], w[k], q)) return false;
    X.col(c + 2) = q;
  }
  return X.allFinite();
}

Eigen::VectorXd ForcedModes::solve_linear(std::span<const double> s, std::span<const double> w, double* rss) const {
  Eigen::MatrixXd X;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(size());
  for (std::size_t k = 0; k < modes; ++k) p(at(k) + 2) = s[k], p(at(k) + 3) = w[k];
  if (!basis(s, w, X)) {
    if (rss != nullptr) *rss = INFINITY;
    return p;
  }
  const Eigen::Map<const Eigen::VectorXd> Y(y.data(), static_cast<Eigen::Index>(y.size()));
  const Eigen::VectorXd lin = X.colPivHouseholderQr().solve(Y);
  if (rss != nullptr) *rss = (Y - X * lin).squaredNorm();
  p.head(2) = lin.head(2);
  for (std::size_t k = 0; k < modes; ++k) {
    const Eigen::Index j = at(k), c = 2 + 3 * static_cast<Eigen::Index>(k);
    p(j) = lin(c), p(j + 1) = lin(c + 1), p(j + 4) = lin(c + 2);
  }
  return p;
}

double ForcedModes::operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) const {
  const auto n = static_cast<Eigen::Index>(t.size());
  r.resize(n);
  if (J != nullptr) J->setZero(n, size());
  Eigen::VectorXd model = Eigen::VectorXd::Constant(n, p(0)), q, up, down;
  for (Eigen::Index i = 0; i < n; ++i) model(i) += p(1) * (t[static_cast<std::size_t>(i)] - t[0]);
  if (J != nullptr) J->col(0).setOnes();
  for (std::size_t k = 0; k < modes; ++k) {
    const Eigen::Index j = at(k);
    const double s = p(j + 2), w = p(j + 3), g = p(j + 4);
    if (!inside(s, w, max_step) || !response(s, w, q)) return INFINITY;
    model += g * q;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double tau = t[static_cast<std::size_t>(i)] - t[0], e = std::exp(-s * tau);
      const double c = std::cos(w * tau), sn = std::sin(w * tau), osc = e * (p(j) * c + p(j + 1) * sn);
      model(i) += osc;
      if (J == nullptr) continue;
      (*J)(i, 1) = tau;
      (*J)(i, j) = e * c, (*J)(i, j + 1) = e * sn;
      (*J)(i, j + 2) = -tau * osc, (*J)(i, j + 3) = tau * e * (-p(j) * sn + p(j + 1) * c);
    }
    if (J == nullptr) continue;
    J->col(j + 4) = q;
    const double h = 1e-6 * std::hypot(s, w);
    if (!response(s + h, w, up) || !response(s - h, w, down)) return INFINITY;
    J->col(j + 2) += g * (up - down) / (2.0 * h);
    if (!response(s, w + h, up) || !response(s, w - h, down)) return INFINITY;
    J->col(j + 3) += g * (up - down) / (2.0 * h);
  }
  const Eigen::Map<const Eigen::VectorXd> Y(y.data(), n);
  r = Y - model;
  return r.allFinite() ? r.squaredNorm() : INFINITY;
}

}  // namespace posicast::detail
