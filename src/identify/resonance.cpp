// fit_resonance: the modal fit of a sweep's spectrum (identify/resonance.hpp).
#include "posicast/identify/resonance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>

#include <fmt/format.h>

#include "levenberg_marquardt.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr int kernel_points = 65;  // u = -4 .. 4 bins in steps of 1/8
constexpr double edge_bins = 5.0;  // the band starts and ends this many bins inside the sweep

double sinc(double u) { return u == 0.0 ? 1.0 : std::sin(std::numbers::pi * u) / (std::numbers::pi * u); }

// The bins fitted, each with the excitation at its kernel's points (weights included).
struct FittedBand {
  std::vector<double> f, lnp;
  MatrixXd ew;                          // bins x kernel_points: weight_j E(f_i + u_j df)
  std::vector<std::vector<double>> fj;  // the points' frequencies
  double df = 0.0;
  SweepTest sweep{};
  double duration = 0.0;
  ExcitationPsd E{};
};

FittedBand make_band(const WelchSpectrum& s, std::span<const double> psd, const ExcitationPsd& E, std::size_t from,
                     std::size_t to) {
  const SweepTest& sweep = E.sweep;
  std::vector<double> u(kernel_points), w(kernel_points);
  double sum = 0.0;
  for (int j = 0; j < kernel_points; ++j) {
    u[j] = -4.0 + j / 8.0;
    const double d = 0.5 * sinc(u[j]) + 0.25 * sinc(u[j] - 1.0) + 0.25 * sinc(u[j] + 1.0);
    sum += w[j] = d * d;
  }
  FittedBand b;
  b.df = s.resolution;
  b.sweep = sweep;
  b.duration = s.duration;
  b.E = E;
  b.ew.resize(static_cast<Eigen::Index>(to - from), kernel_points);
  for (std::size_t i = from; i < to; ++i) {
    b.f.push_back(s.freq[i]);
    b.lnp.push_back(std::log(psd[i]));
    std::vector<double> fj(kernel_points);
    for (int j = 0; j < kernel_points; ++j) {
      fj[j] = s.freq[i] + u[j] * s.resolution;
      b.ew(static_cast<Eigen::Index>(i - from), j) = w[j] / sum * E(fj[j]);
    }
    b.fj.push_back(std::move(fj));
  }
  return b;
}

// The modes of a parameter vector: f_k, zeta_k, g_k.
struct ModeParams {
  std::array<double, 3> f{}, z{}, g{};
  std::size_t n = 0;
};

ModeParams mode_params(const VectorXd& p, std::size_t modes) {
  ModeParams m;
  m.n = modes;
  for (std::size_t k = 0; k < modes; ++k) {
    m.f[k] = std::exp(p[static_cast<Eigen::Index>(3 * k)]);
    m.z[k] = std::exp(p[static_cast<Eigen::Index>(3 * k + 1)]);
    m.g[k] = p[static_cast<Eigen::Index>(3 * k + 2)];
  }
  return m;
}

double response_norm(const ModeParams& m, double f) {
  std::complex<double> h = 0.0;
  for (std::size_t k = 0; k < m.n; ++k) {
    const double r = f / m.f[k];
    h += m.g[k] / std::complex<double>(1.0 - r * r, 2.0 * m.z[k] * r);
  }
  return std::norm(h);
}

// ln of the kernel-smoothed model at every bin of the band.
VectorXd ln_model(const FittedBand& b, const VectorXd& p, std::size_t modes) {
  VectorXd out(static_cast<Eigen::Index>(b.f.size()));
  const ModeParams m = mode_params(p, modes);
  const double noise = std::exp(p[static_cast<Eigen::Index>(3 * modes)]);
  for (std::size_t i = 0; i < b.f.size(); ++i) {
    double s = 0.0;
    for (int j = 0; j < kernel_points; ++j) s += b.ew(static_cast<Eigen::Index>(i), j) * response_norm(m, b.fj[i][j]);
    out[static_cast<Eigen::Index>(i)] = std::log(s + noise);
  }
  return out;
}

detail::LeastSquares fit_from(const FittedBand& b, VectorXd p0, std::size_t modes) {
  const VectorXd y = Eigen::Map<const VectorXd>(b.lnp.data(), static_cast<Eigen::Index>(b.lnp.size()));
  auto evaluate = [&](const VectorXd& p, VectorXd& r, MatrixXd* J) {
    const VectorXd m = ln_model(b, p, modes);
    r = y - m;
    if (J) {
      J->resize(m.size(), p.size());
      for (Eigen::Index c = 0; c < p.size(); ++c) {
        VectorXd q = p;
        const double h = 1e-6 * std::max(1.0, std::abs(p[c]));
        q[c] += h;
        J->col(c) = (ln_model(b, q, modes) - m) / h;
      }
    }
    const double rss = r.squaredNorm();
    return std::isfinite(rss) ? rss : std::numeric_limits<double>::infinity();
  };
  return detail::levenberg_marquardt(evaluate, std::move(p0), 300);
}

