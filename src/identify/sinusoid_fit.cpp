#include "posicast/identify/sinusoid_fit.hpp"

#include <cmath>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "damped_modes.hpp"
#include "levenberg_marquardt.hpp"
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

// Offset plus one mode, no drift: parameters c, a, b, sigma, wd.
detail::DampedModes one_mode(std::span<const double> t, std::span<const double> y, double t_ref) {
  return {t, y, t_ref, false, 1};
}

void finish_amplitude(SinusoidFit& f, double a, double b, const Eigen::Matrix2d& cov_ab) {
  const detail::Amplitude A = detail::amplitude_of(a, b, cov_ab);
  f.amplitude = A.value;
  f.amplitude_sigma = A.sigma;
  f.ab_sigma_max = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov_ab).eigenvalues()(1)));
  f.phase = std::atan2(-b, a);
}
}  // namespace

SinusoidFit fit_amplitude(std::span<const double> t, std::span<const double> y, double t_ref, double wd, double sigma) {
  check_samples(t, y, 4);
  require(check::positive(wd), "fit wd");
  require(check::finite(sigma), "fit sigma");
  const detail::DampedModes model = one_mode(t, y, t_ref);
  const MatrixXd X = model.basis({&sigma, 1}, {&wd, 1});
  double rss = 0.0;
  const VectorXd p = model.solve_linear({&sigma, 1}, {&wd, 1}, &rss);
  const double s2 = rss / static_cast<double>(t.size() - 3);
  const Eigen::Matrix3d cov = s2 * (X.transpose() * X).inverse();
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

SinusoidFit fit_damped_sinusoid(std::span<const double> t, std::span<const double> y, double t_ref, double wd_guess,
                                double sigma_guess) {
  check_samples(t, y, 8);
  require(check::positive(wd_guess), "fit wd guess");
  const detail::DampedModes model = one_mode(t, y, t_ref);

  // Start from the best frequency on a grid (the linear part solved exactly at each point).
  double best_w = wd_guess;
  double best_rss = INFINITY;
  for (int k = 0; k <= 240; ++k) {
    const double w = wd_guess * (0.7 + 0.6 * k / 240.0);
    double rss = 0.0;
    model.solve_linear({&sigma_guess, 1}, {&w, 1}, &rss);
    if (rss < best_rss) {
      best_rss = rss;
      best_w = w;
    }
  }
  const detail::LeastSquares fit =
      detail::levenberg_marquardt(model, model.solve_linear({&sigma_guess, 1}, {&best_w, 1}, nullptr));
  if (!fit.converged) throw Error("fit: damped-sinusoid fit did not converge");

  const MatrixXd cov = fit.covariance();
  SinusoidFit f;
  f.offset = fit.p(0);
  f.sigma = fit.p(3);
  f.wd = fit.p(4);
  f.sigma_sigma = std::sqrt(cov(3, 3));
  f.wd_sigma = std::sqrt(cov(4, 4));
  const detail::NaturalMode m = detail::natural_mode(f.sigma, f.wd, cov.block<2, 2>(3, 3));
  f.wn = m.wn;
  f.zeta = m.zeta;
  f.zeta_sigma = m.zeta_sigma;
  f.residual_rms = std::sqrt(fit.rss / static_cast<double>(t.size()));
  f.samples = t.size();
  finish_amplitude(f, fit.p(1), fit.p(2), cov.block<2, 2>(1, 1));
  return f;
}

}  // namespace posicast
