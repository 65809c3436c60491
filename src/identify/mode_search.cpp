#include "mode_search.hpp"

#include <algorithm>
#include <complex>
#include <numbers>

#include <fmt/format.h>
#include <unsupported/Eigen/FFT>

#include "damped_modes.hpp"
#include "posicast/rt/status.hpp"

namespace posicast::detail {

namespace {
std::vector<std::complex<double>> half_spectrum(const Eigen::VectorXd& x, std::size_t m) {
  std::vector<double> padded(m, 0.0);
  std::copy(x.data(), x.data() + x.size(), padded.begin());
  std::vector<std::complex<double>> spectrum;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft.fwd(spectrum, padded);
  return spectrum;
}
}  // namespace

double strongest(const Eigen::VectorXd& x, double dt, std::span<const double> avoid, double gap,
                 const Eigen::VectorXd* by) {
  const auto n = static_cast<std::size_t>(x.size());
  std::size_t m = 1;  // 8 times padded up to 2^18 points, at least twice beyond: the refinement does the rest
  while (m < std::max(2 * n, std::min<std::size_t>(8 * n, std::size_t{1} << 18))) m *= 2;
  std::vector<std::complex<double>> spectrum = half_spectrum(x, m);
  std::vector<double> magnitude(spectrum.size());
  for (std::size_t k = 0; k < spectrum.size(); ++k) magnitude[k] = std::abs(spectrum[k]);
  if (by != nullptr) {  // |X| / |B|, |B| floored at 1e-3 of its peak: a transfer function's peak
    const std::vector<std::complex<double>> b = half_spectrum(*by, m);
    double peak = 0.0;
    for (const auto& v : b) peak = std::max(peak, std::abs(v));
    if (!(peak > 0.0)) return 0.0;
    for (std::size_t k = 0; k < b.size(); ++k) magnitude[k] /= std::max(std::abs(b[k]), 1e-3 * peak);
  }
  const double bin = two_pi / (static_cast<double>(m) * dt);
  const double lowest = two_pi / (static_cast<double>(n - 1) * dt);
  std::size_t best = 0;
  double best_power = 0.0;
  for (std::size_t k = 1; k < m / 2; ++k) {
    const double w = static_cast<double>(k) * bin;
    if (w < lowest || std::any_of(avoid.begin(), avoid.end(), [&](double a) { return std::abs(w - a) < gap; }))
      continue;
    if (magnitude[k] > best_power) best_power = magnitude[k], best = k;
  }
  if (best == 0) return 0.0;
  // The vertex of the parabola through the peak and its neighbours.
  const double l = magnitude[best - 1], c = magnitude[best], r = magnitude[best + 1];
  const double denominator = l - 2.0 * c + r;
  const double shift = denominator < 0.0 ? std::clamp(0.5 * (l - r) / denominator, -0.5, 0.5) : 0.0;
  return (static_cast<double>(best) + shift) * bin;
}

void check_log(std::span<const double> t, std::span<const double> y, std::size_t modes) {
  if (modes < 1 || modes > max_modes) throw Error(fmt::format("--modes: 1 to {} modes, not {}", max_modes, modes));
  if (t.size() != y.size()) throw Error(fmt::format("{} times but {} values", t.size(), y.size()));
  const std::size_t need = modes * min_samples;
  if (t.size() < need)
    throw Error(fmt::format("too short: {} samples in the window, at least {} needed for {} mode{}", t.size(), need,
                            modes, modes == 1 ? "" : "s"));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(y[i])) throw Error("samples must be finite numbers");
    if (i > 0 && !(t[i] > t[i - 1])) throw Error(fmt::format("times must increase (t = {} after {})", t[i], t[i - 1]));
  }
}

ModeEstimate estimate(const Eigen::VectorXd& p, const Eigen::MatrixXd& cov, Eigen::Index j, bool gain) {
  const double s = p(j + 2), w = std::abs(p(j + 3));
  const NaturalMode m = natural_mode(s, w, cov.block<2, 2>(j + 2, j + 2));
  const Amplitude A = amplitude_of(p(j), p(j + 1), cov.block<2, 2>(j, j));
  ModeEstimate e;
  e.wn = m.wn;
  e.wd = w;
  e.freq = m.wn / two_pi;
  e.freq_sigma = m.wn_sigma / two_pi;
  e.zeta = m.zeta;
  e.zeta_sigma = m.zeta_sigma;
  e.amplitude = A.value;
  e.amplitude_sigma = A.sigma;
  if (gain) {
    e.gain = p(j + 4);
    e.gain_sigma = std::sqrt(std::max(0.0, cov(j + 4, j + 4)));
  }
  return e;
}