struct RatioPeak {
  std::size_t i = 0;  // bin in the band
  double q = 0.0;     // smoothed P/E there
  double zeta = 0.0;
};

std::vector<double> smoothed_ratio(const FittedBand& b, std::span<const double> p) {
  std::vector<double> q(b.f.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double e = b.ew.row(static_cast<Eigen::Index>(i)).sum();
    q[i] = e > 0.0 ? p[i] / e : 0.0;
  }
  std::vector<double> s = q;
  for (std::size_t i = 1; i + 1 < q.size(); ++i) s[i] = (q[i - 1] + 2.0 * q[i] + q[i + 1]) / 4.0;
  return s;
}

double half_power_zeta(const std::vector<double>& q, std::size_t i, const FittedBand& b) {
  std::size_t l = i, r = i;
  while (l > 0 && q[l] > q[i] / 2 && q[l - 1] <= q[l]) --l;
  while (r + 1 < q.size() && q[r] > q[i] / 2 && q[r + 1] <= q[r]) ++r;
  const double width = static_cast<double>(r - l) * b.df;
  const double w = std::sqrt(std::max(width * width - 2.25 * b.df * b.df, 0.25 * b.df * b.df));
  return std::clamp(w / (2.0 * b.f[i]), 0.002, 0.5);
}

// The highest local maxima of P/E above 4 times the floor, apart and separated by a valley.
std::vector<RatioPeak> find_peaks(const FittedBand& b, std::span<const double> p, double floor, std::size_t most) {
  const std::vector<double> q = smoothed_ratio(b, p);
  std::vector<RatioPeak> c;
  for (std::size_t i = 1; i + 1 < q.size(); ++i)
    if (q[i] > q[i - 1] && q[i] >= q[i + 1] && p[i] > 4.0 * floor) c.push_back({i, q[i], 0.0});
  std::sort(c.begin(), c.end(), [](const RatioPeak& x, const RatioPeak& y) { return x.q > y.q; });
  std::vector<RatioPeak> out;
  for (const RatioPeak& k : c) {
    if (out.size() == most) break;
    const bool apart = std::all_of(out.begin(), out.end(), [&](const RatioPeak& o) {
      const auto [lo, hi] = std::minmax(o.i, k.i);
      const double valley = *std::min_element(q.begin() + static_cast<std::ptrdiff_t>(lo),
                                              q.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
      return hi - lo >= 3 && valley <= 0.8 * std::min(o.q, k.q);
    });
    if (apart) out.push_back({k.i, k.q, half_power_zeta(q, k.i, b)});
  }
  return out;
}

// The best fit over the sign patterns of the gains (the first positive).
detail::LeastSquares fit_peaks(const FittedBand& b, const std::vector<RatioPeak>& peaks, double floor) {
  const std::size_t k = peaks.size();
  detail::LeastSquares best;
  best.rss = std::numeric_limits<double>::infinity();
  for (unsigned signs = 0; signs < (1u << (k - 1)); ++signs) {
    VectorXd p0(static_cast<Eigen::Index>(3 * k + 1));
    for (std::size_t m = 0; m < k; ++m) {
      const RatioPeak& pk = peaks[m];
      const double e = b.ew.row(static_cast<Eigen::Index>(pk.i)).sum();
      const double sign = m > 0 && (signs >> (m - 1)) & 1u ? -1.0 : 1.0;
      p0[3 * m] = std::log(b.f[pk.i]);
      p0[3 * m + 1] = std::log(pk.zeta);
      p0[3 * m + 2] = sign * 2.0 * pk.zeta * std::sqrt(std::max(pk.q - floor / e, 0.25 * pk.q));
    }
    p0[3 * k] = std::log(floor);
    detail::LeastSquares s = fit_from(b, p0, k);
    if (s.rss < best.rss) best = std::move(s);
  }
  return best;
}

// A further mode's start where the data rise most above a fit (a shoulder, not a peak of its own),
// at least 3 bins from the peaks so far.
RatioPeak residual_peak(const FittedBand& b, const detail::LeastSquares& s, const std::vector<RatioPeak>& peaks) {
  std::size_t best = 0;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < b.f.size(); ++i) {
    const bool apart =
        std::all_of(peaks.begin(), peaks.end(), [&](const RatioPeak& p) { return i + 3 <= p.i || i >= p.i + 3; });
    if (apart && s.r[static_cast<Eigen::Index>(i)] > top) {
      top = s.r[static_cast<Eigen::Index>(i)];
      best = i;
    }
  }
  const double e = b.ew.row(static_cast<Eigen::Index>(best)).sum();
  return {best, std::exp(b.lnp[best]) / e * (1.0 - std::exp(-std::max(top, 0.1))), 0.05};
}

