#include "posicast/identify/forced_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "damped_modes.hpp"
#include "forced_modes.hpp"
#include "gls.hpp"
#include "mode_search.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

std::span<const InputKind> input_kinds() noexcept {
  static constexpr InputKind kinds[] = {InputKind::acceleration, InputKind::velocity, InputKind::position};
  return kinds;
}

std::string_view input_kind_name(InputKind kind) noexcept {
  switch (kind) {
    case InputKind::acceleration: return "acceleration";
    case InputKind::position: return "position";
    case InputKind::velocity: break;
  }
  return "velocity";
}

namespace {
using Eigen::VectorXd;
constexpr std::array<double, 6> forced_zetas{0.002, 0.01, 0.03, 0.08, 0.2, 0.4};
constexpr std::array<double, 7> scales{0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15};

// The base's acceleration at the samples as `input` reads u (differences of u taken linear
// between samples), for the start's spectral ratio; throws Error if the input does not move.
VectorXd forcing(std::span<const double> t, std::span<const double> u, InputKind input) {
  const auto n = static_cast<Eigen::Index>(u.size());
  VectorXd f = Eigen::Map<const VectorXd>(u.data(), n);
  const double scale = f.cwiseAbs().maxCoeff();
  if (!(f.maxCoeff() - f.minCoeff() > 1e-12 * scale))
    throw Error(
        fmt::format("the input does not move (every sample is {:.6g}): a forced fit needs a moving input", u.front()));
  for (int order = input == InputKind::acceleration ? 0 : input == InputKind::velocity ? 1 : 2; order > 0; --order) {
    for (Eigen::Index i = 0; i + 1 < f.size(); ++i)
      f(i) = (f(i + 1) - f(i)) / (t[static_cast<std::size_t>(i + 1)] - t[static_cast<std::size_t>(i)]);
    f(f.size() - 1) = f.size() > 1 ? f(f.size() - 2) : 0.0;
  }
  const double moving = f.cwiseAbs().maxCoeff();
  if (!(moving > 1e-9 * scale / std::max(1e-300, t.back() - t.front())))
    throw Error(
        fmt::format("the input, read as {}, gives no acceleration (it changes at a constant rate): a forced "
                    "fit needs an input that accelerates",
                    input_kind_name(input)));
  return f;
}

// Mode after mode: the start at the better of the residual's periodogram peak and its ratio to
// the forcing's, refined on a grid of frequency and damping, then Levenberg-Marquardt.
detail::LeastSquares search(const detail::ForcedModes& base, VectorXd residual, const VectorXd& f, std::size_t modes) {
  const double duration = base.t.back() - base.t.front();
  const double dt = duration / static_cast<double>(base.t.size() - 1);
  detail::LeastSquares fit;
  std::vector<double> s, w;
  for (std::size_t k = 0; k < modes; ++k) {
    detail::ForcedModes model = base;
    model.modes = k + 1;
    const double gap = 3.0 * detail::two_pi / duration;
    VectorXd best;
    double best_rss = INFINITY;
    // Each candidate on the damping grid at its peak, then the better one on the frequency grid too.
    double best_w = 0.0;
    for (double wk : {detail::strongest(residual, dt, w, gap), detail::strongest(residual, dt, w, gap, &f)}) {
      if (wk == 0.0) continue;
      std::vector<double> sk = s, wv = w;
      sk.push_back(0.0), wv.push_back(wk);
      double rss = INFINITY;
      detail::refine(model, sk, wv, k, wk, forced_zetas, detail::at_peak, &rss);
      if (rss < best_rss) best_rss = rss, best_w = wk;
    }
    if (std::isfinite(best_rss)) {
      std::vector<double> sk = s, wv = w;
      sk.push_back(0.0), wv.push_back(best_w);
      best = detail::refine(model, sk, wv, k, best_w, forced_zetas, scales, &best_rss);
    }
    if (!std::isfinite(best_rss))
      throw Error(k == 0 ? std::string("no oscillation: the window holds no full period of any frequency")
                         : fmt::format("no oscillation apart from the first {} (try --modes {})", k, k));
    fit = detail::levenberg_marquardt(model, best);
    if (!fit.converged) break;
    detail::rates_of(model, fit.p, s, w);
    residual = fit.r;
  }
  if (!fit.converged) throw Error("the fit did not converge (200 Levenberg-Marquardt iterations)");
  return fit;
}

// A mode must be driven by the input or move freely: warn when it is only the second, refuse when neither.
void check_driven(const std::vector<ModeEstimate>& modes, std::size_t n, std::vector<std::string>& warnings) {
  for (std::size_t k = 0; k < modes.size(); ++k) {
    const ModeEstimate& m = modes[k];
    const std::string which = modes.size() == 1 ? "the mode" : fmt::format("mode {}", k + 1);
    if (m.gain_sigma > 0.0 && std::abs(m.gain) >= 3.0 * m.gain_sigma) continue;
    const double threshold = detail::significance_threshold(n);
    if (!(m.amplitude >= threshold * m.amplitude_sigma))
      throw Error(
          fmt::format("no significant oscillation: {} ({:.4g} Hz) is neither driven by the input (gain {:.3g} "
                      "+- {:.2g}) nor moving freely (amplitude {:.3g} +- {:.2g}); too noisy",
                      which, m.freq, m.gain, m.gain_sigma, m.amplitude, m.amplitude_sigma));
    warnings.push_back(fmt::format(
        "{} ({:.5g} Hz) is not driven by the input: its gain {:.3g} +- {:.2g} is within 3 sigma of 0, so the fit is "
        "a free decay in effect; check --input-column and --input (acceleration, velocity or position)",
        which, m.freq, m.gain, m.gain_sigma));
  }
}
}  // namespace

