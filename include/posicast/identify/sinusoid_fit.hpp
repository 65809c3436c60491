#pragma once
// A residual oscillation of known rough frequency from measured samples: least-squares fit of
//   y(t) = c + e^{-sigma (t - t_ref)} [a cos(wd (t - t_ref)) + b sin(wd (t - t_ref))],
// reporting the amplitude hypot(a, b) at t_ref and 1-sigma uncertainties from the fit's
// covariance s^2 (J^T J)^{-1}, s^2 = RSS / (N - parameters).
// (Used by the crane procedures of sim/experiment.hpp; identify/mode_fit.hpp finds the frequency
// itself and fits a drift too.)
// Contract: t in s, strictly increasing, same length as y; rates in rad/s. Pure (allocates its
// work); throws Error as stated per function.
#include <cstddef>
#include <span>

namespace posicast {

struct SinusoidFit {
  double amplitude = 0.0;        // envelope at t_ref
  double amplitude_sigma = 0.0;  // 1-sigma, linearized (valid when amplitude >> sigma)
  double ab_sigma_max = 0.0;     // 1-sigma of (a, b) along its worst direction
  double phase = 0.0;            // y - c = amplitude e^{-sigma tau} cos(wd tau + phase)
  double offset = 0.0;
  double wd = 0.0;
  double wd_sigma = 0.0;
  double sigma = 0.0;  // decay rate zeta*wn
  double sigma_sigma = 0.0;
  double wn = 0.0;
  double zeta = 0.0;
  double zeta_sigma = 0.0;
  double residual_rms = 0.0;
  std::size_t samples = 0;
};

// Fits all five parameters (Levenberg-Marquardt from a grid search over wd in
// [0.7, 1.3] * wd_guess). Throws Error with fewer than 8 samples or without convergence.
SinusoidFit fit_damped_sinusoid(std::span<const double> t, std::span<const double> y, double t_ref, double wd_guess,
                                double sigma_guess = 0.0);

// Fits offset and amplitude with wd and sigma known (e.g. identified from a reference move):
// a linear least-squares problem, well posed even when the oscillation is buried in noise.
SinusoidFit fit_amplitude(std::span<const double> t, std::span<const double> y, double t_ref, double wd, double sigma);

}  // namespace posicast
