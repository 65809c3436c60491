// The worst residual over a box through the drive, and the inverse dead-zone that minimizes it
// (include/posicast/analysis/box_design.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "box_signal.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/check.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/parallel.hpp"
#include "posicast/rt/mode.hpp"

namespace posicast {

namespace {
using box::Signal;

void require_interval(const char* name, Interval v, double lo, double hi, const char* what) {
  if (!(std::isfinite(v.lo) && std::isfinite(v.hi) && v.lo >= lo && v.hi <= hi && v.lo <= v.hi))
    throw ArgumentError(name, fmt::format(" {}:{} must be {}", v.lo, v.hi, what));
}

// The command's largest |value|: H of |R|/H.
double height_of(const PiecewiseLinear& c) {
  double h = 0.0;
  for (const Knot& k : c.knots()) h = std::max(h, std::abs(k.y));
  return h;
}

void require_box(const UncertainBox& b) {
  const double hz = 0.5 / std::numbers::pi;
  if (!(b.wn.lo >= 1e-9 && b.wn.hi <= 1e9 && b.wn.lo <= b.wn.hi))
    throw ArgumentError("freq_range", fmt::format(" ({:.6g}:{:.6g} Hz) must lie in the natural frequencies [{:.3g}, "
                                                  "{:.3g}] Hz (wn in [1e-9, 1e9] rad/s) with LO <= HI",
                                                  b.wn.lo * hz, b.wn.hi * hz, 1e-9 * hz, 1e9 * hz));
  require_interval("zeta_range", b.zeta, 0.0, 0.9, "damping ratios with 0 <= LO <= HI <= 0.9");
  require_interval("deadzone_range", b.deadzone, 0.0, 1e150, "widths with 0 <= LO <= HI");
  if (b.deadzone_negative)
    require_interval("deadzone_negative_range", *b.deadzone_negative, 0.0, 1e150, "widths with 0 <= LO <= HI");
  if (height_of(b.command) == 0.0) throw ArgumentError("step", " must not be 0: the move has no height");
}

// The dead-zone widths (d, d_negative) to evaluate: a uniform grid at most `step` apart, and for a
// static drive each staircase level inside the range and just below it (where |R| can jump).
std::vector<std::pair<double, double>> widths(const UncertainBox& b, const PiecewiseLinear& into_deadzone, double step,
                                              int cap) {
  const auto axis = [&](Interval v, bool positive) {
    std::vector<double> x;
    const int n = v.known() ? 1 : std::clamp(static_cast<int>(std::ceil((v.hi - v.lo) / step)), 2, cap) + 1;
    for (int i = 0; i < n; ++i) x.push_back(n == 1 ? v.lo : v.lo + (v.hi - v.lo) * i / (n - 1));
    if (!b.drive.rate_limit && !b.drive.backlash && !v.known())
      for (const Knot& k : into_deadzone.knots()) {
        const double level = positive ? k.y : -k.y;
        for (const double d : {level, level * (1.0 - 1e-12)})
          if (d > v.lo && d < v.hi) x.push_back(d);
      }
    std::sort(x.begin(), x.end());
    x.erase(std::unique(x.begin(), x.end()), x.end());
    return x;
  };
  const std::vector<double> pos = axis(b.deadzone, true);
  std::vector<std::pair<double, double>> out;
  if (!b.deadzone_negative) {
    for (const double d : pos) out.push_back({d, d});
    return out;
  }
  for (const double dn : axis(*b.deadzone_negative, false))
    for (const double d : pos) out.push_back({d, dn});
  return out;
}

// The drive's output for one width pair: `into` (the shaped command through the inverse
// dead-zone, make_drive_chain's first block) -> dead-zone -> the fixed blocks.
PiecewiseLinear drive_output(const UncertainBox& b, const PiecewiseLinear& into, std::pair<double, double> w) {
  Drive drive = b.drive;
  drive.inverse = std::nullopt;
  drive.deadzone = w.first;
  drive.deadzone_negative = b.deadzone_negative ? std::optional<double>(w.second) : std::nullopt;
  const Expected<Chain> chain = make_drive_chain(drive);
  if (!chain) throw Error(fmt::format("the drive: {}", message(chain.status())));
  return exact_output(*chain, into);
}

// The widths' sampling: a step such that (1 + wn t_f) h_d / 2 <= certify_to when certified (t_f
// the shaped command's), at most `cap` steps per side.
struct WidthGrid {
  double span, step;
  int cap;
};
WidthGrid width_grid(const UncertainBox& b, const PiecewiseLinear& shaped, BoxSearch search, double certify_to) {
  // The output settles after the shaped command, later by the rate limiter's catch-up at most.
  double H = 0.0;
  for (const Knot& k : shaped.knots()) H = std::max(H, std::abs(k.y));
  const double catch_up = b.drive.rate_limit ? 2.0 * H / *b.drive.rate_limit : 0.0;
  const double tf0 = std::max(shaped.settle_time() + catch_up, 1e-9 / b.wn.hi);
  const double span = std::max(b.deadzone.hi - b.deadzone.lo,
                               b.deadzone_negative ? b.deadzone_negative->hi - b.deadzone_negative->lo : 0.0);
  const bool asym = b.deadzone_negative.has_value();
  const int cap = asym ? (search == BoxSearch::certified ? 120 : 8) : (search == BoxSearch::certified ? 4000 : 32);
  const double step = search == BoxSearch::certified ? 2.0 * certify_to / (1.0 + b.wn.hi * tf0)
                                                     : span / (search == BoxSearch::coarse ? 8.0 : 32.0);
  return {span, step, cap};
}

struct Sampled {
  std::pair<double, double> w;
  box::PlantWorst plant;
  double tf;
};
// The certified bound over the widths' grid (samples as widths() orders them: the positive side
// fastest), cell by cell: between width samples the output moves by at most the widths' change in
// the sup norm, so |R| at the cell's common settle time t_ref (the later of its corners') by at most
// (1 + wn t_ref) times it, from the nearest corner; and |R| at a width's own settle time exceeds
// |R| at t_ref by at most e^{sigma_max (t_ref - t_min)}, t_min the cell's earliest (the settle time
// is taken to stay within its corners' between them).
double certified_bound(const std::vector<Sampled>& s, const UncertainBox& b) {
  std::size_t n_pos = b.deadzone_negative ? 1 : s.size();
  while (n_pos < s.size() && s[n_pos].w.second == s[0].w.second) ++n_pos;
  const std::size_t n_neg = s.size() / n_pos;
  const double sigma = b.wn.hi * b.zeta.hi;
  double bound = 0.0;
  for (std::size_t j = 0; j < n_neg; ++j)
    for (std::size_t i = 0; i < n_pos; ++i) {
      const std::size_t i1 = std::min(i + 1, n_pos - 1), j1 = std::min(j + 1, n_neg - 1);
      double corner = 0.0, t_ref = 0.0, t_min = 1e300;
      for (const std::size_t k : {j * n_pos + i, j * n_pos + i1, j1 * n_pos + i, j1 * n_pos + i1}) {
        corner = std::max(corner, s[k].plant.bound);
        t_ref = std::max(t_ref, s[k].tf), t_min = std::min(t_min, s[k].tf);
      }
      const double h = std::max(s[j * n_pos + i1].w.first - s[j * n_pos + i].w.first,
                                s[j1 * n_pos + i].w.second - s[j * n_pos + i].w.second);
      bound = std::max(bound, (corner + (1.0 + b.wn.hi * t_ref) * h / 2.0) * std::exp(sigma * (t_ref - t_min)));
    }
  return bound;
}

// worst_over_box's samples for one shaper and d_m: the widths and the search at each.
struct WidthCase {
  const UncertainBox& b;
  BoxSearch search;
  double d_m, H, certify_to;
  const PiecewiseLinear& shaped;  // the box's command through the shaper
  PiecewiseLinear into;
  std::vector<std::pair<double, double>> ws;