// (A/sigma_A)^2 / 2 is exponential at one frequency, so the threshold is
// sqrt(2 (ln(n/2) + ln 100)): 4.8 sigma for 2000 samples, 5.1 for 10000.
double significance_threshold(std::size_t n) {
  return std::sqrt(2.0 * (std::log(0.5 * static_cast<double>(n)) + std::log(100.0)));
}

void check_mode(const ModeEstimate& e, std::size_t k, std::size_t modes, std::size_t n, double duration, double dt,
                bool amplitude_significant) {
  const std::string which = modes == 1 ? "the oscillation" : fmt::format("mode {} ({:.4g} Hz)", k + 1, e.freq);
  for (double v : {e.freq, e.freq_sigma, e.zeta, e.zeta_sigma, e.amplitude, e.amplitude_sigma, e.gain, e.gain_sigma})
    if (!std::isfinite(v)) throw Error("the fit did not converge (a parameter is not finite)");
  if (!(e.freq_sigma > 0.0 && e.zeta_sigma > 0.0 && (e.amplitude_sigma > 0.0 || e.gain_sigma > 0.0)))
    throw Error("the fit did not converge to a regular minimum (a parameter has no uncertainty)");
  const double threshold = significance_threshold(n);
  if (amplitude_significant && !(e.amplitude >= threshold * e.amplitude_sigma))
    throw Error(
        fmt::format("no significant oscillation: {}'s fitted amplitude {:.3g} is below {:.2g} sigma ({:.3g}); "
                    "too noisy{}",
                    which, e.amplitude, threshold, threshold * e.amplitude_sigma,
                    modes > 1 ? fmt::format(" for {} modes (try --modes {})", modes, modes - 1) : ""));
  if (e.zeta < -3.0 * e.zeta_sigma)
    throw Error(fmt::format("growth instead of decay: {} has zeta = {:.3g} +- {:.2g} < 0 (not a free decay)", which,
                            e.zeta, e.zeta_sigma));
  if (e.wd * dt >= std::numbers::pi)
    throw Error(fmt::format("{} at {:.4g} Hz is at or above the Nyquist frequency {:.4g} Hz", which, e.freq, 0.5 / dt));
  if (e.wd * duration < 1.5 * two_pi)
    throw Error(fmt::format("the window ({:.4g} s) holds only {:.2g} periods of {}: at least 1.5 are needed", duration,
                            e.wd * duration / two_pi, which));
}

void check_modes(std::vector<ModeEstimate>& modes, std::size_t n, double duration, double dt,
                 bool amplitude_significant) {
  std::sort(modes.begin(), modes.end(), [](const ModeEstimate& a, const ModeEstimate& b) { return a.freq < b.freq; });
  for (std::size_t k = 0; k < modes.size(); ++k)
    check_mode(modes[k], k, modes.size(), n, duration, dt, amplitude_significant);
  for (std::size_t k = 1; k < modes.size(); ++k) {
    const ModeEstimate &a = modes[k - 1], &b = modes[k];
    if (b.freq - a.freq < 3.0 * std::hypot(a.freq_sigma, b.freq_sigma))
      throw Error(fmt::format("two modes ({:.4g} and {:.4g} Hz) are not resolved (try --modes {})", a.freq, b.freq,
                              modes.size() - 1));
  }
}

std::string whiteness_warning(const NoiseModel& noise) {
  // A sensor's noise, filtered or not, is white or of low order; BIC reaches for AR(4) and more
  // when the residuals hold motion the model misses (tests/identify/test_forced_fit.cpp: with the
  // other checks, at most 1 warning in each battery of 200 logs of white or AR(1) noise, and one on
  // every free-decay fit of a crane log while the trolley moved that was not refused).
  if (noise.ar.size() >= 4 && !(noise.lags > 0 && noise.whiteness_p < 1e-3))
    return fmt::format(
        "the residuals needed {} noise to look white: they hold structure the model misses (forced motion, another "
        "mode, a nonlinearity), so the sigmas may be too small",
        noise.name());
  if (!(noise.lags > 0 && noise.whiteness_p < 1e-3)) return {};
  return fmt::format(
      "the residuals are not white noise even as {} noise (Ljung-Box p = {:.2g} over {} lags): the model misses "
      "something in the data (forced motion, another mode, a nonlinearity), so the sigmas may be too small",
      noise.name(), noise.whiteness_p, noise.lags);
}

}  // namespace posicast::detail
