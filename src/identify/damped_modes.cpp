#include "damped_modes.hpp"

#include <cmath>

namespace posicast::detail {

double DampedModes::operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) const {
  const auto n = static_cast<Eigen::Index>(t.size());
  r.resize(n);
  if (J != nullptr) J->resize(n, size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tau = t[static_cast<std::size_t>(i)] - t_ref;
    double model = p(0) + (drift ? p(1) * tau : 0.0);
    if (J != nullptr) {
      (*J)(i, 0) = 1.0;
      if (drift) (*J)(i, 1) = tau;
    }
    for (std::size_t k = 0; k < modes; ++k) {
      const Eigen::Index j = at(k);
      const double e = std::exp(-p(j + 2) * tau);
      const double c = std::cos(p(j + 3) * tau);
      const double s = std::sin(p(j + 3) * tau);
      const double osc = e * (p(j) * c + p(j + 1) * s);
      model += osc;
      if (J != nullptr) {
        (*J)(i, j) = e * c;
        (*J)(i, j + 1) = e * s;
        (*J)(i, j + 2) = -tau * osc;
        (*J)(i, j + 3) = tau * e * (-p(j) * s + p(j + 1) * c);
      }
    }
    r(i) = y[static_cast<std::size_t>(i)] - model;
  }
  return r.squaredNorm();
}

Eigen::MatrixXd DampedModes::basis(std::span<const double> s, std::span<const double> w) const {
  const auto n = static_cast<Eigen::Index>(t.size());
  Eigen::MatrixXd X(n, linear_count());
  const Eigen::Index first = drift ? 2 : 1;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tau = t[static_cast<std::size_t>(i)] - t_ref;
    X(i, 0) = 1.0;
    if (drift) X(i, 1) = tau;
    for (std::size_t k = 0; k < modes; ++k) {
      const double e = std::exp(-s[k] * tau);
      X(i, first + 2 * static_cast<Eigen::Index>(k)) = e * std::cos(w[k] * tau);
      X(i, first + 2 * static_cast<Eigen::Index>(k) + 1) = e * std::sin(w[k] * tau);
    }
  }
  return X;
}

Eigen::VectorXd DampedModes::solve_linear(std::span<const double> s, std::span<const double> w, double* rss) const {
  const Eigen::MatrixXd X = basis(s, w);
  const Eigen::Map<const Eigen::VectorXd> Y(y.data(), static_cast<Eigen::Index>(y.size()));
  const Eigen::VectorXd lin = (X.transpose() * X).ldlt().solve(X.transpose() * Y);
  if (rss != nullptr) *rss = (Y - X * lin).squaredNorm();
  Eigen::VectorXd p(size());
  const Eigen::Index first = drift ? 2 : 1;
  p.head(first) = lin.head(first);
  for (std::size_t k = 0; k < modes; ++k) {
    const Eigen::Index j = at(k);
    p(j) = lin(first + 2 * static_cast<Eigen::Index>(k));
    p(j + 1) = lin(first + 2 * static_cast<Eigen::Index>(k) + 1);
    p(j + 2) = s[k];
    p(j + 3) = w[k];
  }
  return p;
}

Amplitude amplitude_of(double a, double b, const Eigen::Matrix2d& cov_ab) {
  Amplitude A{std::hypot(a, b), 0.0};
  if (A.value > 0.0) {
    const Eigen::Vector2d g(a / A.value, b / A.value);
    A.sigma = std::sqrt(std::max(0.0, g.dot(cov_ab * g)));
  } else {
    A.sigma = std::sqrt(std::max(0.0, 0.5 * cov_ab.trace()));
  }
  return A;
}

NaturalMode natural_mode(double s, double w, const Eigen::Matrix2d& cov_sw) {
  NaturalMode m;
  m.wn = std::hypot(s, w);
  m.zeta = s / m.wn;
  const Eigen::Vector2d gw(s / m.wn, w / m.wn);  // d wn / d (s, w)
  const double w3 = m.wn * m.wn * m.wn;
  const Eigen::Vector2d gz(w * w / w3, -s * w / w3);  // d zeta / d (s, w)
  m.wn_sigma = std::sqrt(std::max(0.0, gw.dot(cov_sw * gw)));
  m.zeta_sigma = std::sqrt(std::max(0.0, gz.dot(cov_sw * gz)));
  return m;
}

}  // namespace posicast::detail
