#include "posicast/shaper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "posicast/error.hpp"

namespace posicast {

Shaper::Shaper() : impulses_{{0.0, 1.0}}, type_("none") {}

Shaper::Shaper(std::vector<Impulse> impulses, std::string type)
    : impulses_(std::move(impulses)), type_(std::move(type)) {
  if (impulses_.empty()) throw Error("shaper needs at least one impulse");
  for (const auto& p : impulses_) {
    if (!std::isfinite(p.t) || !std::isfinite(p.a) || p.t < 0.0)
      throw Error(fmt::format("shaper impulse (t={}, a={}) needs finite a and finite t >= 0", p.t, p.a));
  }
  std::stable_sort(impulses_.begin(), impulses_.end(),
                   [](const Impulse& x, const Impulse& y) { return x.t < y.t; });
  std::vector<Impulse> merged;
  for (const auto& p : impulses_) {
    if (!merged.empty() && merged.back().t == p.t) merged.back().a += p.a;
    else merged.push_back(p);
  }
  impulses_ = std::move(merged);
}

double Shaper::gain() const noexcept {
  double g = 0.0;
  for (const auto& p : impulses_) g += p.a;
  return g;
}

Shaper Shaper::on_grid(double dt, GridPlacement placement) const {
  require(check::positive(dt), "dt");
  if (duration() / dt > 1e8)
    throw Error(fmt::format("dt = {} s is too small for a {} s shaper: it would need more than 1e8 "
                            "samples of history", dt, duration()));
  std::vector<Impulse> taps;
  for (const auto& p : impulses_) {
    const double k = p.t / dt;
    if (placement == GridPlacement::nearest) {
      taps.push_back({std::round(k) * dt, p.a});
      continue;
    }
    const double lo = std::floor(k);
    const double f = k - lo;
    taps.push_back({lo * dt, (1.0 - f) * p.a});
    if (f > 0.0) taps.push_back({(lo + 1.0) * dt, f * p.a});
  }
  return Shaper(std::move(taps), type_ + "@grid");
}

// Eqs. (1)-(4).
Shaper zv_shaper(const Mode& mode) {
  const double zeta = mode.zeta();
  // eq. (2) as 1/(1 + e^{-x}): the printed e^x/(1 + e^x) overflows for zeta near 1
  const double a1 = 1.0 / (1.0 + std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)));
  if (1.0 - a1 <= 4.0 * std::numeric_limits<double>::epsilon())
    throw Error(fmt::format("zeta = {} is too close to 1 for a ZV shaper: its second impulse "
                            "(A2 = {:.3g}) vanishes in double precision", zeta, 1.0 - a1));
  const double t2 = std::numbers::pi / mode.wd();  // eq. (4)
  return Shaper({{0.0, a1}, {t2, 1.0 - a1}}, "zv");  // eq. (3)
}

Shaper convolve(const Shaper& a, const Shaper& b) {
  std::vector<Impulse> out;
  out.reserve(a.impulses().size() * b.impulses().size());
  for (const auto& p : a.impulses())
    for (const auto& q : b.impulses()) out.push_back({p.t + q.t, p.a * q.a});
  return Shaper(std::move(out), a.type() + "*" + b.type());
}

std::complex<double> residual_vector(const Shaper& shaper, const Mode& mode) {
  const double tn = shaper.duration();
  std::complex<double> sum{0.0, 0.0};
  for (const auto& p : shaper.impulses())
    sum += p.a * std::polar(std::exp(mode.sigma() * (p.t - tn)), mode.wd() * p.t);
  return sum / shaper.gain();
}

double residual_vibration(const Shaper& shaper, const Mode& mode) {
  return std::abs(residual_vector(shaper, mode));
}

const std::vector<std::string>& shaper_types() {
  static const std::vector<std::string> types{"none", "zv"};
  return types;
}

Shaper make_shaper(std::string_view type, const Mode& mode) {
  if (type == "none") return Shaper();
  if (type == "zv") return zv_shaper(mode);
  throw Error(fmt::format("unknown shaper type '{}' (expected one of: {})", type,
                          fmt::join(shaper_types(), ", ")));
}

namespace {
// One delayed, scaled copy a*x(t - tau) of the command, walked forward in time. Knot times are
// shifted once and never shifted back, so a jump stays a jump whatever the rounding.
struct ShiftedCopy {
  const std::vector<Knot>* knots;
  std::vector<double> times;
  double a;
  std::size_t next = 0;  // first knot with time >= the current breakpoint

  // Left and right limits at breakpoint b (b never decreases between calls).
  void limits_at(double b, double& left, double& right) {
    const auto& k = *knots;
    const std::size_t n = k.size();
    while (next < n && times[next] < b) ++next;
    if (next < n && times[next] == b) {
      left = next == 0 ? 0.0 : k[next].y;
      std::size_t last = next;
      while (last + 1 < n && times[last + 1] == b) ++last;
      right = k[last].y;
    } else if (next == 0) {
      left = right = 0.0;
    } else if (next == n) {
      left = right = k[n - 1].y;
    } else {
      const double t0 = times[next - 1];
      const double t1 = times[next];
      left = right = k[next - 1].y + (k[next].y - k[next - 1].y) * ((b - t0) / (t1 - t0));
    }
    left *= a;
    right *= a;
  }
};
}  // namespace

PiecewiseLinear shape(const PiecewiseLinear& command, const Shaper& shaper) {
  const auto& knots = command.knots();
  if (knots.empty()) return {};
  std::vector<ShiftedCopy> copies;
  std::vector<double> breaks;
  for (const auto& p : shaper.impulses()) {
    ShiftedCopy c{&knots, {}, p.a};
    c.times.reserve(knots.size());
    for (const auto& k : knots) c.times.push_back(k.t + p.t);
    breaks.insert(breaks.end(), c.times.begin(), c.times.end());
    copies.push_back(std::move(c));
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

  std::vector<Knot> out;
  out.reserve(2 * breaks.size());
  for (double b : breaks) {
    double before = 0.0;
    double after = 0.0;
    for (auto& c : copies) {
      double l = 0.0;
      double r = 0.0;
      c.limits_at(b, l, r);
      before += l;
      after += r;
    }
    if (before != after) out.push_back({b, before});
    out.push_back({b, after});
  }
  return tidy(std::move(out));
}

}  // namespace posicast
