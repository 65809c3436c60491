#pragma once
// The lightly damped modes of a machine from a logged free decay (a crane's sway after a move, a
// CNC axis ringing after a stop), found without hints. The model, tau = t - t_0 (the window's first
// sample):
//   y(t) = offset + drift tau + sum_k e^{-zeta_k wn_k tau} (a_k cos(wd_k tau) + b_k sin(wd_k tau)),
//   wd_k = wn_k sqrt(1 - zeta_k^2),
// noise on y, white or coloured (AR(p), identify/noise_model.hpp). The drift is a nuisance
// parameter: fitted, so that a slow drift of the sensor neither biases the modes nor makes the
// residuals correlated. Initial guess from the data: the periodogram's peak (zero-padded FFT of
// the detrended samples), refined on a grid of frequency, then damping, with the linear part
// solved exactly; then Levenberg-Marquardt on all parameters. Each further mode starts at the
// peak of the previous fit's residual. Then the residuals' AR model and the fit again with
// residuals and Jacobian whitened (src/identify/gls.hpp). Uncertainties: 1 sigma from
// s_e^2 (J_w^T J_w)^{-1} of the whitened problem (s^2 (J^T J)^{-1} for white noise), linearized
// for wn, zeta, amplitude (docs/identify.md: the coverage measured, white and AR(1) noise).
// Model checks (warnings, never silent): residuals not white even as AR(p); the frequency or the
// damping differing between the window's halves (forced motion, an amplitude-dependent
// frequency). identify/forced_fit.hpp fits a response to a logged input the same way.
// Contract: t in s, strictly increasing, finite, as long as y; roughly uniform sampling (the FFT
// guess assumes it; the fit does not). Pure; allocates its work; throws Error as stated.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "posicast/identify/noise_model.hpp"

namespace posicast {

struct ModeEstimate {
  double freq = 0.0;        // undamped natural frequency wn / 2 pi, Hz
  double freq_sigma = 0.0;  // 1 sigma, Hz
  double zeta = 0.0;        // damping ratio (may be slightly negative: see fit_modes)
  double zeta_sigma = 0.0;
  double amplitude = 0.0;               // envelope hypot(a, b) at the window's first sample, units of y
  double amplitude_sigma = 0.0;         // 1 sigma, linearized (amplitude >= 3 of them, or fit_modes throws)
  double wn = 0.0;                      // rad/s
  double wd = 0.0;                      // damped frequency, rad/s
  double gain = 0.0, gain_sigma = 0.0;  // forced fits only (identify/forced_fit.hpp); 0 for a free decay
};

// How the modes were found: from a free decay, a logged input's forced response, or a resonance
// test's spectrum (identify/resonance.hpp).
enum class FitMethod : unsigned char { free_decay, forced, resonance };
std::string_view fit_method_name(FitMethod method) noexcept;  // "free decay", "forced", "resonance"

struct ModeFit {
  std::vector<ModeEstimate> modes;  // by increasing frequency
  double offset = 0.0;              // y at the window's first sample, without the modes
  double drift = 0.0;               // units of y per s
  double residual_rms = 0.0;        // sqrt(RSS / N) of the residuals (not whitened), units of y
  double from = 0.0, to = 0.0;      // the first and last sample's time, s
  std::size_t samples = 0;
  FitMethod method = FitMethod::free_decay;
  NoiseModel noise{};                 // the residuals' model the uncertainties assume
  std::vector<std::string> warnings;  // sentences, each what the data contradict and what to do; empty: none
};

inline constexpr std::size_t max_modes = 3;  // --modes 1 to 3

// Fits `modes` (1 to max_modes) modes. Throws Error with a message saying what is wrong with the
// data: fewer than 20 samples per mode; non-finite or non-increasing
// samples; no oscillation (a straight line); a fit that does not converge; an oscillation at or
// beyond the Nyquist frequency or with less than 1.5 periods in the window; no significant
// oscillation (too noisy: a mode's amplitude below sqrt(2 ln(50 N)) of its sigmas, ~5 for a few
// thousand samples, which pure noise exceeds at one of the N/2 frequencies searched only 1% of
// the time); growth instead of decay (zeta
// below -3 of its sigmas; a zeta within 3 sigmas below 0 is consistent with no damping and is
// reported as fitted, so that an undamped machine is not refused half the time); two modes not
// resolved (frequencies closer than 3 of their combined sigma).
ModeFit fit_modes(std::span<const double> t, std::span<const double> y, std::size_t modes = 1);

}  // namespace posicast
