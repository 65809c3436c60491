#pragma once
// Private to posicast::identify: the forced-response model of identify/forced_fit.hpp,
//   y = c0 + c1 tau + sum_k [ e^{-s_k tau} (a_k cos w_k tau + b_k sin w_k tau) + g_k q_k(s_k, w_k) ],
// parameters [c0, c1, a_1, b_1, s_1, w_1, g_1, a_2, ...], its residuals and Jacobian for
// levenberg_marquardt.hpp (the q columns' derivatives by central differences: step 1e-6 wn,
// relative error ~1e-8), and its linear part solved for given rates.
#include <cstddef>
#include <span>

#include <Eigen/Dense>

#include "posicast/identify/forced_fit.hpp"

namespace posicast::detail {

struct ForcedModes {
  std::span<const double> t, y, u;
  InputKind input = InputKind::velocity;
  std::size_t modes = 1;
  double max_step = 0.0;  // the log's largest step, s: bounds w below pi / max_step
  // Work arrays of the log's length, kept between calls: a fit evaluates the model hundreds of
  // times, and fresh arrays of 10^5 rows cost more in page faults than the arithmetic.
  struct Work {
    Eigen::MatrixXd X;
    Eigen::VectorXd q, up, down, ec, es, model;
  };
  mutable Work work{};

  Eigen::Index linear_count() const { return 2 + 3 * static_cast<Eigen::Index>(modes); }
  Eigen::Index size() const { return 2 + 5 * static_cast<Eigen::Index>(modes); }
  Eigen::Index at(std::size_t mode) const { return 2 + 5 * static_cast<Eigen::Index>(mode); }  // a_k

  // q for poles -s +- i w at the log's times into q; false if it is not finite (growth overflowed).
  bool response(double s, double w, Eigen::VectorXd& q) const;
  // Residuals y - model(p) and, with J, the Jacobian; INFINITY outside the bounds
  // (0 < w < pi / max_step, zeta > -0.5) or where the response overflows.
  double operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) const;
  // The columns 1, tau, e cos, e sin, q per mode into work.X; false where a response is not finite.
  bool basis(std::span<const double> s, std::span<const double> w) const;
  // Parameters with the linear part solved (scaled normal equations) for the rates; rss INFINITY where basis fails.
  Eigen::VectorXd solve_linear(std::span<const double> s, std::span<const double> w, double* rss) const;
};

}  // namespace posicast::detail
