#include "posicast/identify/mode_fit.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <unsupported/Eigen/FFT>

#include "damped_modes.hpp"
#include "levenberg_marquardt.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
using Eigen::VectorXd;
constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr std::size_t min_samples = 20;

void check_log(std::span<const double> t, std::span<const double> y, std::size_t modes) {
  if (modes != 1 && modes != 2) throw Error(fmt::format("--modes: 1 or 2 modes, not {}", modes));
  if (t.size() != y.size()) throw Error(fmt::format("{} times but {} values", t.size(), y.size()));
  const std::size_t need = modes == 1 ? min_samples : 2 * min_samples;
  if (t.size() < need)
    throw Error(fmt::format("too short: {} samples in the window, at least {} needed for {} mode{}", t.size(), need,
                            modes, modes == 1 ? "" : "s"));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(y[i])) throw Error("samples must be finite numbers");
    if (i > 0 && !(t[i] > t[i - 1])) throw Error(fmt::format("times must increase (t = {} after {})", t[i], t[i - 1]));
  }
}

// The angular frequency (rad/s) of the periodogram's highest peak of x (samples dt apart, zero-
// padded 8 times), above one cycle per window and below Nyquist, at least `gap` rad/s from
// `avoid` (if > 0). 0 if there is none.
double strongest(const VectorXd& x, double dt, double avoid, double gap) {
  const auto n = static_cast<std::size_t>(x.size());
  std::size_t m = 1;
  while (m < 8 * n) m *= 2;
  std::vector<double> padded(m, 0.0);
  std::copy(x.data(), x.data() + x.size(), padded.begin());
  std::vector<std::complex<double>> spectrum;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  fft.fwd(spectrum, padded);
  const double bin = two_pi / (static_cast<double>(m) * dt);
  const double lowest = two_pi / (static_cast<double>(n - 1) * dt);
  std::size_t best = 0;
  double best_power = 0.0;
  for (std::size_t k = 1; k < m / 2; ++k) {
    const double w = static_cast<double>(k) * bin;
    if (w < lowest || (avoid > 0.0 && std::abs(w - avoid) < gap)) continue;
    if (std::norm(spectrum[k]) > best_power) {
      best_power = std::norm(spectrum[k]);
      best = k;
    }
  }
  if (best == 0) return 0.0;
  // The vertex of the parabola through the peak and its neighbours.
  const double l = std::abs(spectrum[best - 1]), c = std::abs(spectrum[best]), r = std::abs(spectrum[best + 1]);
  const double denominator = l - 2.0 * c + r;
  const double shift = denominator < 0.0 ? std::clamp(0.5 * (l - r) / denominator, -0.5, 0.5) : 0.0;
  return (static_cast<double>(best) + shift) * bin;
}

// The start for mode `k` at the periodogram's peak w0: the best decay on a grid of damping ratios
// (growth included, so that a growing oscillation is fitted and refused rather than missed), the
// linear part solved at each point.
VectorXd refine(const detail::DampedModes& model, std::vector<double> s, std::vector<double> w, std::size_t k,
                double w0) {
  double best_rss = INFINITY;
  w[k] = w0;
  double best_s = 0.0;
  for (double zeta : {-0.03, 0.0, 0.005, 0.02, 0.06, 0.15, 0.35}) {
    s[k] = zeta * w0;
    double rss = 0.0;
    model.solve_linear(s, w, &rss);
    if (rss < best_rss) best_rss = rss, best_s = s[k];
  }
  s[k] = best_s;
  return model.solve_linear(s, w, nullptr);
}

ModeEstimate estimate(const VectorXd& p, const Eigen::MatrixXd& cov, Eigen::Index j) {
  const double s = p(j + 2), w = std::abs(p(j + 3));
  const detail::NaturalMode m = detail::natural_mode(s, w, cov.block<2, 2>(j + 2, j + 2));
  const detail::Amplitude A = detail::amplitude_of(p(j), p(j + 1), cov.block<2, 2>(j, j));
  ModeEstimate e;
  e.wn = m.wn;
  e.wd = w;
  e.freq = m.wn / two_pi;
  e.freq_sigma = m.wn_sigma / two_pi;
  e.zeta = m.zeta;
  e.zeta_sigma = m.zeta_sigma;
  e.amplitude = A.value;
  e.amplitude_sigma = A.sigma;
  return e;
}

// The amplitude, in its sigmas, that noise alone exceeds with probability 1% somewhere among the
// ~n/2 independent frequencies searched: (A/sigma_A)^2 / 2 is exponential at one frequency, so
// the threshold is sqrt(2 (ln(n/2) + ln 100)): 4.8 sigma for 2000 samples, 5.1 for 10000.
double significance_threshold(std::size_t n) {
  return std::sqrt(2.0 * (std::log(0.5 * static_cast<double>(n)) + std::log(100.0)));
}

