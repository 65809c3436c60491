#include "posicast/analysis/range_design.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "golden.hpp"
#include "posicast/analysis/check.hpp"
#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace {
using detail::kGolden;

// Golden section for the maximum of f on [lo, hi] (f unimodal there) down to a bracket of
// rel_tol times the larger of |lo| + |hi| and the first bracket's width, so that it ends whatever
// the scale (an absolute 1e-12 is finer than one ulp of 8300: issue 23), and after at most
// kGoldenSteps steps (0.618^200 ~ 1e-42 of the bracket) in any case: {argmax, max}.
constexpr int kGoldenSteps = 200;
std::pair<double, double> golden(const std::function<double(double)>& f, double lo, double hi, double rel_tol) {
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  const double tol = rel_tol * std::max(std::abs(lo) + std::abs(hi), hi - lo);
  for (int step = 0; step < kGoldenSteps && hi - lo > tol; ++step) {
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

// The scan points of window_max over the ratios [r0, r1].
double window_points(const Shaper& unit, double r0, double r1) {
  const double step = std::numbers::pi / (40.0 * std::max(unit.duration(), 1e-9));
  return std::clamp(std::ceil((r1 - r0) / step), 8.0, 200000.0);  // clamped as a double: no int overflow
}

// The impulse terms of V a family's range design evaluates, about: ~300 windows (the 241-point scan
// of design frequencies and its golden section), each its scan plus a golden section of ~60
// points around each of its local maxima (one per 80 scan steps, a lobe of V), times impulses.
double family_evaluations(const Shaper& unit, double rho) {
  const double n = window_points(unit, 1.0, rho);
  return 300.0 * (n + 0.75 * n + 60.0) * static_cast<double>(unit.impulses().size());
}

// Both ends of the range as modes: an ArgumentError naming freq_range (in Hz) or zeta.
void require_range_modes(double wn_lo, double wn_hi, double zeta) {
  const double hz = 0.5 / std::numbers::pi;
  for (const double wn : {wn_lo, wn_hi}) {
    const Expected<Mode> m = Mode::make(wn, zeta);
    if (!m && m.status() == Status::bad_wn)
      throw ArgumentError("freq_range", fmt::format(" ({:.6g}:{:.6g} Hz) reaches {:.6g} Hz, outside the natural "
                                                    "frequencies [{:.3g}, {:.3g}] Hz (wn in [1e-9, 1e9] rad/s)",
                                                    wn_lo * hz, wn_hi * hz, wn * hz, 1e-9 * hz, 1e9 * hz));
    if (!m) throw ArgumentError("zeta", fmt::format(" {}: {}", zeta, message(m.status())));
  }
}

// The worst V of the unit-mode shaper over the ratios [r0, r1].
std::pair<double, double> window_max(const Shaper& unit, double zeta, double r0, double r1) {
  const int n = static_cast<int>(window_points(unit, r0, r1));
  return maximize([&](double r) { return residual_vibration(unit, Mode(r, zeta)); }, r0, r1, n, 1e-12, true);
}

}  // namespace

std::span<const ShaperType> range_families(bool with_negative) noexcept {
  static constexpr auto all = [] {
    std::array<ShaperType, shaper_families().size()> t{};
    std::size_t n = 0;
    for (const ShaperFamily& f : shaper_families())  // every family with negative impulses after the rest
      if (f.type != ShaperType::none && !f.negative) t[n++] = f.type;
    for (const ShaperFamily& f : shaper_families())
      if (f.negative) t[n++] = f.type;
    return std::pair{t, n};
  }();
  static constexpr std::size_t positive = [] {
    std::size_t n = 0;
    for (const ShaperFamily& f : shaper_families()) n += f.type != ShaperType::none && !f.negative;
    return n;
  }();
  return {all.first.data(), with_negative ? all.second : positive};
}

double pendulum_wn(double length, double g) {
  if (!(std::isfinite(length) && length > 0.0))
    throw Error(fmt::format("a cable length must be a finite number > 0 m, got {}", length));
  if (!(std::isfinite(g) && g > 0.0))
    throw ArgumentError("gravity", fmt::format(" {} must be a finite number > 0 m/s^2", g));
  return std::sqrt(g / length);
}

namespace {
// A family's design on the unit mode, and whether it takes the range as its band.
struct UnitDesign {
  ShaperType type;
  ShaperDesign design;
  Shaper shaper;
  bool banded;
};

// The family's best design frequency for the range rho = wn_hi / wn_lo, and its worst V there.
RangeCandidate best_candidate(const UnitDesign& u, double wn_lo, double rho, double zeta, double vtol) {
  // The worst V over the range as a function of log(w_design / wn_lo) in [0, log rho].
  const auto worst = [&](double s) { return window_max(u.shaper, zeta, std::exp(-s), rho * std::exp(-s)).second; };
  const double s = u.banded ? 0.5 * std::log(rho)
                            : maximize([&](double x) { return -worst(x); }, 0.0, std::log(rho), 240, 1e-10).first;
  const double w = wn_lo * std::exp(s);
  const auto [r_at, v] = window_max(u.shaper, zeta, std::exp(-s), rho * std::exp(-s));
  RangeCandidate c;
  c.type = u.type;
  c.design = mode_of(w, zeta);
  c.shaper = designed_shaper(u.type, c.design, u.design);
  c.worst = v;
  c.worst_wn = r_at * w;
  c.meets = v <= vtol * (1.0 + 1e-9);
  return c;
}
}  // namespace

RangeDesign design_for_range(double wn_lo, double wn_hi, double zeta, double vtol, std::span<const ShaperType> families,
                             std::size_t max_evaluations) {
  require_range_modes(wn_lo, wn_hi, zeta);
  if (!(wn_lo < wn_hi)) throw Error(fmt::format("the range needs LO < HI, got {} and {} rad/s", wn_lo, wn_hi));
  if (!(vtol > 0.0 && vtol < 1.0)) throw Error(fmt::format("vtol must be in (0, 1), got {}", vtol));
  if (families.empty()) families = range_families();
  RangeDesign out{wn_lo, wn_hi, zeta, vtol, {}, {}, {}};
  const double rho = wn_hi / wn_lo;
  std::vector<UnitDesign> units;
  double evaluations = 0.0;  // what the searches below will take, checked before they start
  for (const ShaperType type : families) {
    const ShaperFamily* family = find_shaper_family(type);
    UnitDesign u{type, {}, {}, family != nullptr && family->band};
    u.design.vtol = vtol;
    // A family that takes a band covers the range itself: its band, in ratios of the geometric mean.
    if (u.banded) u.design.band_low = 1.0 / std::sqrt(rho), u.design.band_high = std::sqrt(rho);
    Expected<Shaper> unit = design_shaper(type, Mode(1.0, zeta), u.design);
    if (!unit) {
      out.skipped.push_back(fmt::format("{}: {}", shaper_type_name(type), message(unit.status())));
      continue;
    }
    u.shaper = *std::move(unit);
    evaluations += family_evaluations(u.shaper, rho);
    units.push_back(std::move(u));
  }
  const double hz = 0.5 / std::numbers::pi;
  require_within("freq_range", fmt::format("{:.6g}:{:.6g} Hz", wn_lo * hz, wn_hi * hz), evaluations,
                 "impulse terms of V to evaluate (the scans widen with HI/LO)", "max_evaluations", max_evaluations);
  for (const UnitDesign& u : units) out.candidates.push_back(best_candidate(u, wn_lo, rho, zeta, vtol));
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
  require_range_modes(wn_lo, wn_hi, zeta);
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
  const double tol = 1e-12;  // relative to wn
  return {maximize(r(0.0), wn_lo, wn_hi, 2000, tol).second,
          d == 0.0 ? maximize(r(0.0), wn_lo, wn_hi, 2000, tol).second : maximize(r(d), wn_lo, wn_hi, 2000, tol).second};
}

}  // namespace posicast
