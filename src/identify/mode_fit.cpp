#include "posicast/identify/mode_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "damped_modes.hpp"
#include "gls.hpp"
#include "mode_search.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

std::string_view fit_method_name(FitMethod method) noexcept {
  switch (method) {
    case FitMethod::forced: return "forced";
    case FitMethod::resonance: return "resonance";
    case FitMethod::free_decay: break;
  }
  return "free decay";
}

namespace {
using Eigen::VectorXd;
// Growth included, so that a growing oscillation is fitted and refused rather than missed.
constexpr std::array<double, 7> free_decay_zetas{-0.03, 0.0, 0.005, 0.02, 0.06, 0.15, 0.35};

// Mode after mode, each from the peak of the residual the fit of the ones before leaves.
detail::LeastSquares search(std::span<const double> t, std::span<const double> y, std::size_t modes,
                            const VectorXd& trend_residual) {
  const double duration = t.back() - t.front();
  const double dt = duration / static_cast<double>(t.size() - 1);
  const double w1 = detail::strongest(trend_residual, dt, {}, 0.0);
  if (w1 == 0.0) throw Error("no oscillation: the window holds no full period of any frequency");
  detail::DampedModes model{t, y, t.front(), true, 1};
  detail::LeastSquares fit =
      detail::levenberg_marquardt(model, detail::refine(model, {0.0}, {w1}, 0, w1, free_decay_zetas, detail::at_peak));
  for (std::size_t k = 1; k < modes && fit.converged; ++k) {
    std::vector<double> s, w;
    detail::rates_of(model, fit.p, s, w);
    const double wk = detail::strongest(fit.r, dt, w, 3.0 * detail::two_pi / duration);
    if (wk == 0.0) throw Error(fmt::format("no oscillation apart from the first {} (try --modes {})", k, k));
    model = detail::DampedModes{t, y, t.front(), true, k + 1};
    s.push_back(0.0);
    w.push_back(wk);
    fit = detail::levenberg_marquardt(model, detail::refine(model, s, w, k, wk, free_decay_zetas, detail::at_peak));
  }
  if (!fit.converged) throw Error("the fit did not converge (200 Levenberg-Marquardt iterations)");
  return fit;
}

struct Fitted {
  std::vector<ModeEstimate> modes;
  detail::NoisyFit fit;
};

// The modes of [t, y] fitted with noise modelled from the rates p's modes have (no search).
Fitted refit(std::span<const double> t, std::span<const double> y, const VectorXd& p, std::size_t modes) {
  const detail::DampedModes model{t, y, t.front(), true, modes};
  std::vector<double> s, w;
  detail::rates_of(model, p, s, w);
  Fitted out{{}, detail::fit_with_noise(model, model.solve_linear(s, w, nullptr))};
  if (!out.fit.fit.converged) return out;
  const Eigen::MatrixXd cov = out.fit.fit.covariance();
  for (std::size_t k = 0; k < modes; ++k) out.modes.push_back(detail::estimate(out.fit.fit.p, cov, model.at(k), false));
  std::sort(out.modes.begin(), out.modes.end(),
            [](const ModeEstimate& a, const ModeEstimate& b) { return a.freq < b.freq; });
  return out;
}

// A free decay's frequency and damping are the same all through it: the halves' fits must agree
// (4 combined sigmas: 6e-5 false alarms each). Forced motion inside the window, or a frequency
// that changes with amplitude, breaks that. A half too short or too faint for its own fit is not
// compared.
void compare_halves(std::span<const double> t, std::span<const double> y, const ModeFit& whole, const VectorXd& p,
                    std::vector<std::string>& warnings) {
  const std::size_t n = t.size(), half = n / 2, modes = whole.modes.size();
  if (half < modes * detail::min_samples) return;
  const Fitted a = refit(t.first(half), y.first(half), p, modes);
  const Fitted b = refit(t.subspan(half), y.subspan(half), p, modes);
  if (a.modes.size() != modes || b.modes.size() != modes) return;
  for (std::size_t k = 0; k < modes; ++k) {
    const ModeEstimate &x = a.modes[k], &z = b.modes[k];
    const double threshold = detail::significance_threshold(half);
    if (!(x.amplitude > threshold * x.amplitude_sigma && z.amplitude > threshold * z.amplitude_sigma)) continue;
    if (!(x.wd * (t[half - 1] - t[0]) > 3.0 * detail::two_pi && z.wd * (t[n - 1] - t[half]) > 3.0 * detail::two_pi))
      continue;
    const std::string which = modes == 1 ? "the" : fmt::format("mode {}'s", k + 1);
    const double z_freq = (z.freq - x.freq) / std::hypot(x.freq_sigma, z.freq_sigma);
    const double z_zeta = (z.zeta - x.zeta) / std::hypot(x.zeta_sigma, z.zeta_sigma);
    const auto warn = [&](const char* what, double first, double first_sigma, double second, double second_sigma,
                          double zscore) {
      warnings.push_back(fmt::format(
          "{} {} differs between the window's halves ({:.5g} +- {:.2g}, then {:.5g} +- {:.2g}; {:.1f} sigma): not "
          "one free decay (forced motion inside the window, or a frequency that changes with the amplitude); if the "
          "machine was moving, give --input-column (its input) or a window after the last move",
          which, what, first, first_sigma, second, second_sigma, zscore));
    };
    if (std::abs(z_freq) > 4.0) warn("frequency (Hz)", x.freq, x.freq_sigma, z.freq, z.freq_sigma, z_freq);
    if (std::abs(z_zeta) > 4.0) warn("damping ratio", x.zeta, x.zeta_sigma, z.zeta, z.zeta_sigma, z_zeta);
  }
}
// One free decay explains every part of the window as well as each part's own: fitting the
// window's P parts (up to 12, 3 periods of the slowest mode and 20 samples per mode each)
// separately, the noise whitened with the whole fit's filter, lowers the residual sum by a chi^2
// with (P - 1) x parameters degrees of freedom, no more. Forced motion, or a frequency that
// changes with the amplitude, lowers it far more. The p-value, or 1 with fewer than 2 parts.
double parts_p(std::span<const double> t, std::span<const double> y, const VectorXd& p, const ModeFit& whole,
               std::span<const double> ar) {
  const std::size_t n = t.size(), modes = whole.modes.size();
  const double periods = whole.modes[0].wd * (t.back() - t.front()) / detail::two_pi;
  const std::size_t parts = std::min<std::size_t>(
      {12, static_cast<std::size_t>(periods / 3.0), n / (modes * detail::min_samples + ar.size() + 10)});
  if (parts < 2) return 1.0;
  const std::size_t part = n / parts;
  double rss_whole = 0.0, rss_parts = 0.0;
  std::size_t rows = 0;
  for (std::size_t k = 0; k < parts; ++k) {
    const std::size_t begin = k * part, size = k + 1 == parts ? n - begin : part;
    const detail::DampedModes model{t.subspan(begin, size), y.subspan(begin, size), t.front(), true, modes};
    const detail::Whitened<detail::DampedModes> whitened{model, ar, {}, {}};
    VectorXd r;
    rss_whole += whitened(p, r, nullptr);
    rows += static_cast<std::size_t>(r.size());
    rss_parts += std::min(detail::levenberg_marquardt(whitened, p).rss, whitened(p, r, nullptr));
  }
  const auto k = static_cast<double>(p.size());
  const double s2 = rss_parts / (static_cast<double>(rows) - static_cast<double>(parts) * k);
  return chi2_survival(std::max(0.0, rss_whole - rss_parts) / s2, static_cast<double>(parts - 1) * k);
}
}  // namespace

