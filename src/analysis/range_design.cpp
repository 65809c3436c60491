#include "posicast/analysis/range_design.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"
#include "posicast/analysis/closed_form.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace {
constexpr double kGolden = 0.6180339887498949;

// Golden section for the maximum of f on [lo, hi] (f unimodal there) down to tol: {argmax, max}.
std::pair<double, double> golden(const std::function<double(double)>& f, double lo, double hi, double tol) {
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  while (hi - lo > tol) {
    if (f1 > f2) hi = x2, x2 = x1, f2 = f1, x1 = hi - kGolden * (hi - lo), f1 = f(x1);
    else lo = x1, x1 = x2, f1 = f2, x2 = lo + kGolden * (hi - lo), f2 = f(x2);
  }
  return f1 > f2 ? std::pair{x1, f1} : std::pair{x2, f2};
}

// The maximum of f on [a, b]: a scan of n + 1 points, then golden section on the bracket around
// the best sample, or (every_peak) around every local maximum of the scan: two humps of nearly
// the same height (the EI family's) must both be refined, as the scan can miss the higher one's
// top by V'' h^2 / 8 and rank it below a range edge. Returns {argmax, max}.
std::pair<double, double> maximize(const std::function<double(double)>& f, double a, double b, int n, double tol,
                                   bool every_peak = false) {
  const double h = (b - a) / n;
  std::vector<double> v(static_cast<std::size_t>(n) + 1);
  std::size_t best_i = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = f(i == v.size() - 1 ? b : a + h * static_cast<double>(i));
    if (v[i] > v[best_i]) best_i = i;
  }
  std::pair<double, double> best{best_i == v.size() - 1 ? b : a + h * static_cast<double>(best_i), v[best_i]};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool peak = (i == 0 || v[i] >= v[i - 1]) && (i + 1 == v.size() || v[i] >= v[i + 1]);
    if (!(every_peak ? peak : i == best_i)) continue;
    const double x = a + h * static_cast<double>(i);
    const auto refined = golden(f, std::max(a, x - h), std::min(b, x + h), tol);
    if (refined.second > best.second) best = refined;
  }
  return best;
}

Mode mode_of(double wn, double zeta) {
  const Expected<Mode> m = Mode::make(wn, zeta);
  if (!m) throw Error(fmt::format("wn = {} rad/s, zeta = {}: {}", wn, zeta, message(m.status())));
  return *m;
}

// The worst V of the unit-mode shaper over the ratios [r0, r1].
std::pair<double, double> window_max(const Shaper& unit, double zeta, double r0, double r1) {
  const double step = std::numbers::pi / (40.0 * std::max(unit.duration(), 1e-9));
  const int n =
      static_cast<int>(std::clamp(std::ceil((r1 - r0) / step), 8.0, 200000.0));  // clamped as a double: no int overflow
  return maximize([&](double r) { return residual_vibration(unit, Mode(r, zeta)); }, r0, r1, n, 1e-12, true);
}

// Every family of the registry but none.
constexpr auto kDefaultFamilies = [] {
  std::array<ShaperType, shaper_families().size() - 1> types{};
  std::size_t n = 0;
  for (const ShaperFamily& f : shaper_families())
    if (f.type != ShaperType::none) types[n++] = f.type;
  return types;
}();
}  // namespace

double pendulum_wn(double length) {
  if (!(std::isfinite(length) && length > 0.0))
    throw Error(fmt::format("a cable length must be a finite number > 0 m, got {}", length));
  return std::sqrt(9.80665 / length);
}