// c = 1 + 2 sum_{l=1..4} (1 - l/5) rho_l, at least 1.
double long_run_factor(const VectorXd& r) {
  const double mean = r.mean(), var = (r.array() - mean).square().sum();
  double c = 1.0;
  for (Eigen::Index l = 1; l <= 4 && l < r.size(); ++l) {
    double s = 0.0;
    for (Eigen::Index i = l; i < r.size(); ++i) s += (r[i] - mean) * (r[i - l] - mean);
    c += 2.0 * (1.0 - static_cast<double>(l) / 5.0) * s / var;
  }
  return std::max(c, 1.0);
}
}  // namespace

namespace {
// s^2 (J^T J)^{-1} times c; a noise floor far under the response (its column of J ~ 0: not
// identified, and it does not move the modes) is left out of J rather than making it singular.
bool noise_seen(const detail::LeastSquares& s, std::size_t k) {
  return s.J.col(static_cast<Eigen::Index>(3 * k)).norm() > 1e-6 * std::sqrt(static_cast<double>(s.J.rows()));
}

MatrixXd covariance(const detail::LeastSquares& s, std::size_t k, double c) {
  const auto p = static_cast<Eigen::Index>(3 * k);
  const Eigen::Index used = noise_seen(s, k) ? p + 1 : p;
  const MatrixXd J = s.J.leftCols(used);
  const double s2 = s.rss / static_cast<double>(s.r.size() - used);
  MatrixXd cov = MatrixXd::Zero(p + 1, p + 1);
  cov.topLeftCorner(used, used) = s2 * c * (J.transpose() * J).ldlt().solve(MatrixXd::Identity(used, used));
  return cov;
}

std::vector<ResonanceMode> resonance_modes_of(const detail::LeastSquares& s, std::size_t k, double c) {
  const MatrixXd cov = covariance(s, k, c);
  std::vector<ResonanceMode> out;
  for (std::size_t m = 0; m < k; ++m) {
    const auto i = static_cast<Eigen::Index>(3 * m);
    ResonanceMode r;
    r.freq = std::exp(s.p[i]);
    r.freq_sigma = r.freq * std::sqrt(std::max(cov(i, i), 0.0));
    r.zeta = std::exp(s.p[i + 1]);
    r.zeta_sigma = r.zeta * std::sqrt(std::max(cov(i + 1, i + 1), 0.0));
    r.gain = s.p[i + 2];
    r.amplitude = std::abs(r.gain) / (2.0 * r.zeta);
    out.push_back(r);
  }
  return out;
}

// The bins [from, to) of the sweep's band; refuses a sweep the log cannot resolve.
std::pair<std::size_t, std::size_t> band_of(const WelchSpectrum& s, const SweepTest& sweep) {
  const double nyquist = s.fs / 2.0;
  if (sweep.hi >= nyquist)
    throw Error(
        fmt::format("the sweep {}:{} Hz reaches the log's Nyquist frequency {:.6g} Hz (fs {:.6g} Hz): "
                    "modes up to {} Hz cannot be seen",
                    sweep.lo, sweep.hi, nyquist, s.fs, sweep.hi));
  const double from_f = sweep.lo + edge_bins * s.resolution, to_f = sweep.hi - edge_bins * s.resolution;
  if (sweep.lo < edge_bins * s.resolution)
    throw Error(
        fmt::format("the sweep's start {} Hz is below the log's frequency resolution: {} bins of {:.4g} Hz "
                    "(segment {} samples at {:.6g} Hz) = {:.4g} Hz are needed",
                    sweep.lo, edge_bins, s.resolution, s.segment, s.fs, edge_bins * s.resolution));
  const auto from = static_cast<std::size_t>(std::ceil(from_f / s.resolution));
  const auto to = static_cast<std::size_t>(std::floor(to_f / s.resolution)) + 1;
  if (to <= from + 20)
    throw Error(fmt::format("the sweep {}:{} Hz spans {} bins of {:.4g} Hz inside its edges; at least 21 are needed",
                            sweep.lo, sweep.hi, to > from ? to - from : 0, s.resolution));
  return {from, to};
}

double floor_of(std::span<const double> p) {
  double f = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i + 1 < p.size(); ++i) f = std::min(f, (p[i - 1] + p[i] + p[i + 1]) / 3.0);
  return f;
}

