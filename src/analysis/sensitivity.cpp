#include "posicast/analysis/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "posicast/analysis/limits.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
constexpr double kInside = 1.0 + 1e-9;  // V <= vtol kInside counts as inside the band
constexpr double kBisection = 1e-12;    // bracket width at which bisection stops, in r
constexpr double kScanMin = 1e-3, kScanMax = 1e3;
constexpr long kScanSteps = 10'000'000;  // each edge's scan at most (a shaper of a very long duration)

Mode scaled(const Mode& design, double r) {
  const Expected<Mode> m = Mode::make(r * design.wn(), design.zeta());
  if (!m)
    throw Error(fmt::format("frequency ratio {} gives wn = {} rad/s: {}", r, r * design.wn(), message(m.status())));
  return *m;
}

void require_vtol(double vtol) {
  if (!(vtol > 0.0 && vtol < 1.0)) throw Error(fmt::format("vtol must be in (0, 1), got {}", vtol));
}
}  // namespace

double vibration_at_ratio(const Shaper& shaper, const Mode& design, double r) {
  if (!(std::isfinite(r) && r > 0.0)) throw Error(fmt::format("frequency ratio must be finite and > 0, got {}", r));
  return residual_vibration(shaper, scaled(design, r));
}

SensitivityCurve sensitivity_curve(const Shaper& shaper, const Mode& design, double from, double to, std::size_t points,
                                   std::size_t max_points) {
  if (!(std::isfinite(from) && std::isfinite(to) && from > 0.0 && from < to))
    throw Error(fmt::format("the ratios must satisfy 0 < from < to, got from {} and to {}", from, to));
  if (points < 2) throw ArgumentError("points", fmt::format(" must be at least 2, got {}", points));
  require_within("points", std::to_string(points), static_cast<double>(points), "ratios", "max_points", max_points);
  scaled(design, from);  // both ends in Mode's range: every ratio between is
  scaled(design, to);
  SensitivityCurve c;
  c.ratio.resize(points);
  c.vibration.resize(points);
  const double n = static_cast<double>(points - 1);
  for (std::size_t i = 0; i < points; ++i) {
    const double k = static_cast<double>(i);
    // from + (to - from) k / n, written so that both ends are exact
    const double r = i + 1 == points ? to : (from * (n - k) + to * k) / n;
    c.ratio[i] = r;
    c.vibration[i] = residual_vibration(shaper, scaled(design, r));
  }
  return c;
}

std::optional<Insensitivity> insensitivity(const Shaper& shaper, const Mode& design, double vtol) {
  require_vtol(vtol);
  const auto V = [&](double r) { return residual_vibration(shaper, scaled(design, r)); };
  const auto inside = [&](double r) { return V(r) <= vtol * kInside; };
  if (!inside(1.0)) return std::nullopt;
  // The scan step: a small fraction of the r-period 2 pi / (wn duration) of the latest impulse's phase.
  const double wt = design.wn() * shaper.duration();
  const double h = wt > 0.0 ? std::min(1e-3, 0.01 * 2.0 * std::numbers::pi / wt) : 1e-3;
  const double lo_limit = std::max(kScanMin, 1e-9 / design.wn());
  const double hi_limit = std::min(kScanMax, 1e9 / design.wn());
  // One edge: scan from r = 1 in direction dir until outside, then bisect on V <= vtol
  // (the true crossing) within the last step.
  const auto edge = [&](double dir) {
    double in = 1.0;
    for (long k = 1;; ++k) {
      const double r = 1.0 + dir * h * static_cast<double>(k);
      if (k > kScanSteps)
        throw Error(fmt::format("V <= vtol = {} from r = 1 to r = {} after {} scan steps: the band's edge is not found",
                                vtol, r, kScanSteps));
      if (r < lo_limit || r > hi_limit)
        throw Error(fmt::format("V <= vtol = {} from r = 1 to r = {}: the band's edge is beyond the scan", vtol,
                                dir < 0 ? lo_limit : hi_limit));
      if (!inside(r)) {
        double a = in, b = r;  // V(a) <= vtol (within kInside), V(b) > vtol kInside
        for (int steps = 0; steps < 200 && std::abs(b - a) > kBisection * std::max(1.0, std::abs(a)); ++steps) {
          const double m = 0.5 * (a + b);
          if (m == a || m == b) break;
          (V(m) <= vtol ? a : b) = m;
        }
        return a;
      }
      in = r;
    }
  };
  Insensitivity band;
  band.vtol = vtol;
  band.low = edge(-1.0);
  band.high = edge(+1.0);
  return band;
}

}  // namespace posicast