ModeFit fit_forced_modes(std::span<const double> t, std::span<const double> y, std::span<const double> u,
                         InputKind input, std::size_t modes) {
  detail::check_log(t, y, modes);
  if (u.size() != t.size()) throw Error(fmt::format("{} times but {} input values", t.size(), u.size()));
  if (!std::all_of(u.begin(), u.end(), [](double v) { return std::isfinite(v); }))
    throw Error("input samples must be finite numbers");
  const VectorXd f = forcing(t, u, input);
  const double duration = t.back() - t.front();
  double max_step = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) max_step = std::max(max_step, t[i] - t[i - 1]);
  const detail::ForcedModes base{t, y, u, input, modes, max_step};

  detail::DampedModes line{t, y, t.front(), true, 0};
  VectorXd residual;
  line(line.solve_linear({}, {}, nullptr), residual, nullptr);
  const detail::LeastSquares start = search(base, residual, f, modes);
  const detail::NoisyFit fit = detail::fit_with_noise(base, start.p);
  if (!fit.fit.converged) throw Error("the fit did not converge (200 Levenberg-Marquardt iterations)");
  const Eigen::MatrixXd cov = fit.fit.covariance();
  ModeFit out;
  for (std::size_t k = 0; k < modes; ++k) out.modes.push_back(detail::estimate(fit.fit.p, cov, base.at(k), true));
  detail::check_modes(out.modes, t.size(), duration, duration / static_cast<double>(t.size() - 1), false);
  out.offset = fit.fit.p(0);
  out.drift = fit.fit.p(1);
  out.residual_rms = std::sqrt(fit.raw.squaredNorm() / static_cast<double>(t.size()));
  out.from = t.front();
  out.to = t.back();
  out.samples = t.size();
  out.method = FitMethod::forced;
  out.noise = fit.noise;
  check_driven(out.modes, t.size(), out.warnings);
  if (std::string w = detail::whiteness_warning(out.noise); !w.empty()) out.warnings.push_back(std::move(w));
  return out;
}

}  // namespace posicast