ModeFit fit_modes(std::span<const double> t, std::span<const double> y, std::size_t modes) {
  detail::check_log(t, y, modes);
  const double duration = t.back() - t.front();
  const double dt = duration / static_cast<double>(t.size() - 1);

  detail::DampedModes line{t, y, t.front(), true, 0};
  double rss_line = 0.0;
  const VectorXd trend = line.solve_linear({}, {}, &rss_line);
  VectorXd residual;
  line(trend, residual, nullptr);
  // A residual of 1e-10 of the signal is a line fitted in floating point (the normal equations'
  // rounding grows with the times' range), not an oscillation.
  if (!(rss_line > 1e-20 * Eigen::Map<const VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())).squaredNorm()))
    throw Error("no oscillation: the signal is a straight line (offset and drift only)");

  const detail::LeastSquares start = search(t, y, modes, residual);
  Fitted fitted = refit(t, y, start.p, modes);
  if (!fitted.fit.fit.converged) throw Error("the fit did not converge (200 Levenberg-Marquardt iterations)");
  detail::check_modes(fitted.modes, t.size(), duration, dt, true);
  ModeFit out;
  out.modes = fitted.modes;
  out.offset = fitted.fit.fit.p(0);
  out.drift = fitted.fit.fit.p(1);
  out.residual_rms = std::sqrt(fitted.fit.raw.squaredNorm() / static_cast<double>(t.size()));
  out.from = t.front();
  out.to = t.back();
  out.samples = t.size();
  out.noise = fitted.fit.noise;
  if (std::string w = detail::whiteness_warning(out.noise); !w.empty()) out.warnings.push_back(std::move(w));
  compare_halves(t, y, out, fitted.fit.fit.p, out.warnings);
  if (const double p = parts_p(t, y, fitted.fit.fit.p, out, out.noise.ar); p < 1e-3)
    out.warnings.push_back(fmt::format(
        "the window is not one free decay: its parts fitted separately explain it far better than one decay "
        "does (p = {:.2g}); if the machine was moving, give --input-column (its input) or a window after the last "
        "move",
        p));
  return out;
}

}  // namespace posicast
