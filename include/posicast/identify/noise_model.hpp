#pragma once
// The noise left in a fit's residuals, modelled as an autoregressive process so that the fit's
// uncertainties stay honest when it is coloured (a filtered sensor, a structure swaying in the
// wind): AR(p), r_t = sum_j phi_j r_{t-j} + e_t with e white. The order p in 0..max_order is the
// one with the lowest BIC (n ln s_p^2 + p ln n), its coefficients by Burg's method (stable for any
// data, unbiased where Yule-Walker is not near |phi| -> 1). The fits whiten their residuals and
// Jacobian with the filter (feasible generalized least squares, identify/mode_fit.hpp). Whiteness
// of the innovations e: Ljung-Box Q over h lags, its p-value from chi^2 with h - p degrees of
// freedom (Wilson-Hilferty's cube-root normal approximation: within 0.003 of the exact p for 10+
// degrees of freedom, ample for a warning at p < 0.001).
// Contract: residuals finite; pure; allocates its work.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace posicast {

struct NoiseModel {
  std::vector<double> ar;    // phi_1 .. phi_p; empty: white noise
  double sigma = 0.0;        // standard deviation of the innovations e, units of the residuals
  double whiteness_p = 1.0;  // Ljung-Box: the probability of a Q this large if e is white
  std::size_t lags = 0;      // h, the lags Ljung-Box sums (0: too few samples to test)
  std::string name() const;  // "white" or "AR(p)"
};

// The AR model of r (mean removed) with the order BIC chooses, at most max_order and n / 10.
NoiseModel fit_noise(std::span<const double> r, std::size_t max_order = 10);

// The innovations e_t = r_t - sum_j ar_j r_{t-j} for t = p .. n-1 (out holds n - p values).
void whiten(std::span<const double> ar, std::span<const double> r, std::span<double> out) noexcept;

// P(chi^2 with k degrees of freedom > q), by Wilson-Hilferty.
double chi2_survival(double q, double k);

// Ljung-Box's p-value for white e over `lags` lags, `fitted` of the degrees of freedom used up.
double ljung_box_p(std::span<const double> e, std::size_t lags, std::size_t fitted);

}  // namespace posicast
