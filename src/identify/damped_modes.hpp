#pragma once
// Private to posicast::identify: the model shared by the layer's fits of decaying oscillations,
//   y(t) = c0 [+ c1 tau] + sum_k e^{-s_k tau} (a_k cos(w_k tau) + b_k sin(w_k tau)),  tau = t - t_ref,
// with parameters [c0, (c1), a_1, b_1, s_1, w_1, a_2, ...] (s in 1/s, w in rad/s), its residuals
// and Jacobian for levenberg_marquardt.hpp, and its linear part solved for given rates.
#include <cstddef>
#include <span>

#include <Eigen/Dense>

namespace posicast::detail {

struct DampedModes {
  std::span<const double> t, y;
  double t_ref = 0.0;
  bool drift = false;
  std::size_t modes = 1;

  Eigen::Index linear_count() const { return (drift ? 2 : 1) + 2 * static_cast<Eigen::Index>(modes); }
  Eigen::Index size() const { return linear_count() + 2 * static_cast<Eigen::Index>(modes); }
  Eigen::Index at(std::size_t mode) const { return (drift ? 2 : 1) + 4 * static_cast<Eigen::Index>(mode); }  // a_k

  // Residuals y - model(p) into r and, with J, the model's Jacobian; returns the squared norm.
  double operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) const;

  // The columns 1, (tau), e cos, e sin per mode, for the rates s[k], w[k].
  Eigen::MatrixXd basis(std::span<const double> s, std::span<const double> w) const;
  // The full parameter vector with the linear part solved by least squares for the rates s, w;
  // its residual sum of squares into *rss.
  Eigen::VectorXd solve_linear(std::span<const double> s, std::span<const double> w, double* rss) const;
};

// hypot(a, b) and its linearized 1-sigma from the covariance of (a, b) (at a = b = 0, the
// root-mean of the two variances).
struct Amplitude {
  double value = 0.0, sigma = 0.0;
};
Amplitude amplitude_of(double a, double b, const Eigen::Matrix2d& cov_ab);

// wn = hypot(s, w), zeta = s / wn and their linearized 1-sigma from the covariance of (s, w).
struct NaturalMode {
  double wn = 0.0, wn_sigma = 0.0, zeta = 0.0, zeta_sigma = 0.0;
};
NaturalMode natural_mode(double s, double w, const Eigen::Matrix2d& cov_sw);

}  // namespace posicast::detail
