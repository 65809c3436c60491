#include "posicast/identify/noise_model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

namespace posicast {

std::string NoiseModel::name() const { return ar.empty() ? "white" : fmt::format("AR({})", ar.size()); }

// (q/k)^(1/3) is nearly normal, mean 1 - 2/(9k), variance 2/(9k).
double chi2_survival(double q, double k) {
  const double v = 2.0 / (9.0 * k);
  const double z = (std::cbrt(q / k) - (1.0 - v)) / std::sqrt(v);
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

void whiten(std::span<const double> ar, std::span<const double> r, std::span<double> out) noexcept {
  const std::size_t p = ar.size();
  for (std::size_t t = p; t < r.size(); ++t) {
    double e = r[t];
    for (std::size_t j = 1; j <= p; ++j) e -= ar[j - 1] * r[t - j];
    out[t - p] = e;
  }
}

double ljung_box_p(std::span<const double> e, std::size_t lags, std::size_t fitted) {
  const auto n = static_cast<double>(e.size());
  if (lags <= fitted || e.size() <= lags) return 1.0;
  const double mean = std::accumulate(e.begin(), e.end(), 0.0) / n;
  double c0 = 0.0;
  for (double v : e) c0 += (v - mean) * (v - mean);
  if (!(c0 > 0.0)) return 1.0;
  double q = 0.0;
  for (std::size_t k = 1; k <= lags; ++k) {
    double ck = 0.0;
    for (std::size_t t = k; t < e.size(); ++t) ck += (e[t] - mean) * (e[t - k] - mean);
    const double rho = ck / c0;
    q += rho * rho / (n - static_cast<double>(k));
  }
  return chi2_survival(n * (n + 2.0) * q, static_cast<double>(lags - fitted));
}

NoiseModel fit_noise(std::span<const double> r, std::size_t max_order) {
  const std::size_t n = r.size();
  const double mean = n > 0 ? std::accumulate(r.begin(), r.end(), 0.0) / static_cast<double>(n) : 0.0;
  std::vector<double> f(n), b(n);
  for (std::size_t t = 0; t < n; ++t) f[t] = b[t] = r[t] - mean;
  double power = 0.0;
  for (double v : f) power += v * v;
  power /= std::max<double>(1.0, static_cast<double>(n));
  // Burg: a[0] = 1, r_t + sum a_j r_{t-j} = e_t; each order's reflection coefficient k minimizes
  // the forward and backward prediction errors together.
  const std::size_t top = std::min(max_order, n / 10);
  std::vector<double> a{1.0}, best_a{1.0};
  const double log_n = std::log(static_cast<double>(std::max<std::size_t>(n, 2)));
  double best_bic = static_cast<double>(n) * std::log(std::max(power, 1e-300));
  for (std::size_t m = 1; m <= top && power > 0.0; ++m) {
    double num = 0.0, den = 0.0;
    for (std::size_t t = m; t < n; ++t) num += f[t] * b[t - 1], den += f[t] * f[t] + b[t - 1] * b[t - 1];
    if (!(den > 0.0)) break;
    const double k = -2.0 * num / den;
    for (std::size_t t = n - 1; t >= m; --t) {
      const double ft = f[t];
      f[t] = ft + k * b[t - 1];
      b[t] = b[t - 1] + k * ft;
    }
    a.push_back(0.0);
    const std::vector<double> previous = a;
    for (std::size_t j = 1; j <= m; ++j) a[j] = previous[j] + k * previous[m - j];
    power *= 1.0 - k * k;
    const double bic = static_cast<double>(n) * std::log(std::max(power, 1e-300)) + static_cast<double>(m) * log_n;
    if (bic < best_bic) best_bic = bic, best_a = a;
  }
  NoiseModel model;
  for (std::size_t j = 1; j < best_a.size(); ++j) model.ar.push_back(-best_a[j]);
  std::vector<double> centred(n), e(n - std::min(n, model.ar.size()));
  for (std::size_t t = 0; t < n; ++t) centred[t] = r[t] - mean;
  whiten(model.ar, centred, e);
  double ss = 0.0;
  for (double v : e) ss += v * v;
  model.sigma = std::sqrt(ss / std::max<double>(1.0, static_cast<double>(e.size())));
  model.lags = std::min<std::size_t>(20, e.size() / 10);
  if (model.lags <= model.ar.size()) model.lags = 0;
  model.whiteness_p = model.lags > 0 ? ljung_box_p(e, model.lags, model.ar.size()) : 1.0;
  return model;
}

}  // namespace posicast