  WidthCase(const PiecewiseLinear& shaped_, double d_m_, const UncertainBox& b_, BoxSearch search_)
      : b(b_),
        search(search_),
        d_m(d_m_),
        H((require_box(b_), height_of(b_.command))),
        certify_to(1e-3 * H),
        shaped(shaped_) {
    require(check::width(d_m), "the inverse dead-zone width d_m");
    into = d_m > 0.0 ? exact_output(Block(InverseDeadZone(d_m)), shaped) : shaped;
    const WidthGrid wg = width_grid(b, shaped, search, certify_to);
    ws = widths(b, into, wg.step > 0.0 ? wg.step : 1.0, wg.cap);
  }
  Sampled at(std::pair<double, double> w, box::Cut cut = {}, double floor = 0.0,
             double sway_floor = std::numeric_limits<double>::infinity()) const {
    const Signal s = box::signal_of(drive_output(b, into, w));
    return Sampled{w, box::worst_over_plant(s, b.wn, b.zeta, search, certify_to, cut, H, floor, sway_floor), s.tf};
  }
};

// The worst of the samples (the first of equal ones, in the order given), its place and the sway.
BoxWorst worst_of(const std::vector<Sampled>& samples, double H) {
  BoxWorst out;
  double top = -1.0;
  for (const Sampled& s : samples) {
    out.sway = std::max(out.sway, s.plant.sway);
    if (s.plant.value > top) top = s.plant.value, out.at = {s.plant.wn, s.plant.zeta, s.w.first, s.w.second};
  }
  out.value = top / H;
  return out;
}
// The samples' local maxima in the width, largest first, as if every width were refined: an
// unrefined width is refined (`refine`) when its reach could pass the second maximum, when there
// is no second and it could be a maximum (its reach passes its neighbours' values, which refining
// only raises), or when the two largest are not alone at their values (the order of ties is the
// whole list's). The two largest are then those of the samples all refined.
template <class Refine>
std::vector<std::size_t> width_maxima(std::vector<Sampled>& samples, Refine&& refine) {
  std::vector<std::size_t> peaks;
  for (bool again = true; again;) {
    peaks.clear();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double v = samples[i].plant.value;
      if ((i == 0 || v >= samples[i - 1].plant.value) && (i + 1 == samples.size() || v >= samples[i + 1].plant.value))
        peaks.push_back(i);
    }
    std::sort(peaks.begin(), peaks.end(),
              [&](auto x, auto y) { return samples[x].plant.value > samples[y].plant.value; });
    const auto value = [&](std::size_t p) { return samples[peaks[std::min(p, peaks.size() - 1)]].plant.value; };
    const double second = value(1);
    const bool alone = peaks.size() == 1;
    const bool ties = !alone && (value(0) == second || (peaks.size() > 2 && value(2) == second));
    const auto could_peak = [&](std::size_t i) {
      const double r = samples[i].plant.reach;
      return (i == 0 || r >= samples[i - 1].plant.value) &&
             (i + 1 == samples.size() || r >= samples[i + 1].plant.value);
    };
    again = false;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (samples[i].plant.reach > 0.0 && (ties || (alone ? could_peak(i) : samples[i].plant.reach >= second)))
        refine(i), again = true;
  }
  return peaks;
}
}  // namespace

