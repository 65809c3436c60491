#pragma once
// Private to posicast::identify: least squares with the residuals' colour modelled (feasible
// generalized least squares). Fit by Levenberg-Marquardt as if the noise were white; model the
// residuals as AR(p) (identify/noise_model.hpp); refit with residuals and Jacobian whitened by its
// filter, twice re-estimating the filter from the new residuals. The covariance is then
// s_e^2 (J_w^T J_w)^{-1} of the whitened problem: for AR noise what white-noise least squares
// gives for white noise, where the plain s^2 (J^T J)^{-1} is too small by about
// (1 + phi) / (1 - phi) for a slow AR(1) (3.5x in sigma at phi = 0.9).
#include <cmath>
#include <span>

#include <Eigen/Dense>

#include "levenberg_marquardt.hpp"
#include "posicast/identify/noise_model.hpp"

namespace posicast::detail {

// The model's residuals and Jacobian, whitened: rows p .. n-1 of (1 - sum_j phi_j L^j) applied.
template <class Model>
struct Whitened {
  const Model& model;
  std::span<const double> ar;
  mutable Eigen::VectorXd raw;
  mutable Eigen::MatrixXd raw_J;

  double operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) const {
    const double rss = model(p, raw, J != nullptr ? &raw_J : nullptr);
    const Eigen::Index q = static_cast<Eigen::Index>(ar.size()), n = raw.size();
    r.resize(n - q);
    if (!std::isfinite(rss)) return rss;
    whiten(ar, std::span<const double>(raw.data(), static_cast<std::size_t>(n)),
           std::span<double>(r.data(), static_cast<std::size_t>(n - q)));
    if (J != nullptr) {
      *J = raw_J.bottomRows(n - q);
      for (Eigen::Index j = 1; j <= q; ++j)
        J->noalias() -= ar[static_cast<std::size_t>(j - 1)] * raw_J.middleRows(q - j, n - q);
    }
    return r.squaredNorm();
  }
};

struct NoisyFit {
  LeastSquares fit;     // of the whitened problem (the plain one for white noise): p, covariance()
  Eigen::VectorXd raw;  // the residuals y - model(p), not whitened
  NoiseModel noise;     // the residuals' model at p
};

template <class Model>
NoisyFit fit_with_noise(const Model& model, Eigen::VectorXd p0, std::size_t max_order = 10) {
  NoisyFit out;
  out.fit = levenberg_marquardt(model, std::move(p0));
  out.raw = out.fit.r;
  if (!out.fit.converged) return out;
  out.noise = fit_noise(std::span<const double>(out.raw.data(), static_cast<std::size_t>(out.raw.size())), max_order);
  for (int pass = 0; pass < 2 && !out.noise.ar.empty(); ++pass) {
    const Whitened<Model> whitened{model, out.noise.ar, {}, {}};
    const LeastSquares next = levenberg_marquardt(whitened, out.fit.p);
    if (!next.converged) break;
    model(next.p, out.raw, nullptr);
    out.fit = next;
    out.noise = fit_noise(std::span<const double>(out.raw.data(), static_cast<std::size_t>(out.raw.size())), max_order);
  }
  if (!out.noise.ar.empty()) {  // the whitened problem at p with the final filter: its covariance
    const Whitened<Model> whitened{model, out.noise.ar, {}, {}};
    out.fit.rss = whitened(out.fit.p, out.fit.r, &out.fit.J);
  } else if (out.fit.r.size() != out.raw.size()) {
    out.fit.rss = model(out.fit.p, out.fit.r, &out.fit.J);
  }
  return out;
}

}  // namespace posicast::detail
