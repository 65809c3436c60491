#include "posicast/analysis/smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
// The two offsets as alpha + beta accel: offset_90 = a90 + b90 accel, offset_180 = b180 accel.
struct Offsets {
  double a90 = 0.0, b90 = 0.0, b180 = 0.0;
};

Offsets offsets(std::span<const Impulse> impulses, double scv) {
  if (impulses.empty()) throw ArgumentError("impulses", " must hold at least one impulse");
  if (!(std::isfinite(scv) && scv >= 0.0)) throw ArgumentError("scv", fmt::format(" must be >= 0, got {}", scv));
  double sum = 0.0, shift = 0.0;
  for (const Impulse& i : impulses) {
    if (!std::isfinite(i.t) || !std::isfinite(i.a)) throw ArgumentError("impulses", " must be finite");
    sum += i.a;
    shift += i.a * i.t;
  }
  if (sum == 0.0) throw ArgumentError("impulses", " have amplitudes summing to 0");
  const double ts = shift / sum;
  Offsets o;
  for (const Impulse& i : impulses) {
    const double d = i.t - ts;
    if (i.t >= ts) {
      o.a90 += i.a * scv * d;
      o.b90 += i.a * 0.5 * d * d;
    }
    o.b180 += i.a * 0.5 * d * d;
  }
  o.a90 *= std::numbers::sqrt2 / sum;
  o.b90 *= std::numbers::sqrt2 / sum;
  o.b180 /= sum;
  return o;
}
}  // namespace

double shaper_smoothing(std::span<const Impulse> impulses, double accel, double scv) {
  if (!(std::isfinite(accel) && accel >= 0.0))
    throw ArgumentError("accel", fmt::format(" must be >= 0, got {}", accel));
  const Offsets o = offsets(impulses, scv);
  return std::max(o.a90 + o.b90 * accel, o.b180 * accel);
}

double shaper_max_accel(std::span<const Impulse> impulses, double scv, double target) {
  if (!(std::isfinite(target) && target > 0.0))
    throw ArgumentError("target_smoothing", fmt::format(" must be > 0, got {}", target));
  const Offsets o = offsets(impulses, scv);
  if (o.a90 > target) return 0.0;
  double a = std::numeric_limits<double>::infinity();
  if (o.b90 > 0.0) a = std::min(a, (target - o.a90) / o.b90);
  if (o.b180 > 0.0) a = std::min(a, target / o.b180);
  return a;
}

double shaper_attenuation(std::span<const Impulse> impulses, double f_hz, double zeta) {
  double sum = 0.0;
  for (const Impulse& i : impulses) sum += i.a;
  if (impulses.empty() || sum == 0.0) throw ArgumentError("impulses", " must have a nonzero sum");
  const double w = 2.0 * std::numbers::pi * f_hz, wd = w * std::sqrt(std::max(0.0, 1.0 - zeta * zeta));
  const double tn = impulses.back().t;
  std::complex<double> s = 0.0;
  for (const Impulse& i : impulses) s += i.a * std::exp(-zeta * w * (tn - i.t)) * std::polar(1.0, wd * i.t);
  return std::abs(s) / std::abs(sum);
}

double remaining_vibration(std::span<const double> attenuation, std::span<const double> psd) {
  if (attenuation.size() != psd.size()) throw ArgumentError("psd", " must have as many values as the attenuation");
  double peak = 0.0;
  for (double p : psd) peak = std::max(peak, p);
  const double threshold = peak / 20.0;
  double left = 0.0, all = 0.0;
  for (std::size_t i = 0; i < psd.size(); ++i) {
    left += std::max(attenuation[i] * psd[i] - threshold, 0.0);
    all += std::max(psd[i] - threshold, 0.0);
  }
  return all > 0.0 ? left / all : 0.0;
}

double remaining_vibration(std::span<const Impulse> impulses, std::span<const double> freqs,
                           std::span<const double> psd, double zeta) {
  if (freqs.size() != psd.size()) throw ArgumentError("psd", " must have as many values as freqs");
  std::vector<double> att(freqs.size());
  for (std::size_t i = 0; i < freqs.size(); ++i) att[i] = shaper_attenuation(impulses, freqs[i], zeta);
  return remaining_vibration(att, psd);
}

}  // namespace posicast
