#pragma once
// Private to posicast::identify: what the mode fits (mode_fit.cpp, forced_fit.cpp) share: the
// periodogram's peak as a start, its refinement on a grid with the linear part solved, the modes'
// estimates from a fit's parameters and covariance, and the checks every fitted mode must pass.
// A model here has solve_linear(s, w, &rss) and at(k), the index of mode k's [a, b, s, w].
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "gls.hpp"
#include "posicast/identify/mode_fit.hpp"

namespace posicast::detail {

inline constexpr std::size_t min_samples = 20;  // per mode
inline constexpr double two_pi = 2.0 * std::numbers::pi;

// Throws Error unless 1 <= modes <= max_modes, t and y are as long, hold min_samples per mode, are
// finite and t increases.
void check_log(std::span<const double> t, std::span<const double> y, std::size_t modes);

// The angular frequency (rad/s) of the periodogram's highest peak of x (samples dt apart, zero-
// padded 8 times, or to 2^18 points and at least twice for long logs; divided by that of `by` where given, regularized
// at 1e-3 of its peak), above one cycle per window and below Nyquist, at least `gap` rad/s from each of `avoid`. 0 if
// none.
double strongest(const Eigen::VectorXd& x, double dt, std::span<const double> avoid, double gap,
                 const Eigen::VectorXd* by = nullptr);

// The start for mode k at w0: the lowest residual over w0 times each of `scales` and each damping
// ratio of `zetas`, the linear part solved at each point; its residual sum of squares into *rss.
template <class Model>
Eigen::VectorXd refine(const Model& model, std::vector<double> s, std::vector<double> w, std::size_t k, double w0,
                       std::span<const double> zetas, std::span<const double> scales, double* rss = nullptr) {
  double best_rss = INFINITY, best_s = 0.0, best_w = w0;
  for (double scale : scales)
    for (double zeta : zetas) {
      w[k] = scale * w0;
      s[k] = zeta * w[k];
      double r = 0.0;
      model.solve_linear(s, w, &r);
      if (r < best_rss) best_rss = r, best_s = s[k], best_w = w[k];
    }
  s[k] = best_s;
  w[k] = best_w;
  if (rss != nullptr) *rss = best_rss;
  return model.solve_linear(s, w, nullptr);
}

// refine()'s scales for a start at the peak itself.
inline constexpr std::array<double, 1> at_peak{1.0};

// The rates (s_k, w_k) of a fit's parameters, mode by mode.
template <class Model>
void rates_of(const Model& model, const Eigen::VectorXd& p, std::vector<double>& s, std::vector<double>& w) {
  s.clear();
  w.clear();
  for (std::size_t k = 0; k < model.modes; ++k)
    s.push_back(p(model.at(k) + 2)), w.push_back(std::abs(p(model.at(k) + 3)));
}

// Mode k's estimate from parameters p and their covariance (gain at at(k) + 4 when `gain`).
ModeEstimate estimate(const Eigen::VectorXd& p, const Eigen::MatrixXd& cov, Eigen::Index j, bool gain);

// The amplitude, in its sigmas, that noise alone exceeds with probability 1% somewhere among the
// ~n/2 frequencies searched.
double significance_threshold(std::size_t n);

// Throws Error unless mode k (of `modes`) is finite, decays (zeta >= -3 sigma), lies below
// Nyquist with 1.5 periods in the window and, when `amplitude_significant`, has an amplitude
// above significance_threshold(n) of its sigmas.
void check_mode(const ModeEstimate& e, std::size_t k, std::size_t modes, std::size_t n, double duration, double dt,
                bool amplitude_significant);

// The modes sorted by frequency and checked, each adjacent pair resolved (3 combined sigmas).
void check_modes(std::vector<ModeEstimate>& modes, std::size_t n, double duration, double dt,
                 bool amplitude_significant);

// The warning for residuals not white even as the noise model (Ljung-Box p < 0.001), or "".
std::string whiteness_warning(const NoiseModel& noise);

}  // namespace posicast::detail