// The weakest mode's index if one is not significant (|g| under 3 sigma or its peak under the
// noise), else k.
std::size_t weakest_insignificant(const detail::LeastSquares& s, std::size_t k, const FittedBand& b, double c) {
  const MatrixXd cov = covariance(s, k, c);
  const double noise = std::exp(s.p[static_cast<Eigen::Index>(3 * k)]);
  std::size_t worst = k;
  double worst_z = 0.0;
  for (std::size_t m = 0; m < k; ++m) {
    const auto i = static_cast<Eigen::Index>(3 * m);
    const double f = std::exp(s.p[i]), z = std::exp(s.p[i + 1]), g = s.p[i + 2];
    const double e = b.E(f);
    const double snr = e * g * g / (4.0 * z * z) / noise;
    const double sig = std::abs(g) / std::sqrt(std::max(cov(i + 2, i + 2), 1e-300));
    const double zscore = std::min(sig / 3.0, snr);
    if (zscore < 1.0 && (worst == k || zscore < worst_z)) {
      worst = m;
      worst_z = zscore;
    }
  }
  return worst;
}
}  // namespace

namespace {
void check_fit(const ResonanceFit& fit, const FittedBand& b, bool converged) {
  if (!converged) throw Error("the modal fit of the spectrum did not converge in 300 iterations");
  for (const ResonanceMode& m : fit.modes)
    if (!(m.zeta >= 1e-4 && m.zeta_sigma > 0.0 && std::isfinite(m.amplitude) && std::isfinite(m.freq_sigma)))
      throw Error(
          fmt::format("the fit is degenerate: the mode at {:.4g} Hz went to zeta {:.3g} (+- {:.3g}), a peak "
                      "far narrower than bins of {:.3g} Hz resolve: the spectrum is not the model's (a tap "
                      "test: fit its ring-down with posicast identify --from after the tap; or a sweep's "
                      "options that differ from the test run)",
                      m.freq, m.zeta, m.zeta_sigma, b.df));
  for (const ResonanceMode& m : fit.modes)
    if (m.freq < b.f.front() || m.freq > b.f.back())
      throw Error(
          fmt::format("a mode was fitted at {:.4g} Hz, outside the band fitted ({:.4g} to {:.4g} Hz inside "
                      "the sweep {}:{}): the spectrum is not {} mode(s) of the model",
                      m.freq, b.f.front(), b.f.back(), b.sweep.lo, b.sweep.hi, fit.modes.size()));
}

void add_warnings(ResonanceFit& fit, const WelchSpectrum& s) {
  for (const ResonanceMode& m : fit.modes)
    if (2.0 * m.zeta * m.freq < 2.0 * s.resolution)
      fit.warnings.push_back(fmt::format(
          "the mode at {:.4g} Hz is narrower (half-power width {:.3g} Hz) than two bins of {:.3g} Hz: its zeta is "
          "limited by the resolution; log a longer sweep (a slower --rate) for a finer one",
          m.freq, 2.0 * m.zeta * m.freq, s.resolution));
  if (fit.residual_rms > 0.5)
    fit.warnings.push_back(
        fmt::format("the spectrum departs from the model (rms of ln(psd / model) {:.3g}): check --sweep, --rate and "
                    "--accel-per-hz against the test that was run",
                    fit.residual_rms));
  if (s.max_gap > 1.5)
    fit.warnings.push_back(fmt::format(
        "the log has a gap of {:.3g} mean sample steps: samples were dropped, and the spectrum is smeared", s.max_gap));
}
}  // namespace

double ExcitationPsd::operator()(double f) const noexcept {
  if (measured.empty()) return sweep_psd(sweep, f, duration);
  const auto it = std::upper_bound(freq.begin(), freq.end(), f);
  if (it == freq.begin() || it == freq.end()) return 0.0;
  const auto i = static_cast<std::size_t>(it - freq.begin());
  const double x = (f - freq[i - 1]) / (freq[i] - freq[i - 1]);
  return (1.0 - x) * measured[i - 1] + x * measured[i];
}