void check_mode(const ModeEstimate& e, std::size_t k, std::size_t modes, std::size_t n, double duration, double dt) {
  const std::string which = modes == 1 ? "the oscillation" : fmt::format("mode {} ({:.4g} Hz)", k + 1, e.freq);
  for (double v : {e.freq, e.freq_sigma, e.zeta, e.zeta_sigma, e.amplitude, e.amplitude_sigma})
    if (!std::isfinite(v)) throw Error("the fit did not converge (a parameter is not finite)");
  if (!(e.freq_sigma > 0.0 && e.zeta_sigma > 0.0 && e.amplitude_sigma > 0.0))
    throw Error("the fit did not converge to a regular minimum (a parameter has no uncertainty)");
  const double threshold = significance_threshold(n);
  if (!(e.amplitude >= threshold * e.amplitude_sigma))
    throw Error(
        fmt::format("no significant oscillation: {}'s fitted amplitude {:.3g} is below {:.2g} sigma ({:.3g}); "
                    "too noisy{}",
                    which, e.amplitude, threshold, threshold * e.amplitude_sigma,
                    modes == 2 ? " for two modes (try --modes 1)" : ""));
  if (e.zeta < -3.0 * e.zeta_sigma)
    throw Error(fmt::format("growth instead of decay: {} has zeta = {:.3g} +- {:.2g} < 0 (not a free decay)", which,
                            e.zeta, e.zeta_sigma));
  if (e.wd * dt >= std::numbers::pi)
    throw Error(fmt::format("{} at {:.4g} Hz is at or above the Nyquist frequency {:.4g} Hz", which, e.freq, 0.5 / dt));
  if (e.wd * duration < 1.5 * two_pi)
    throw Error(fmt::format("the window ({:.4g} s) holds only {:.2g} periods of {}: at least 1.5 are needed", duration,
                            e.wd * duration / two_pi, which));
}
}  // namespace

ModeFit fit_modes(std::span<const double> t, std::span<const double> y, std::size_t modes) {
  check_log(t, y, modes);
  const double duration = t.back() - t.front();
  const double dt = duration / static_cast<double>(t.size() - 1);
  const double bin = two_pi / duration;  // the periodogram's resolution without padding, rad/s

  detail::DampedModes line{t, y, t.front(), true, 0};
  double rss_line = 0.0;
  const VectorXd trend = line.solve_linear({}, {}, &rss_line);
  VectorXd residual;
  line(trend, residual, nullptr);
  // A residual of 1e-10 of the signal is a line fitted in floating point (the normal equations'
  // rounding grows with the times' range), not an oscillation.
  if (!(rss_line > 1e-20 * Eigen::Map<const VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())).squaredNorm()))
    throw Error("no oscillation: the signal is a straight line (offset and drift only)");

  detail::DampedModes one{t, y, t.front(), true, 1};
  const double w1 = strongest(residual, dt, 0.0, 0.0);
  if (w1 == 0.0) throw Error("no oscillation: the window holds no full period of any frequency");
  detail::LeastSquares fit = detail::levenberg_marquardt(one, refine(one, {0.0}, {w1}, 0, w1));
  detail::DampedModes model = one;
  if (modes == 2 && fit.converged) {
    const double w2 = strongest(fit.r, dt, std::abs(fit.p(one.at(0) + 3)), 3.0 * bin);
    if (w2 == 0.0) throw Error("no second oscillation apart from the first (try --modes 1)");
    model = detail::DampedModes{t, y, t.front(), true, 2};
    const std::vector<double> s{fit.p(one.at(0) + 2), 0.0}, w{std::abs(fit.p(one.at(0) + 3)), w2};
    fit = detail::levenberg_marquardt(model, refine(model, s, w, 1, w2));
  }
  if (!fit.converged) throw Error("the fit did not converge (200 Levenberg-Marquardt iterations)");

  const Eigen::MatrixXd cov = fit.covariance();
  ModeFit out;
  for (std::size_t k = 0; k < modes; ++k) out.modes.push_back(estimate(fit.p, cov, model.at(k)));
  std::sort(out.modes.begin(), out.modes.end(),
            [](const ModeEstimate& a, const ModeEstimate& b) { return a.freq < b.freq; });
  for (std::size_t k = 0; k < modes; ++k) check_mode(out.modes[k], k, modes, t.size(), duration, dt);
  if (modes == 2) {
    const ModeEstimate &a = out.modes[0], &b = out.modes[1];
    if (b.freq - a.freq < 3.0 * std::hypot(a.freq_sigma, b.freq_sigma))
      throw Error(fmt::format("the two modes ({:.4g} and {:.4g} Hz) are not resolved (try --modes 1)", a.freq, b.freq));
  }
  out.offset = fit.p(0);
  out.drift = fit.p(1);
  out.residual_rms = std::sqrt(fit.rss / static_cast<double>(t.size()));
  out.from = t.front();
  out.to = t.back();
  out.samples = t.size();
  return out;
}

}  // namespace posicast
