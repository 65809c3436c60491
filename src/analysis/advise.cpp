#include "posicast/analysis/advise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "golden.hpp"
#include "posicast/analysis/check.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
constexpr double kMaxWidth = 1e150;    // valid::width's bound
constexpr double kBracket = 1e-13;     // golden-section bracket, relative to the scale
constexpr double kPreferNone = 1e-12;  // d_m = 0 when within this (relative to the scale) of the best
using detail::kGolden;

// The shaped step: level s_k (command units) from t_k on, s_{-1} = 0 before t_0.
struct Staircase {
  std::vector<double> t, s;
  std::vector<double> breaks;  // the distinct |s_k| > 0, ascending: where g(c) changes formula
  double sigma = 0.0, wd = 0.0;
  double scale = 0.0;  // max |s_k|
};

Staircase staircase(const Shaper& shaper, const Mode& mode, double H) {
  Staircase st;
  st.sigma = mode.sigma();
  st.wd = mode.wd();
  double sum = 0.0;
  for (const Impulse& p : shaper.impulses()) {
    sum += H * p.a;  // summed as shape() sums the shifted copies
    st.t.push_back(p.t);
    st.s.push_back(sum);
    if (st.s.back() != 0.0) st.breaks.push_back(std::abs(st.s.back()));
    st.scale = std::max(st.scale, std::abs(st.s.back()));
  }
  std::sort(st.breaks.begin(), st.breaks.end());
  st.breaks.erase(std::unique(st.breaks.begin(), st.breaks.end()), st.breaks.end());
  return st;
}

// |R| of the staircase through x -> sgn(x) max(|x| - c, 0) (c = d - d_m): level k is swallowed
// by the dead-zone when clamped(k) (a level 0 always is: the inverse maps 0 to 0), and reaches G
// as out(k) otherwise. t_f is the settle time
// (predict's): the last level change that is not identically zero.
template <class Clamped, class Out>
double magnitude(const Staircase& st, Clamped clamped, Out out) {
  const std::size_t n = st.s.size();
  std::size_t last = n;  // none
  bool prev_clamped = true;
  double prev_s = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const bool cl = clamped(k);
    if (!(cl && prev_clamped) && st.s[k] != prev_s) last = k;
    prev_clamped = cl;
    prev_s = st.s[k];
  }
  if (last == n) return 0.0;
  std::complex<double> sum{0.0, 0.0};
  double prev = 0.0;
  for (std::size_t k = 0; k <= last; ++k) {
    const double y = clamped(k) ? 0.0 : out(k);
    sum += (y - prev) * std::polar(std::exp(st.sigma * (st.t[k] - st.t[last])), st.wd * st.t[k]);
    prev = y;
  }
  return std::abs(sum);
}

// g at c = d - d_m, the swallowed levels decided at c_ref: c_ref = c is g(c) itself; c_ref inside
// a neighbouring interval gives g's one-sided limit at c from that side.
double g(const Staircase& st, double c, double c_ref) {
  return magnitude(
      st, [&](std::size_t k) { return st.s[k] == 0.0 || std::abs(st.s[k]) <= c_ref; },
      [&](std::size_t k) { return std::copysign(std::abs(st.s[k]) - c, st.s[k]); });
}

WorstCase worst(const Staircase& st, double d_m, double lo, double hi) {
  // The window in d: lo, the breakpoints d_m + |s_k| inside, hi.
  std::vector<double> pts{lo};
  for (double b : st.breaks)
    if (const double d = d_m + b; d > lo && d < hi) pts.push_back(d);
  if (hi > lo) pts.push_back(hi);
  WorstCase w{-1.0, lo};
  const auto consider = [&](double value, double d) {
    if (value > w.value) w = {value, d};
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double c = pts[i] - d_m;
    consider(g(st, c, c), pts[i]);
    if (i + 1 < pts.size()) {  // the limits from inside the interval (pts[i], pts[i+1])
      const double c_mid = 0.5 * (pts[i] + pts[i + 1]) - d_m;
      consider(g(st, c, c_mid), pts[i]);
      consider(g(st, pts[i + 1] - d_m, c_mid), pts[i + 1]);
    }
  }
  return w;
}

void require_step(double H) {
  if (!std::isfinite(H) || H == 0.0)
    throw ArgumentError("step", fmt::format(" must be a finite nonzero height, got {}", H));
}

