#include "posicast/analysis/piecewise_linear.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"

namespace posicast {

namespace {
double lerp_at(const Knot& a, const Knot& b, double t) noexcept {
  return a.y + (b.y - a.y) * ((t - a.t) / (b.t - a.t));
}
}  // namespace

PiecewiseLinear::PiecewiseLinear(std::vector<Knot> knots) : knots_(std::move(knots)) {
  for (std::size_t k = 0; k < knots_.size(); ++k) {
    const Knot& p = knots_[k];
    if (!std::isfinite(p.t) || !std::isfinite(p.y))
      throw Error(fmt::format("knot {} (t={}, y={}) is not finite", k, p.t, p.y));
    if (k > 0 && p.t < knots_[k - 1].t)
      throw Error(fmt::format("knot {}: time {} is before the previous knot's {}", k, p.t, knots_[k - 1].t));
    if (k > 1 && p.t == knots_[k - 2].t) throw Error(fmt::format("knot {}: more than two knots at t={}", k, p.t));
  }
}

PiecewiseLinear PiecewiseLinear::step(double height, double t0) {
  require(check::finite(height), "step height");
  require(check::finite(t0), "step time");
  return PiecewiseLinear({{t0, height}});
}

PiecewiseLinear PiecewiseLinear::from_samples(std::span<const double> t, std::span<const double> u, Interp interp) {
  if (t.size() != u.size()) throw Error(fmt::format("{} sample times but {} values", t.size(), u.size()));
  std::vector<Knot> knots;
  knots.reserve(interp == Interp::hold ? 2 * t.size() : t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(u[k]))
      throw Error(fmt::format("sample {} (t={}, u={}) is not finite", k, t[k], u[k]));
    if (k > 0 && !(t[k] > t[k - 1]))
      throw Error(fmt::format("sample {}: t={} is not after the previous t={}", k, t[k], t[k - 1]));
    if (interp == Interp::hold && k > 0) knots.push_back({t[k], u[k - 1]});
    knots.push_back({t[k], u[k]});
  }
  return tidy(std::move(knots));
}

double PiecewiseLinear::operator()(double t) const noexcept {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t, [](double v, const Knot& k) { return v < k.t; });
  if (it == knots_.begin()) return 0.0;
  if (it == knots_.end()) return knots_.back().y;
  return lerp_at(*(it - 1), *it, t);
}

double PiecewiseLinear::left(double t) const noexcept {
  const auto it = std::lower_bound(knots_.begin(), knots_.end(), t, [](const Knot& k, double v) { return k.t < v; });
  if (it == knots_.begin()) return 0.0;
  if (it == knots_.end()) return knots_.back().y;
  return lerp_at(*(it - 1), *it, t);
}

double PiecewiseLinear::settle_time() const noexcept {
  if (knots_.empty()) return 0.0;
  std::size_t k = knots_.size() - 1;
  const double final = knots_[k].y;
  while (k > 0 && knots_[k - 1].y == final) --k;
  return knots_[k].t;
}

PiecewiseLinear tidy(std::vector<Knot> knots) {
  // In place: the knots kept, knots[0, n), never run ahead of the one read.
  std::size_t n = 0;
  for (const Knot k : knots) {
    if (n >= 1 && knots[n - 1].t == k.t && knots[n - 1].y == k.y) continue;  // duplicate
    if (n >= 2 && knots[n - 1].t == k.t && knots[n - 2].t == k.t) {          // 3 at one time
      knots[n - 1] = k;
      if (knots[n - 2].y == k.y) --n;
      continue;
    }
    if (n >= 2 && knots[n - 1].y == k.y && knots[n - 2].y == k.y) {  // extend a constant run
      knots[n - 1] = k;
      continue;
    }
    knots[n++] = k;
  }
  knots.resize(n);
  while (knots.size() >= 2 && knots[knots.size() - 1].y == knots[knots.size() - 2].y) knots.pop_back();
  std::size_t lead = 0;  // zero knots before the first change add nothing: the signal starts at 0
  while (lead + 1 < knots.size() && knots[lead].y == 0.0 &&
         (knots[lead + 1].y == 0.0 || knots[lead + 1].t == knots[lead].t))
    ++lead;
  knots.erase(knots.begin(), knots.begin() + static_cast<std::ptrdiff_t>(lead));
  if (knots.size() == 1 && knots[0].y == 0.0) knots.clear();
  return PiecewiseLinear(std::move(knots));
}

}  // namespace posicast
