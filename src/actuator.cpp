#include "posicast/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "posicast/error.hpp"

namespace posicast {

DeadZone::DeadZone(double width) : d(width) { require(check::non_negative(width), "dead-zone width d"); }

StaticMap DeadZone::static_map() const {
  if (d == 0.0) return StaticMap::identity();
  return StaticMap({-d, d}, {{1.0, d}, {0.0, 0.0}, {1.0, -d}}, {0.0, 0.0});
}

InverseDeadZone::InverseDeadZone(double modeled_width) : d_m(modeled_width) {
  require(check::non_negative(modeled_width), "inverse dead-zone width d_m");
}

StaticMap InverseDeadZone::static_map() const {  // eq. (25)
  if (d_m == 0.0) return StaticMap::identity();
  return StaticMap({0.0}, {{1.0, -d_m}, {1.0, d_m}}, {0.0});
}

Saturation::Saturation(double lim) : limit(lim) { require(check::positive(lim), "saturation limit"); }

StaticMap Saturation::static_map() const {
  return StaticMap({-limit, limit}, {{0.0, -limit}, {1.0, 0.0}, {0.0, limit}}, {-limit, limit});
}

RateLimiter::RateLimiter(double slew_rate) : rate(slew_rate) {
  require(check::positive(slew_rate), "rate limit");
}

namespace {
// Follows the input u(t) = ua + m (t - ta) over [ta, tb] (tb may be +inf with m = 0), moving the
// output y at no more than `rate`. Appends a knot at every change of regime: each point where the
// output catches up with the input, and the segment end.
void follow(double rate, double ta, double ua, double tb, double ub, double m, double& y,
            std::vector<Knot>& out) {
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

PiecewiseLinear RateLimiter::apply(const PiecewiseLinear& x) const {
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
      throw Error(fmt::format("rate limit {} is too small for this command: following it takes "
                              "longer than double precision can represent", rate));
  return tidy(std::move(out));
}

std::string block_name(const Block& block) {
  struct {
    std::string operator()(const DeadZone&) const { return "deadzone"; }
    std::string operator()(const InverseDeadZone&) const { return "inverse_deadzone"; }
    std::string operator()(const Saturation&) const { return "saturation"; }
    std::string operator()(const RateLimiter&) const { return "rate_limit"; }
  } name;
  return std::visit(name, block);
}

PiecewiseLinear apply(const Block& block, const PiecewiseLinear& x) {
  return std::visit(
      [&](const auto& b) -> PiecewiseLinear {
        if constexpr (std::is_same_v<std::decay_t<decltype(b)>, RateLimiter>) return b.apply(x);
        else return b.static_map().apply(x);
      },
      block);
}

PiecewiseLinear Chain::apply(const PiecewiseLinear& x) const {
  PiecewiseLinear y = x;
  for (const auto& b : blocks_) y = posicast::apply(b, y);
  return y;
}

std::vector<PiecewiseLinear> Chain::stages(const PiecewiseLinear& x) const {
  std::vector<PiecewiseLinear> out;
  const PiecewiseLinear* in = &x;
  for (const auto& b : blocks_) {
    out.push_back(posicast::apply(b, *in));
    in = &out.back();
  }
  return out;
}

}  // namespace posicast
