#include "posicast/analysis/exact_chain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <fmt/format.h>

#include "posicast/analysis/limits.hpp"

namespace posicast {

StaticMap static_map(const DeadZone& block) {
  const double d = block.d();
  if (d == 0.0) return StaticMap::identity();
  return StaticMap({-d, d}, {{1.0, d}, {0.0, 0.0}, {1.0, -d}}, {0.0, 0.0});
}

StaticMap static_map(const InverseDeadZone& block) {  // eq. (25)
  const double d_m = block.d_m();
  if (d_m == 0.0) return StaticMap::identity();
  return StaticMap({0.0}, {{1.0, -d_m}, {1.0, d_m}}, {0.0});
}

StaticMap static_map(const Saturation& block) {
  const double limit = block.limit();
  return StaticMap({-limit, limit}, {{0.0, -limit}, {1.0, 0.0}, {0.0, limit}}, {-limit, limit});
}

StaticMap static_map(const AsymmetricDeadZone& block) {
  const double dp = block.d_pos();
  const double dn = block.d_neg();
  if (dp == 0.0 && dn == 0.0) return StaticMap::identity();
  // -dn < dp whenever one of them is > 0 (-0 < dp too), so the breakpoints increase.
  return StaticMap({-dn, dp}, {{1.0, dn}, {0.0, 0.0}, {1.0, -dp}}, {0.0, 0.0});
}

PiecewiseLinear exact_output(const Backlash& block, const PiecewiseLinear& x) {
  const auto& k = x.knots();
  if (k.empty()) return {};
  const double b = block.b();
  std::vector<Knot> out;
  out.reserve(2 * k.size() + 1);
  double y = 0.0;  // at rest before the first knot, with x = 0
  out.push_back({k.front().t, 0.0});
  y = block.next(y, k.front().y);  // x jumps from 0 to its first value there
  out.push_back({k.front().t, y});
  for (std::size_t i = 0; i + 1 < k.size(); ++i) {
    const Knot a = k[i];
    const Knot e = k[i + 1];
    if (e.t == a.t) {  // a jump: y moves at once
      y = block.next(y, e.y);
      out.push_back({e.t, y});
      continue;
    }
    // Straight from a to e, so monotone: the side of the gap it moves towards is reached at
    // x = y + b (rising) or y - b (falling), if before e; from there y = x -/+ b.
    const double contact = e.y > a.y ? y + b : y - b;
    const bool reached = e.y > a.y ? e.y > contact : e.y < contact;
    if (reached) {
      if (contact != a.y) {  // still inside the gap at a: y holds until contact
        const double tc = std::clamp(a.t + (contact - a.y) / (e.y - a.y) * (e.t - a.t), a.t, e.t);
        out.push_back({tc, y});
      }
      y = block.next(y, e.y);
    }
    out.push_back({e.t, y});
  }
  for (const Knot& p : out)
    if (!std::isfinite(p.y)) throw Error("a block's output overflows double precision (|value| > 1.8e308)");
  return tidy(std::move(out));
}

namespace {
// Follows the input u(t) = ua + m (t - ta) over [ta, tb] (tb may be +inf with m = 0), moving the
// output y at no more than `rate`. Appends a knot at every change of regime: each point where the
// output catches up with the input, and the segment end.
void follow(double rate, double ta, double ua, double tb, double ub, double m, double& y, std::vector<Knot>& out) {
  double t = ta;
  for (;;) {
    const double e = ua + m * (t - ta) - y;  // gap between input and output now
    if (e == 0.0) {
      if (std::abs(m) <= rate) {  // tracks the input to the end of the segment
        if (std::isfinite(tb)) {
          y = ub;
          out.push_back({tb, y});
        }
        return;
      }
      y += std::copysign(rate, m) * (tb - t);  // the input outruns the limiter
      out.push_back({tb, y});
      return;
    }
    const double s = e > 0.0 ? 1.0 : -1.0;
    const double closing = s * rate - m;  // the gap shrinks at this rate when it has sign s
    const double tc = closing * s > 0.0 ? t + e / closing : std::numeric_limits<double>::infinity();
    if (tc < tb) {
      t = tc;
      y = ua + m * (t - ta);  // exactly on the input, so the next pass sees e == 0
      out.push_back({t, y});
      continue;
    }
    y += s * rate * (tb - t);
    out.push_back({tb, y});
    return;
  }
}
}  // namespace

PiecewiseLinear exact_output(const RateLimiter& block, const PiecewiseLinear& x) {
  const double rate = block.rate();
  const auto& k = x.knots();
  if (k.empty()) return {};
  std::vector<Knot> out;
  out.reserve(2 * k.size() + 2);
  out.push_back({k.front().t, 0.0});
  double y = 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (i + 1 < k.size() && k[i + 1].t == k[i].t) continue;  // jump: start from its far side
    if (i + 1 < k.size()) {
      const double m = (k[i + 1].y - k[i].y) / (k[i + 1].t - k[i].t);
      follow(rate, k[i].t, k[i].y, k[i + 1].t, k[i + 1].y, m, y, out);
    } else {
      follow(rate, k[i].t, k[i].y, inf, k[i].y, 0.0, y, out);
    }
  }
  for (const Knot& p : out)
    if (!std::isfinite(p.t) || !std::isfinite(p.y))
      throw Error(
          fmt::format("rate limit {} is too small for this command: following it takes "
                      "longer than double precision can represent",
                      rate));
  return tidy(std::move(out));
}

PiecewiseLinear exact_output(const Block& block, const PiecewiseLinear& x) {
  return std::visit(
      [&](const auto& b) -> PiecewiseLinear {
        using T = std::decay_t<decltype(b)>;
        if constexpr (std::is_same_v<T, RateLimiter> || std::is_same_v<T, Backlash>) return exact_output(b, x);
        else return static_map(b).apply(x);
      },
      block);
}

PiecewiseLinear exact_output(const Chain& chain, const PiecewiseLinear& x) {
  PiecewiseLinear y = x;
  for (const auto& b : chain.blocks()) y = exact_output(b, y);
  return y;
}

std::vector<PiecewiseLinear> stages(const Chain& chain, const PiecewiseLinear& x) {
  std::vector<PiecewiseLinear> out;
  const PiecewiseLinear* in = &x;
  out.reserve(chain.blocks().size());  // keeps `in` valid
  for (const auto& b : chain.blocks()) {
    out.push_back(exact_output(b, *in));
    in = &out.back();
  }
  return out;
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
  const double impulses = static_cast<double>(shaper.impulses().size()), n = static_cast<double>(knots.size());
  const std::string what = fmt::format("of {} impulses on a command of {} knots", impulses, n);
  require_within("shaper", what, impulses * n, "knots of the shaped command", "max_shaped_knots", limits::shaped_knots);
  require_within("shaper", what, impulses * impulses * n, "knot evaluations (impulses^2 x knots)",
                 "max_shape_evaluations", limits::shape_evaluations);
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