BoxWorst worst_over_box(const Shaper& shaper, double d_m, const UncertainBox& b, BoxSearch search, unsigned threads) {
  return box::worst_unless(shaper, d_m, b, search, threads, {}).worst;
}

BoxWorst worst_linear_over_box(const Shaper& shaper, const UncertainBox& b, BoxSearch search) {
  UncertainBox linear;
  linear.wn = b.wn, linear.zeta = b.zeta;
  return worst_over_box(shaper, 0.0, linear, search);
}

double box_evaluation_cost(const Shaper& filter, const UncertainBox& b, BoxSearch search) {
  return box::evaluation_cost(filter, b, search);
}

namespace box {
namespace {
Bounded worst_of_shaped(const PiecewiseLinear& shaped, double d_m, const UncertainBox& b, BoxSearch search,
                        unsigned threads, Cut cut, std::size_t* first);

// A search stopped once a width's worst (|R|/H, this value) has lost to its cut.
Bounded lost_with(double value) {
  Bounded b;
  b.worst.value = value, b.lost = true;
  return b;
}
}  // namespace

Bounded worst_unless(const Shaper& shaper, double d_m, const UncertainBox& b, BoxSearch search, unsigned threads,
                     Cut cut, std::size_t* first) {
  return worst_of_shaped(shape(b.command, shaper), d_m, b, search, threads, cut, first);  // (WidthCase checks b)
}

namespace {
// worst_unless of the box's command already shaped (the d_m search shapes it once).
Bounded worst_of_shaped(const PiecewiseLinear& shaped, double d_m, const UncertainBox& b, BoxSearch search,
                        unsigned threads, Cut cut, std::size_t* first) {
  if (search == BoxSearch::certified) cut = {};  // its bound needs every width
  const WidthCase c(shaped, d_m, b, search);
  std::vector<Sampled> samples(c.ws.size());
  bool lost = false;
  double shown = 0.0;  // the sample that lost
  const auto loses = [&](const Sampled& x) {
    if (!lost && cut.loses(x.plant.value / c.H)) lost = true, shown = x.plant.value;
    return lost;
  };
  const std::size_t n = c.ws.size(), start = first ? std::min(*first, n - 1) : 0;
  const double inf = std::numeric_limits<double>::infinity();
  double sway = 0.0;
  if (cut.none() && thread_count(threads, n) > 1)
    parallel_for(n, threads, [&](std::size_t i) { samples[i] = c.at(c.ws[i]); });
  else
    // A width that cannot pass the largest value so far keeps its grid's value; a coarse worst
    // under a cut is wanted for its value alone (its place and sway are a search's, never shown),
    // the others for their sway too (without a cut: worst_over_box's, the same for any thread count).
    for (std::size_t k = 0, top = 0; k < n; ++k) {  // from `start`, then the others in order
      const std::size_t i = k == 0 ? start : (k <= start ? k - 1 : k);
      const double floor = k > 0 ? samples[top].plant.value : 0.0;
      if (loses(samples[i] = c.at(c.ws[i], cut, floor, search == BoxSearch::coarse && !cut.none() ? inf : sway))) {
        if (first) *first = i;
        return lost_with(shown / c.H);
      }
      if (k == 0 || samples[i].plant.value > samples[top].plant.value) top = i;
      sway = std::max(sway, samples[i].plant.sway);
    }
  std::optional<double> bound;
  if (search == BoxSearch::certified) bound = certified_bound(samples, b) / c.H;
  // Golden section in the width around the largest local maxima of the samples (one-sided).
  if (!b.deadzone_negative && search != BoxSearch::coarse && samples.size() > 2) {
    const std::vector<std::size_t> peaks =
        width_maxima(samples, [&](std::size_t i) { samples[i] = c.at(c.ws[i], cut); });
    for (std::size_t p = 0; p < std::min<std::size_t>(2, peaks.size()) && !lost; ++p) {
      const std::size_t i = peaks[p];
      const double lo = samples[i == 0 ? 0 : i - 1].w.first, hi = samples[std::min(i + 1, samples.size() - 1)].w.first;
      Sampled best = samples[i];
      // A point that cannot reach the one it is compared with keeps its grid's value (a loser's
      // answer, golden_max_above's; the point kept and `best` are exact).
      box::golden_max_above(
          [&](double d, double floor, bool) {
            if (lost) return 0.0;  // decided: the rest of the section is not evaluated
            Sampled s = c.at({d, d}, cut, std::max(floor, 0.0));
            if (s.plant.value > best.plant.value) best = s;
            loses(s);
            return s.plant.value;
          },
          lo, hi, 24);
      samples.push_back(best);
    }
  }
  if (lost) return lost_with(shown / c.H);
  BoxWorst out = worst_of(samples, c.H);
  if (bound) out.bound = std::max(*bound, out.value);
  if (first)
    for (std::size_t i = 0; i < n; ++i)
      if (samples[i].w.first == out.at.d && samples[i].w.second == out.at.d_negative) {
        *first = i;
        break;
      }
  return {out, false};
}

}  // namespace

double evaluation_cost(const Shaper& shaper, const UncertainBox& b, BoxSearch search) {
  const PiecewiseLinear shaped = shape(b.command, shaper);
  const WidthGrid wg = width_grid(b, shaped, search, 1e-3 * height_of(b.command));
  double widths = wg.span > 0.0 ? std::min(wg.span / wg.step, double(wg.cap)) + 1.0 : 1.0;
  if (b.deadzone_negative) widths *= widths;
  return widths * plant_cost(signal_of(shaped), b.wn, b.zeta, search, 1e-3 * height_of(b.command));
}

// The coarse worst over the box as a function of d_m, for the d_m search: worst_unless's value
// (a point that has lost its comparison stops at the width that shows it; the width that decided
// the last call is tried first, its neighbour in d_m peaking there too). The points evaluated whole
// are kept: the chosen one's worst is one of them.
class CoarseWorst {
 public:
  CoarseWorst(const Shaper& shaper, const UncertainBox& b) : b_(b), shaped_(shape(b.command, shaper)) {}
  double operator()(double d_m, Cut cut = {}) {
    const Bounded r = worst_of_shaped(shaped_, d_m, b_, BoxSearch::coarse, 1, cut, &first_);
    if (!r.lost) whole_.push_back({d_m, r.worst});
    return r.worst.value;
  }
  std::optional<BoxWorst> whole(double d_m) const {
    for (const auto& [x, w] : whole_)
      if (x == d_m) return w;
    return std::nullopt;
  }

