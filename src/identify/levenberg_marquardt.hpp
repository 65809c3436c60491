#pragma once
// Private to posicast::identify: Levenberg-Marquardt with Marquardt's diagonal scaling, shared by
// every nonlinear least-squares fit of the layer (sinusoid_fit.cpp, mode_fit.cpp).
// Contract: `evaluate(p, r, J)` fills the residuals r = y - model(p) (size n) and, when J is not
// null, the Jacobian of the model d model / d p (n x p.size()), and returns r.squaredNorm().
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace posicast::detail {

struct LeastSquares {
  Eigen::VectorXd p;       // the parameters at the minimum
  Eigen::VectorXd r;       // residuals there
  Eigen::MatrixXd J;       // the model's Jacobian there
  double rss = 0.0;        // r.squaredNorm()
  bool converged = false;  // false: the iteration limit was reached still decreasing
  // s^2 (J^T J)^{-1}, s^2 = rss / (n - parameters): the covariance of p for white noise.
  Eigen::MatrixXd covariance() const {
    const auto n = static_cast<double>(r.size());
    const auto k = static_cast<double>(p.size());
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    return rss / (n - k) * JtJ.ldlt().solve(Eigen::MatrixXd::Identity(p.size(), p.size()));
  }
};

// Minimizes |r(p)|^2 from p0. `evaluate` returns a non-finite sum where the model (or, asked for
// it, its Jacobian) does not exist: such a trial step is refused, and at the start or at an
// accepted step it ends the fit unconverged. Converged when a step lowers the sum by less than 1e-14 of it or is
// below 1e-13 of |p|, or when no damping (lambda up to 1e12) lowers it any more.
template <class Evaluate>
LeastSquares levenberg_marquardt(Evaluate&& evaluate, Eigen::VectorXd p0, int max_iterations = 200) {
  LeastSquares s;
  s.p = std::move(p0);
  s.rss = evaluate(s.p, s.r, &s.J);
  if (!std::isfinite(s.rss)) return s;  // not converged: no model at the start (or no Jacobian there)
  double lambda = 1e-3;
  Eigen::VectorXd r_trial;
  for (int it = 0; it < max_iterations && !s.converged; ++it) {
    const Eigen::MatrixXd JtJ = s.J.transpose() * s.J;
    Eigen::MatrixXd A = JtJ;
    A.diagonal() += lambda * JtJ.diagonal();
    const Eigen::VectorXd step = A.ldlt().solve(s.J.transpose() * s.r);
    const Eigen::VectorXd trial = s.p + step;
    const double rss_trial = evaluate(trial, r_trial, nullptr);
    if (std::isfinite(rss_trial) && rss_trial <= s.rss) {
      s.converged = (s.rss - rss_trial) <= 1e-14 * s.rss || step.norm() <= 1e-13 * (1.0 + s.p.norm());
      s.p = trial;
      s.rss = evaluate(s.p, s.r, &s.J);
      if (!std::isfinite(s.rss)) {  // the model, but not its Jacobian, at the step: stop, not converged
        s.converged = false;
        break;
      }
      lambda = std::max(lambda / 10.0, 1e-12);
    } else {
      lambda *= 10.0;
      if (lambda > 1e12) s.converged = true;  // no further decrease possible: at the minimum
    }
  }
  return s;
}

}  // namespace posicast::detail
