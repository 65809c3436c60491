#pragma once
// A machine's modes from a resonance test (a sweep logged by an accelerometer: Klipper's raw
// CSV, analysis/excitation.hpp's SweepTest), and the shaper to use, with Klipper's measures.
//
// Model. The spectrum P(f) (Welch, identify/welch.hpp) of the measured acceleration is the sweep's
// acceleration spectrum E(f) (sweep_psd) through K = 1..3 modes, plus a white noise floor N:
//   S(f) = E(f) |sum_k g_k H_k(f)|^2 + N,  H_k(f) = 1 / (1 - r^2 + 2 i zeta_k r),  r = f / f_k,
// (each mode a second-order response to the commanded acceleration; g_k its signed gain: g = 1,
// one mode, is a toolhead following its motor through a belt), and the Welch estimate is S
// smoothed by the Hann window's spectral kernel (8/3) D(u)^2 over u = +-4 bins, which the fit
// models rather than ignores (it would widen peaks narrower than a few bins).
// Fit: least squares of ln P - ln(kernel * S) over the bins from lo + 5 to hi - 5 bins of the
// sweep (Levenberg-Marquardt on ln f_k, ln zeta_k, g_k, ln N), from the peaks of P / E: the
// highest local maxima above 4 times the floor, 3 bins apart, one valley at most 80 % of the lower
// peak between two; zeta from each peak's half-power width; every sign pattern of the g_k tried.
// Uncertainty: s^2 (J^T J)^{-1}, s^2 = RSS / (bins - parameters), times the residuals'
// long-run variance factor c = 1 + 2 sum_{l=1..4} (1 - l/5) rho_l (rho_l their lag-l
// autocorrelation, Bartlett weights; c >= 1), because neighbouring bins of a Hann Welch spectrum
// are correlated (docs/identify.md: the coverage measured).
// Refusals (Error, with the numbers): a sweep reaching Nyquist; a sweep's lo within 5 bins of 0
// (below the log's frequency resolution); too few bins in the band; no peak above the noise
// (no response); a mode not significant (gain under 3 sigma or its peak under the floor) when
// --modes asks for it or it is the only one; a mode outside the band; a degenerate fit (zeta under
// 1e-4 or a sigma not finite: a spectrum not of the model, e.g. a tap test); no convergence. --modes
// above the peaks found starts each further mode where the data rise most above the fit so far.
// Warnings (sentences, empty when the data fit the model): a mode narrower than two bins (its
// zeta is resolution-limited), residuals far from the model (rms of ln above 0.5), dropped
// samples (a step over 1.5 mean steps), an insignificant mode dropped.
//
// Shapers. For each of Klipper's families (zv, mzv, zvd, ei, 2hump_ei, 3hump_ei: posicast's
// designs, at the damping of the strongest mode clamped to the family's range) the design
// frequency is scanned from 5 to 150 Hz in 0.2 Hz steps like Klipper's fit_shaper, each scored
// on the fitted response E |sum g H|^2 (no noise) at 0.2 Hz steps up to 200 Hz: `vibration`
// is remaining_vibration (analysis/smoothing.hpp) maximized over the strongest mode's zeta and
// zeta +- 2 sigma (clamped at 0.001) and over every mode's frequency at f and f +- 2 sigma (all
// together); smoothing and max_accel as Klipper (accel 5000, scv, target 0.12); score =
// smoothing (v^1.5 + 0.2 v + 0.01). Per family: the least vibration (the highest frequency on a
// tie), then the lowest score within 1.1 times that vibration. The recommendation, as Klipper's
// find_best_shaper, over its autotune families (zvd is listed but not chosen, as in Klipper):
// in order zv, mzv, ei, 2hump_ei, 3hump_ei, a family replaces the best so far when its score is
// below best/1.2, or below best/1.05 with its smoothing below best/1.1.
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "posicast/analysis/excitation.hpp"
#include "posicast/analysis/smoothing.hpp"
#include "posicast/identify/welch.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

struct ResonanceOptions {
  SweepTest sweep{};         // the test that was run (Klipper's defaults)
  std::size_t modes = 0;     // 1..3; 0: as many as the peaks found (at most 3)
  double scv = klipper_scv;  // mm/s, for smoothing and max_accel
  bool shapers = true;       // false: the modes only
};

struct ResonanceMode {
  double freq = 0.0, freq_sigma = 0.0;  // undamped natural frequency, Hz; 1 sigma
  double zeta = 0.0, zeta_sigma = 0.0;
  double gain = 0.0;       // g_k, signed
  double amplitude = 0.0;  // |g_k| / (2 zeta_k): the mode's peak response per unit excitation
};

struct ShaperCandidate {
  ShaperType type = ShaperType::zv;
  double freq = 0.0, zeta = 0.0;  // its design
  std::vector<Impulse> impulses;
  double vibration = 0.0;  // Klipper's remaining fraction, pessimized over the modes' 2 sigma
  double smoothing = 0.0;  // mm, at accel 5000 mm/s^2 and scv
  double max_accel = 0.0;  // mm/s^2, smoothing 0.12 mm
  double score = 0.0;
};

struct ResonanceFit {
  std::vector<ResonanceMode> modes;        // by frequency
  double noise = 0.0;                      // N, unit^2/Hz
  bool noise_identified = true;            // false: N is far under the response (its value means nothing)
  double residual_rms = 0.0;               // rms of ln P - ln model over the band
  double inflation = 1.0;                  // c above
  std::size_t band_from = 0, band_to = 0;  // the bins fitted, [from, to)
  std::vector<double> fitted;              // the model at every bin (0 outside the sweep)
  std::vector<std::string> warnings;
  std::vector<ShaperCandidate> candidates;  // zv, mzv, zvd, ei, 2hump_ei, 3hump_ei
  std::size_t recommended = 0;              // index into candidates
};

// Fits the spectrum psd (one of spectrum.psd, or their sum) of `spectrum`. Throws Error as above.
// The excitation's PSD at f (unit^2/Hz): the sweep's (sweep_psd over the log's duration) or, when
// `measured` is given (a logged command's Welch PSD on freq's bins), that one interpolated
// linearly between bins (0 outside them).
struct ExcitationPsd {
  SweepTest sweep{};
  double duration = 1.0;
  std::span<const double> freq{}, measured{};
  double operator()(double f) const noexcept;
};

// With `excitation` (the Welch PSD, same bins, of a logged commanded acceleration) the model's
// E(f) is that spectrum instead of the sweep's: a logged test of any shape (a tap, another
// firmware's sweep); the band fitted is still options.sweep's lo..hi. ArgumentError("excitation")
// if its size is not psd's.
ResonanceFit fit_resonance(const WelchSpectrum& spectrum, std::span<const double> psd, const ResonanceOptions& options,
                           std::span<const double> excitation = {});

// The model's S(f) of the fit (kernel excluded) at f, with E from sweep and log duration.
double resonance_model(const ResonanceFit& fit, const SweepTest& sweep, double duration, double f, bool noise = true);

// The shaper table for modes (fit_resonance's), scored on their response to sweep.
// E: the excitation's PSD (an ExcitationPsd; the sweep's when empty); only its shape matters.
std::vector<ShaperCandidate> shaper_candidates(std::span<const ResonanceMode> modes, const SweepTest& sweep, double scv,
                                               std::size_t& recommended, const std::function<double(double)>& E = {});

}  // namespace posicast