void require_range(double H, double lo, double hi) {
  require_step(H);
  if (!(valid::width(lo) && valid::width(hi) && lo <= hi))
    throw ArgumentError("deadzone_range", fmt::format(" must be LO:HI with 0 <= LO <= HI <= 1e150, got {}:{}", lo, hi));
}
}  // namespace

double step_deadzone_vibration(const Shaper& shaper, const Mode& mode, double H, double d_m, double d) {
  require_step(H);
  require(check::width(d), "the dead-zone width d");
  require(check::width(d_m), "the inverse dead-zone width d_m");
  const Staircase st = staircase(shaper, mode, std::abs(H));
  // As the blocks compute it: inverse x + sgn(x) d_m, then dead-zone; swallowed when |x| + d_m <= d.
  return magnitude(
      st, [&](std::size_t k) { return st.s[k] == 0.0 || std::abs(st.s[k]) + d_m <= d; },
      [&](std::size_t k) { return std::copysign(std::abs(st.s[k]) + d_m - d, st.s[k]); });
}

WorstCase worst_case_over_deadzone(const Shaper& shaper, const Mode& mode, double H, double d_m, double lo, double hi) {
  require_range(H, lo, hi);
  require(check::width(d_m), "the inverse dead-zone width d_m");
  return worst(staircase(shaper, mode, std::abs(H)), d_m, lo, hi);
}

DeadzoneAdvice advise_inverse_deadzone(const Shaper& shaper, const Mode& mode, double H, double lo, double hi) {
  require_range(H, lo, hi);
  const Staircase st = staircase(shaper, mode, std::abs(H));
  const double scale = std::max(st.scale, hi);
  const auto G = [&](double d_m) { return worst(st, d_m, lo, hi).value; };

  // Events: d_m where a window end lo - d_m or hi - d_m crosses a breakpoint. Between two, the
  // worst case is a maximum of convex functions of d_m: convex.
  std::vector<double> events{0.0};
  for (double b : st.breaks)
    for (double e : {lo - b, hi - b})
      if (e > 0.0) events.push_back(e);
  std::sort(events.begin(), events.end());
  events.erase(std::unique(events.begin(), events.end()), events.end());

  double best_dm = 0.0;
  double best = G(0.0);
  const auto consider = [&](double d_m) {
    const double v = G(d_m);
    if (v < best) best = v, best_dm = d_m;
  };
  const auto golden = [&](double a, double b) {  // G convex on [a, b]
    const double tol = std::max(kBracket * scale, 4.0 * std::numeric_limits<double>::epsilon() * b);
    double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
    double f1 = G(x1), f2 = G(x2);
    for (int steps = 0; steps < 200 && b - a > tol; ++steps) {  // 0.618^200: any bracket, capped
      if (f1 <= f2) {                                           // convex: a minimizer lies in [a, x2]
        b = x2, x2 = x1, f2 = f1;
        x1 = b - kGolden * (b - a), f1 = G(x1);
      } else {
        a = x1, x1 = x2, f1 = f2;
        x2 = a + kGolden * (b - a), f2 = G(x2);
      }
    }
    consider(f1 <= f2 ? x1 : x2);
  };
  for (std::size_t i = 0; i < events.size(); ++i) {
    consider(events[i]);
    if (i + 1 < events.size()) golden(events[i], events[i + 1]);
  }
  // Beyond the last event: convex on [e, inf); bracket its minimizer by doubling.
  const double e = events.back();
  double step = std::max(hi - lo, st.scale);
  if (step > 0.0 && e < kMaxWidth) {
    double prev = G(e), end = std::min(e + step, kMaxWidth);
    for (int i = 0; i < 1100 && end < kMaxWidth; ++i) {
      const double v = G(end);
      if (!(v < prev)) break;
      prev = v;
      step *= 2.0;
      end = std::min(e + step, kMaxWidth);
    }
    golden(e, end);
    consider(end);
  }

  DeadzoneAdvice a;
  a.unmitigated = worst(st, 0.0, lo, hi);
  if (a.unmitigated.value <= best + kPreferNone * scale) best_dm = 0.0;
  a.d_m = best_dm;
  a.mitigated = worst(st, best_dm, lo, hi);
  a.mitigate = a.mitigated.value < a.unmitigated.value;
  return a;
}

DeadzoneAdvice advise_inverse_deadzone(const Mode& mode, const ShaperSpec& spec, double H, double lo, double hi) {
  require_range(H, lo, hi);
  return advise_inverse_deadzone(designed_shaper(spec, mode), mode, H, lo, hi);
}

}  // namespace posicast