RangeDesign design_for_range(double wn_lo, double wn_hi, double zeta, double vtol,
                             std::span<const ShaperType> families) {
  mode_of(wn_lo, zeta);
  mode_of(wn_hi, zeta);
  if (!(wn_lo < wn_hi)) throw Error(fmt::format("the range needs LO < HI, got {} and {} rad/s", wn_lo, wn_hi));
  if (!(vtol > 0.0 && vtol < 1.0)) throw Error(fmt::format("vtol must be in (0, 1), got {}", vtol));
  if (families.empty()) families = kDefaultFamilies;
  RangeDesign out{wn_lo, wn_hi, zeta, vtol, {}, {}, {}};
  const double rho = wn_hi / wn_lo;
  for (const ShaperType type : families) {
    const ShaperFamily* family = find_shaper_family(type);
    const bool banded = family != nullptr && family->band;
    ShaperDesign d;
    d.vtol = vtol;
    // A family that takes a band covers the range itself: its band, in ratios of the geometric mean.
    if (banded) d.band_low = 1.0 / std::sqrt(rho), d.band_high = std::sqrt(rho);
    const Expected<Shaper> unit = design_shaper(type, Mode(1.0, zeta), d);
    if (!unit) {
      out.skipped.push_back(fmt::format("{}: {}", shaper_type_name(type), message(unit.status())));
      continue;
    }
    // The worst V over the range as a function of log(w_design / wn_lo) in [0, log rho].
    const auto worst = [&](double s) { return window_max(*unit, zeta, std::exp(-s), rho * std::exp(-s)).second; };
    double s = 0.5 * std::log(rho);
    if (!banded) {
      const auto [arg, value] = maximize([&](double x) { return -worst(x); }, 0.0, std::log(rho), 240, 1e-10);
      s = arg;
      (void)value;
    }
    const double w = wn_lo * std::exp(s);
    const auto [r_at, v] = window_max(*unit, zeta, std::exp(-s), rho * std::exp(-s));
    RangeCandidate c;
    c.type = type;
    c.design = mode_of(w, zeta);
    c.shaper = designed_shaper(type, c.design, d);
    c.worst = v;
    c.worst_wn = r_at * w;
    c.meets = v <= vtol * (1.0 + 1e-9);
    out.candidates.push_back(std::move(c));
  }
  for (std::size_t i = 0; i < out.candidates.size(); ++i) {
    const RangeCandidate& c = out.candidates[i];
    if (c.meets && (!out.chosen || c.shaper.duration() < out.candidates[*out.chosen].shaper.duration())) out.chosen = i;
  }
  return out;
}

const RangeCandidate& chosen_candidate(const RangeDesign& d) {
  if (d.chosen) return d.candidates[*d.chosen];
  const auto best =
      std::min_element(d.candidates.begin(), d.candidates.end(),
                       [](const RangeCandidate& a, const RangeCandidate& b) { return a.worst < b.worst; });
  const double hz = 0.5 / std::numbers::pi;
  if (best == d.candidates.end()) throw Error(fmt::format("no shaper family designs for zeta = {}", d.zeta));
  throw Error(fmt::format("no shaper family keeps V <= {} over {:.6g} to {:.6g} Hz: the best, {}, leaves {:.3g}",
                          d.vtol, d.wn_lo * hz, d.wn_hi * hz, shaper_type_name(best->type), best->worst));
}

RangeDeadzone worst_over_range(const Shaper& shaper, double wn_lo, double wn_hi, double zeta, double H, double d) {
  mode_of(wn_lo, zeta);
  mode_of(wn_hi, zeta);
  if (!(wn_lo < wn_hi)) throw Error(fmt::format("the range needs LO < HI, got {} and {} rad/s", wn_lo, wn_hi));
  require(check::finite(H), "H");
  if (H == 0.0) throw Error("the step height H must not be 0");
  const auto r = [&](double d_m) {
    return [&, d_m](double w) {
      const Mode m(w, zeta);
      return (d_m == 0.0 ? closed_form::shaped_step_deadzone(shaper, m, H, d)
                         : closed_form::shaped_step_inverse_deadzone(shaper, m, H, d, d_m))
                 .magnitude() /
             std::abs(H);
    };
  };
  const double tol = 1e-12 * wn_hi;
  return {maximize(r(0.0), wn_lo, wn_hi, 2000, tol).second,
          d == 0.0 ? maximize(r(0.0), wn_lo, wn_hi, 2000, tol).second : maximize(r(d), wn_lo, wn_hi, 2000, tol).second};
}

}  // namespace posicast
