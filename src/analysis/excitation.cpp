#include "posicast/analysis/excitation.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
void require_positive(double x, const char* name) {
  if (!(std::isfinite(x) && x > 0.0)) throw ArgumentError(name, fmt::format(" must be finite and > 0, got {}", x));
}
}  // namespace

void check_sweep(const SweepTest& s) {
  require_positive(s.lo, "sweep");
  require_positive(s.rate, "rate");
  require_positive(s.accel_per_hz, "accel_per_hz");
  if (!(std::isfinite(s.hi) && s.hi > s.lo))
    throw ArgumentError("sweep", fmt::format(" {}:{} needs LO < HI, both finite and > 0", s.lo, s.hi));
  if ((s.hi * s.hi - s.lo * s.lo) / s.rate > 2e7)  // about (hi^2 - lo^2) / rate half periods
    throw ArgumentError("rate",
                        fmt::format(" {} Hz/s makes the sweep {}:{} longer than 1e7 half periods", s.rate, s.lo, s.hi));
}

void check_pulse(const PulseTest& p) {
  require_positive(p.accel, "accel");
  require_positive(p.width, "width");
  if (!(std::isfinite(p.duration) && p.duration >= p.width))
    throw ArgumentError("duration", fmt::format(" {} s must be at least the pulse's width {} s", p.duration, p.width));
}

std::vector<AccelSegment> sweep_segments(const SweepTest& s) {
  check_sweep(s);
  std::vector<AccelSegment> out;
  double f = s.lo, t = 0.0, sign = 1.0;
  while (f <= s.hi + 1e-9) {
    const double quarter = 0.25 / f, a = s.accel_per_hz * f;
    t += quarter;
    out.push_back({t, sign * a, f});
    t += quarter;
    out.push_back({t, -sign * a, f});
    f += 2.0 * quarter * s.rate;
    sign = -sign;
  }
  return out;
}

std::vector<AccelSegment> pulse_segments(const PulseTest& p) {
  check_pulse(p);
  std::vector<AccelSegment> out{{p.width / 2, p.accel, 0.0}, {p.width, -p.accel, 0.0}};
  if (p.duration > p.width) out.push_back({p.duration, 0.0, 0.0});
  return out;
}

double sweep_duration(const SweepTest& s) { return sweep_segments(s).back().t_end; }

std::string_view profile_name(Profile p) noexcept {
  switch (p) {
    case Profile::acceleration: return "acceleration";
    case Profile::velocity: return "velocity";
    case Profile::position: return "position";
  }
  return "unknown";
}

void sample_profile(const std::vector<AccelSegment>& segments, double dt,
                    const std::function<void(double, double, double, double)>& out, std::size_t max_samples) {
  if (!(std::isfinite(dt) && dt > 0.0)) throw ArgumentError("dt", fmt::format(" must be finite and > 0, got {}", dt));
  if (segments.empty()) return;
  const double end = segments.back().t_end;
  if (end / dt > static_cast<double>(max_samples))
    throw ArgumentError("dt", fmt::format(" {} s makes the {:.6g} s test more than {} samples", dt, end, max_samples));
  double t0 = 0.0, v0 = 0.0, x0 = 0.0;  // the current segment's start and its state there
  std::size_t seg = 0;
  for (std::size_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t > end * (1.0 + 1e-12)) break;
    while (seg + 1 < segments.size() && t >= segments[seg].t_end) {
      const double h = segments[seg].t_end - t0, a = segments[seg].accel;
      x0 += v0 * h + 0.5 * a * h * h;
      v0 += a * h;
      t0 = segments[seg].t_end;
      ++seg;
    }
    const double a = segments[seg].accel, h = t - t0;
    out(t, a, v0 + a * h, x0 + v0 * h + 0.5 * a * h * h);
  }
}

double sweep_psd(const SweepTest& s, double f, double log_duration) noexcept {
  if (f < s.lo || f > s.hi) return 0.0;
  const double a = s.accel_per_hz * f;
  return 8.0 * a * a / (std::numbers::pi * std::numbers::pi * s.rate * log_duration);
}

}  // namespace posicast
