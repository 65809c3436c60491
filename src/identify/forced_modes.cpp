#include "forced_modes.hpp"

#include <cmath>
#include <complex>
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

// e^{-s tau_i} cos(w tau_i) and sin into c and sn: exact every 256 samples, between them the
// previous value turned by e^{(-s + i w) dt}, dt the step (recomputed where a step differs by more
// than 1e-12 from the last): a relative error of a few hundred roundings at most, five times
// faster than exp, cos and sin at every sample.
void phasors(std::span<const double> t, double s, double w, Eigen::VectorXd& c, Eigen::VectorXd& sn) {
  const auto n = static_cast<Eigen::Index>(t.size());
  c.resize(n), sn.resize(n);
  std::complex<double> z, turn;
  double dt = -1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (i % 256 == 0) {
      const double tau = t[k] - t[0];
      z = std::exp(-s * tau) * std::complex<double>(std::cos(w * tau), std::sin(w * tau));
    } else {
      z *= turn;
    }
    c(i) = z.real(), sn(i) = z.imag();
    if (i + 1 < n && std::abs((t[k + 1] - t[k]) - dt) > 1e-12 * dt) {
      dt = t[k + 1] - t[k];
      turn = std::exp(std::complex<double>(-s * dt, w * dt));
    }
  }
}

bool inside(double s, double w, double max_step) {
  return w > 0.0 && w * max_step < std::numbers::pi && s > -0.5 * std::hypot(s, w);
}
}  // namespace

bool ForcedModes::response(double s, double w, Eigen::VectorXd& q) const {
  const std::size_t n = t.size();
  q.resize(static_cast<Eigen::Index>(n));
  const double w2 = s * s + w * w;
  PlantState x{};  // x1 answers u; x2 = x1' answers u'; u - w2 x1 - 2 s x2 = x1'' answers u''
  double dt_cached = n > 1 ? t[1] - t[0] : 1.0;  // the first step's coefficients, recomputed when a step differs
  Step step(s, w, dt_cached);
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

bool ForcedModes::basis(std::span<const double> s, std::span<const double> w) const {
  const auto n = static_cast<Eigen::Index>(t.size());
  Eigen::MatrixXd& X = work.X;
  X.resize(n, linear_count());
  for (Eigen::Index i = 0; i < n; ++i) X(i, 0) = 1.0, X(i, 1) = t[static_cast<std::size_t>(i)] - t[0];
  for (std::size_t k = 0; k < modes; ++k) {
    const Eigen::Index c = 2 + 3 * static_cast<Eigen::Index>(k);
    phasors(t, s[k], w[k], work.ec, work.es);
    X.col(c) = work.ec, X.col(c + 1) = work.es;
    if (!response(s[k], w[k], work.q)) return false;
    X.col(c + 2) = work.q;
  }
  return X.allFinite();
}

Eigen::VectorXd ForcedModes::solve_linear(std::span<const double> s, std::span<const double> w, double* rss) const {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(size());
  for (std::size_t k = 0; k < modes; ++k) p(at(k) + 2) = s[k], p(at(k) + 3) = w[k];
  if (!basis(s, w)) {
    if (rss != nullptr) *rss = INFINITY;
    return p;
  }
  const Eigen::MatrixXd& X = work.X;
  const Eigen::Map<const Eigen::VectorXd> Y(y.data(), static_cast<Eigen::Index>(y.size()));
  // The normal equations with the columns scaled to unit norm (their scales differ by the log's
  // length in tau and by the gain's units): well conditioned, and far cheaper than QR on 10^5 rows.
  const Eigen::MatrixXd G = X.transpose() * X;
  const Eigen::VectorXd b = X.transpose() * Y;
  const Eigen::VectorXd norm = G.diagonal().cwiseSqrt().cwiseMax(1e-300);
  const Eigen::MatrixXd Gs = norm.cwiseInverse().asDiagonal() * G * norm.cwiseInverse().asDiagonal();
  const Eigen::VectorXd lin = Gs.ldlt().solve(b.cwiseQuotient(norm)).cwiseQuotient(norm);
  if (rss != nullptr) {
    work.model = Y;
    work.model.noalias() -= X * lin;
    *rss = work.model.squaredNorm();
  }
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
  if (J != nullptr) J->resize(n, size());  // every column is written below
  Eigen::VectorXd &model = work.model, &q = work.q, &up = work.up, &down = work.down, &ec = work.ec, &es = work.es;
  model.setConstant(n, p(0));
  for (Eigen::Index i = 0; i < n; ++i) model(i) += p(1) * (t[static_cast<std::size_t>(i)] - t[0]);
  if (J != nullptr) {
    J->col(0).setOnes();
    for (Eigen::Index i = 0; i < n; ++i) (*J)(i, 1) = t[static_cast<std::size_t>(i)] - t[0];
  }
  for (std::size_t k = 0; k < modes; ++k) {
    const Eigen::Index j = at(k);
    const double s = p(j + 2), w = p(j + 3), g = p(j + 4);
    if (!inside(s, w, max_step) || !response(s, w, q)) return INFINITY;
    model += g * q;
    phasors(t, s, w, ec, es);
    model += p(j) * ec + p(j + 1) * es;
    if (J == nullptr) continue;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double tau = (*J)(i, 1);
      (*J)(i, j + 2) = -tau * (p(j) * ec(i) + p(j + 1) * es(i));
      (*J)(i, j + 3) = tau * (-p(j) * es(i) + p(j + 1) * ec(i));
    }
    J->col(j) = ec, J->col(j + 1) = es, J->col(j + 4) = q;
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