 private:
  const UncertainBox& b_;
  PiecewiseLinear shaped_;
  std::size_t first_ = 0;
  std::vector<std::pair<double, BoxWorst>> whole_;
};

namespace {
// d_m's range, [0, top]: 1.5 times the widest dead-zone.
double inverse_top(const UncertainBox& b) {
  return 1.5 * std::max(b.deadzone.hi, b.deadzone_negative ? b.deadzone_negative->hi : 0.0);
}

// The lowest coarse worst in [lo, hi] by golden section (`steps` steps), or `start` (whose worst
// is v) where none is lower.
InverseWidth lowest_coarse_between(CoarseWorst& worst, double lo, double hi, int steps, double start, double v) {
  const auto [x, neg] = golden_max_above(
      [&](double d_m, double floor, bool ties_lose) {
        return -worst(d_m, {-floor, ties_lose});
      },
      lo, hi, steps);
  const double d_m = -neg < v ? x : start;
  return {d_m, worst.whole(d_m)};
}
}  // namespace

InverseWidth inverse_width(const Shaper& shaper, const UncertainBox& b, unsigned threads) {
  const double top = inverse_top(b);
  if (top <= 0.0) return {};
  constexpr int n = kInverseScan;
  CoarseWorst worst(shaper, b);
  // The scan's best is the first of its lowest: a width at or above the best so far loses (one
  // thread); on several each is evaluated whole, the same values for the winners.
  std::vector<double> v(n + 1);
  int best = 0;
  if (thread_count(threads, v.size()) > 1) {
    parallel_for(v.size(), threads,
                 [&](std::size_t i) { v[i] = CoarseWorst(shaper, b)(top * static_cast<double>(i) / n); });
    for (int i = 0; i <= n; ++i)
      if (v[i] < v[best]) best = i;
  } else {
    // The width nearest the dead-zone's middle first (where the best usually is), then the rest.
    best = std::clamp(static_cast<int>(std::lround(n * b.deadzone.mid() / top)), 0, n);
    v[best] = worst(top * best / n);
    for (int i = 0; i <= n; ++i) {
      if (i == best) continue;
      v[i] = worst(top * i / n, {v[best], i > best});
      if (v[i] < v[best] || (v[i] == v[best] && i < best)) best = i;
    }
  }
  return lowest_coarse_between(worst, top * std::max(0, best - 1) / n, top * std::min(n, best + 1) / n, kInverseSteps,
                               top * best / n, v[best]);
}

InverseChoice with_inverse(const Shaper& shaper, const UncertainBox& b, const InverseWidth& w, BoxSearch search,
                           unsigned threads, Cut cut) {
  if (search == BoxSearch::coarse && w.coarse) return {w.d_m, {*w.coarse, false}};
  return {w.d_m, worst_unless(shaper, w.d_m, b, search, threads, cut)};
}

InverseChoice choose_inverse(const Shaper& shaper, const UncertainBox& b, BoxSearch search, unsigned threads, Cut cut) {
  return with_inverse(shaper, b, inverse_width(shaper, b, threads), search, threads, cut);
}
}  // namespace box

BoxAdvice advise_over_box(const Shaper& shaper, const UncertainBox& b, unsigned threads) {
  BoxAdvice out;
  out.unmitigated = worst_over_box(shaper, 0.0, b, BoxSearch::certified, threads);
  const box::InverseChoice c = box::choose_inverse(shaper, b, BoxSearch::certified, threads);
  out.mitigate = c.d_m > 0.0 && c.worst.worst.value < out.unmitigated.value;
  out.d_m = out.mitigate ? c.d_m : 0.0;
  out.mitigated = out.mitigate ? c.worst.worst : out.unmitigated;
  return out;
}

}  // namespace posicast
