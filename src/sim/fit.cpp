#include "posicast/sim/fit.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "posicast/analysis/check.hpp"

namespace posicast {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

void check_samples(std::span<const double> t, std::span<const double> y, std::size_t min) {
  if (t.size() != y.size()) throw Error(fmt::format("fit: {} times but {} values", t.size(), y.size()));
  if (t.size() < min) throw Error(fmt::format("fit: needs at least {} samples, got {}", min, t.size()));
  for (std::size_t i = 0; i < t.size(); ++i)
    if (!std::isfinite(t[i]) || !std::isfinite(y[i])) throw Error("fit: samples must be finite");
}

// Columns 1, e cos, e sin of the linear part for given (wd, sigma).
MatrixXd linear_basis(std::span<const double> t, double t_ref, double wd, double sigma) {
  MatrixXd X(t.size(), 3);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double tau = t[i] - t_ref;
    const double e = std::exp(-sigma * tau);
    X(i, 0) = 1.0;
    X(i, 1) = e * std::cos(wd * tau);
    X(i, 2) = e * std::sin(wd * tau);
  }
  return X;
}

void finish_amplitude(SinusoidFit& f, double a, double b, const Eigen::Matrix2d& cov_ab) {
  f.amplitude = std::hypot(a, b);
  f.ab_sigma_max = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov_ab).eigenvalues()(1)));
  f.phase = std::atan2(-b, a);
  if (f.amplitude > 0.0) {
    const Eigen::Vector2d g(a / f.amplitude, b / f.amplitude);
    f.amplitude_sigma = std::sqrt(std::max(0.0, g.dot(cov_ab * g)));
  } else {
    f.amplitude_sigma = std::sqrt(std::max(0.0, 0.5 * cov_ab.trace()));
  }
}
}  // namespace

SinusoidFit fit_amplitude(std::span<const double> t, std::span<const double> y, double t_ref,
                          double wd, double sigma) {
  check_samples(t, y, 4);
  require(check::positive(wd), "fit wd");
  require(check::finite(sigma), "fit sigma");
  const MatrixXd X = linear_basis(t, t_ref, wd, sigma);
  const VectorXd Y = Eigen::Map<const VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
  const Eigen::Matrix3d XtX = X.transpose() * X;
  const Eigen::Vector3d p = XtX.ldlt().solve(X.transpose() * Y);
  const double rss = (Y - X * p).squaredNorm();
  const double s2 = rss / static_cast<double>(t.size() - 3);
  const Eigen::Matrix3d cov = s2 * XtX.inverse();
  SinusoidFit f;
  f.offset = p(0);
  f.wd = wd;
  f.sigma = sigma;
  f.wn = std::hypot(wd, sigma);
  f.zeta = sigma / f.wn;
  f.residual_rms = std::sqrt(rss / static_cast<double>(t.size()));
  f.samples = t.size();
  finish_amplitude(f, p(1), p(2), cov.block<2, 2>(1, 1));
  return f;
}

SinusoidFit fit_damped_sinusoid(std::span<const double> t, std::span<const double> y, double t_ref,
                                double wd_guess, double sigma_guess) {
  check_samples(t, y, 8);
  require(check::positive(wd_guess), "fit wd guess");
  const auto n = static_cast<Eigen::Index>(t.size());
  const VectorXd Y = Eigen::Map<const VectorXd>(y.data(), n);

  // Start from the best frequency on a grid (the linear part solved exactly at each point).
  double best_w = wd_guess;
  double best_rss = INFINITY;
  for (int k = 0; k <= 240; ++k) {
    const double w = wd_guess * (0.7 + 0.6 * k / 240.0);
    const MatrixXd X = linear_basis(t, t_ref, w, sigma_guess);
    const Eigen::Vector3d p = (X.transpose() * X).ldlt().solve(X.transpose() * Y);
    const double rss = (Y - X * p).squaredNorm();
    if (rss < best_rss) {
      best_rss = rss;
      best_w = w;
    }
  }
  const SinusoidFit start = fit_amplitude(t, y, t_ref, best_w, sigma_guess);
  const double a0 = start.amplitude * std::cos(start.phase);
  const double b0 = -start.amplitude * std::sin(start.phase);
  Eigen::Matrix<double, 5, 1> p;  // c, a, b, sigma, wd
  p << start.offset, a0, b0, sigma_guess, best_w;

  auto evaluate = [&](const Eigen::Matrix<double, 5, 1>& q, VectorXd& r, MatrixXd* J) {
    r.resize(n);
    if (J != nullptr) J->resize(n, 5);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double tau = t[static_cast<std::size_t>(i)] - t_ref;
      const double e = std::exp(-q(3) * tau);
      const double c = std::cos(q(4) * tau);
      const double s = std::sin(q(4) * tau);
      const double osc = e * (q(1) * c + q(2) * s);
      r(i) = Y(i) - q(0) - osc;
      if (J != nullptr) {
        (*J)(i, 0) = 1.0;
        (*J)(i, 1) = e * c;
        (*J)(i, 2) = e * s;
        (*J)(i, 3) = -tau * osc;
        (*J)(i, 4) = tau * e * (-q(1) * s + q(2) * c);
      }
    }
    return r.squaredNorm();
  };

  VectorXd r;
  MatrixXd J;
  double rss = evaluate(p, r, &J);
  double lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < 200 && !converged; ++it) {
    const Eigen::Matrix<double, 5, 5> JtJ = J.transpose() * J;
    const Eigen::Matrix<double, 5, 1> g = J.transpose() * r;
    Eigen::Matrix<double, 5, 5> A = JtJ;
    A.diagonal() += lambda * JtJ.diagonal();
    const Eigen::Matrix<double, 5, 1> step = A.ldlt().solve(g);
    const Eigen::Matrix<double, 5, 1> trial = p + step;
    VectorXd r_trial;
    const double rss_trial = evaluate(trial, r_trial, nullptr);
    if (rss_trial <= rss) {
      converged = (rss - rss_trial) <= 1e-14 * rss || step.norm() <= 1e-13 * (1.0 + p.norm());
      p = trial;
      rss = evaluate(p, r, &J);
      lambda = std::max(lambda / 10.0, 1e-12);
    } else {
      lambda *= 10.0;
      if (lambda > 1e12) converged = true;  // no further decrease possible: at the minimum
    }
  }
  if (!converged) throw Error("fit: damped-sinusoid fit did not converge");

  const double s2 = rss / static_cast<double>(n - 5);
  const Eigen::Matrix<double, 5, 5> cov = s2 * (J.transpose() * J).inverse();
  SinusoidFit f;
  f.offset = p(0);
  f.sigma = p(3);
  f.wd = p(4);
  f.sigma_sigma = std::sqrt(cov(3, 3));
  f.wd_sigma = std::sqrt(cov(4, 4));
  f.wn = std::hypot(f.sigma, f.wd);
  f.zeta = f.sigma / f.wn;
  const double w3 = f.wn * f.wn * f.wn;
  const Eigen::Vector2d gz(f.wd * f.wd / w3, -f.sigma * f.wd / w3);  // d zeta / d (sigma, wd)
  f.zeta_sigma = std::sqrt(std::max(0.0, gz.dot(cov.block<2, 2>(3, 3) * gz)));
  f.residual_rms = std::sqrt(rss / static_cast<double>(n));
  f.samples = t.size();
  finish_amplitude(f, p(1), p(2), cov.block<2, 2>(1, 1));
  return f;
}

}  // namespace posicast