ResonanceFit fit_resonance(const WelchSpectrum& s, std::span<const double> psd, const ResonanceOptions& o,
                           std::span<const double> excitation) {
  check_sweep(o.sweep);
  if (!excitation.empty() && excitation.size() != psd.size())
    throw ArgumentError("excitation", fmt::format(" has {} bins, the spectrum {}", excitation.size(), psd.size()));
  const ExcitationPsd E{o.sweep, s.duration, s.freq, excitation};
  if (o.modes > 3) throw ArgumentError("modes", fmt::format(" must be 1, 2 or 3 (0: found), got {}", o.modes));
  const auto [from, to] = band_of(s, o.sweep);
  // Without a logged command the spectrum is read as the sweep's: a log much shorter than the sweep
  // takes is another test (a tap's ring-down, a sweep run with other options).
  const double sweep_time = (o.sweep.hi - o.sweep.lo) / o.sweep.rate;
  if (excitation.empty() && s.duration < 0.5 * sweep_time)
    throw Error(fmt::format(
        "the log lasts {:.4g} s, but the sweep {}:{} Hz at {} Hz/s takes {:.4g} s: not that sweep (give --sweep and "
        "--rate as the test ran); a tap test's ring-down is a free decay: posicast identify --in LOG --column C "
        "--from T, T after the tap",
        s.duration, o.sweep.lo, o.sweep.hi, o.sweep.rate, sweep_time));
  const FittedBand b = make_band(s, psd, E, from, to);
  const std::span<const double> p = psd.subspan(from, to - from);
  const double floor = floor_of(p);
  std::vector<RatioPeak> peaks = find_peaks(b, p, floor, o.modes ? o.modes : 3);
  const double top = *std::max_element(p.begin(), p.end());
  if (peaks.empty())
    throw Error(
        fmt::format("no response above the noise: the spectrum's highest bin in {:.4g} to {:.4g} Hz is {:.3g} "
                    "times its floor {:.3g}, no peak reaches 4 times it",
                    b.f.front(), b.f.back(), top / floor, floor));
  while (o.modes && peaks.size() < o.modes) peaks.push_back(residual_peak(b, fit_peaks(b, peaks, floor), peaks));
  ResonanceFit fit;
  std::sort(peaks.begin(), peaks.end(), [](const RatioPeak& x, const RatioPeak& y) { return x.i < y.i; });
  for (;;) {
    const detail::LeastSquares ls = fit_peaks(b, peaks, floor);
    fit.inflation = long_run_factor(ls.r);
    const std::size_t weak = weakest_insignificant(ls, peaks.size(), b, fit.inflation);
    if (weak < peaks.size()) {
      if (peaks.size() == 1 || o.modes)
        throw Error(
            fmt::format("no response above the noise: the mode near {:.4g} Hz is not significant (gain under 3 "
                        "sigma or its peak under the noise floor)",
                        std::exp(ls.p[static_cast<Eigen::Index>(3 * weak)])));
      fit.warnings.push_back(
          fmt::format("a peak near {:.4g} Hz was not significant and was left out", b.f[peaks[weak].i]));
      peaks.erase(peaks.begin() + static_cast<std::ptrdiff_t>(weak));
      continue;
    }
    fit.modes = resonance_modes_of(ls, peaks.size(), fit.inflation);
    fit.noise = std::exp(ls.p[static_cast<Eigen::Index>(3 * peaks.size())]);
    fit.noise_identified = noise_seen(ls, peaks.size());
    fit.residual_rms = std::sqrt(ls.rss / static_cast<double>(ls.r.size()));
    check_fit(fit, b, ls.converged);
    const VectorXd m = ln_model(b, ls.p, peaks.size());
    fit.fitted.assign(psd.size(), 0.0);
    for (std::size_t i = 0; i < b.f.size(); ++i) fit.fitted[from + i] = std::exp(m[static_cast<Eigen::Index>(i)]);
    break;
  }
  std::sort(fit.modes.begin(), fit.modes.end(), [](const auto& x, const auto& y) { return x.freq < y.freq; });
  fit.band_from = from;
  fit.band_to = to;
  add_warnings(fit, s);
  if (o.shapers) fit.candidates = shaper_candidates(fit.modes, o.sweep, o.scv, fit.recommended, E);
  return fit;
}

double resonance_model(const ResonanceFit& fit, const SweepTest& sweep, double duration, double f, bool noise) {
  std::complex<double> h = 0.0;
  for (const ResonanceMode& m : fit.modes) {
    const double r = f / m.freq;
    h += m.gain / std::complex<double>(1.0 - r * r, 2.0 * m.zeta * r);
  }
  return sweep_psd(sweep, f, duration) * std::norm(h) + (noise ? fit.noise : 0.0);
}

}  // namespace posicast
