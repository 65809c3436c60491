// SI shapers (rt/shaper_families.hpp; docs/theory.md, "SI: specified insensitivity").
//
// The shortest shaper with positive amplitudes whose V(w) <= vtol on a band of frequency ratios:
//  1. coarse grid LP: for a trial duration T, the smallest achievable max V on the band, with the
//     impulses restricted to a grid of times in [0, T] (10 per half period of the band's highest
//     frequency), V sampled on a grid of frequencies and |z| replaced by the max of K projections
//     Re(z e^{-i theta_k}) (src/rt/simplex.hpp); a bracketing root search on T (5e-3) for the
//     shortest T whose LP value is <= vtol. Its support (the nonzero grid times) is where the
//     optimum's impulses are, to within a grid step.
//  2. refined LP (step 4 below, the design): the coarse grid plus, around each support time,
//     8 columns per grid step over +-1 step (the grid error, O(step^2), drops 64-fold), and the
//     constraints |z_T(r)| <= v exchanged on the continuous band (a tangent cut at every local
//     maximum of |z_T|, refined by golden section, until none exceeds v by 1e-7); the shortest T
//     whose train has max V <= vtol by secant bracketing and Illinois to 1e-7, the windows
//     recentred if the optimum leaves them. Measured within 1.3e-5 of scipy's LP on 200 times
//     per period (tests/rt/test_shaper_si.cpp, ReachesTheLpOptimum). The first LP's cuts: tangents
//     at the coarse train's maxima of V; a round that leaves the LP's value as it was rebuilds its
//     tableau (docs/theory.md, "Wide bands").
//  3. only if the refined LP fails (not seen): the KKT polish (Levenberg-Marquardt on
//     "min t_n s.t. V(r_j) = vtol", an active-set loop), then the certified coarse grid LP.
// The result is accepted only if V <= vtol (1 + 1e-9) on a fine grid of the band and at the
// refined local maxima. Time is normalized: s = wn t, ratio r = w/wn, so z(r) = e^{-zeta r S}
// sum a_i e^{r (zeta + i q) s_i} with q = sqrt(1 - zeta^2) and S the last impulse time.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <optional>
#include <vector>

#include "newton.hpp"
#include "posicast/rt/shaper_families.hpp"
#include "simplex.hpp"

namespace posicast {

namespace {

using cplx = std::complex<double>;
using std::numbers::pi;

// a b, written out: std::complex's product checks for a NaN after each one.
cplx mul(const cplx& a, const cplx& b) noexcept {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

// The design problem in normalized units.
struct Band {
  double zeta, q, vtol, lo, hi;
};

// Impulses in normalized time, sorted, the first at s = 0; amplitudes sum to 1.
struct Train {
  std::vector<double> s, a;
  double duration() const noexcept { return s.back(); }
};

// Limits (no_solution past them; docs/theory.md, "SI"): the duration in half periods of the band's highest
// damped frequency, 40 or 4 half periods of its lowest if that is longer (a band of ratio hi/lo needs about
// 2.3 of the lowest at vtol 0.05 once hi/lo passes ~10: 40 of the highest refused every band past 17:1),
// and the number of impulses.
constexpr double max_half_periods = 40.0;
constexpr double max_low_half_periods = 4.0;
constexpr std::size_t max_impulses = 64;
double limit_half_periods(const Band& b) noexcept {
  return std::max(max_half_periods, max_low_half_periods * b.hi / b.lo);
}
double duration_limit(const Band& b) noexcept { return limit_half_periods(b) * pi / (b.q * b.hi); }

// ----- V and its derivatives -------------------------------------------------------------

cplx residual(const Band& b, const Train& x, double r) noexcept {
  const cplx mu{r * b.zeta, r * b.q};
  const double last = x.duration();
  cplx sum{0.0, 0.0};
  for (std::size_t i = 0; i < x.s.size(); ++i) sum += x.a[i] * std::exp(mu * x.s[i] - b.zeta * r * last);
  return sum;
}

// The maximum of V over the band: a grid of `points`, each local maximum refined by a
// safeguarded Newton iteration. Returns the max and (optionally) the refined local maxima.
struct Peak {
  double r, v;
  cplx z;  // z at r (interior maxima): the direction of a tangent cut there
};
// The local maximum of P = |z|^2 in [l, h] from r (a grid maximum): Newton on P' = 2 Re(conj(z) z'),
// z' = sum a_i c_i e^{r c_i}, z'' likewise with c_i^2, c_i = -zeta (S - s_i) + i q s_i; a step that
// leaves the bracket, or where P is not concave, bisects it (P' > 0 moves l up). Golden section to
// 1e-9 took ~40 evaluations of z; this ~3 of z, z' and z'': it ends on a Newton step below 1e-6
// (relative), whose error is ~|P'''/P''| 1e-12 (V off by ~|V''| 1e-24). z at the maximum: from the
// last z, z', z'' by Taylor when the step d has S |d| <= 1e-5 (|c_i| <= S, so the remainder is at
// most (S |d|)^3 / 6 = 1.7e-16, rounding's size), else anew.
struct RefinedPeak {
  double r;
  cplx z;
};
RefinedPeak refine_peak(const Band& b, const Train& x, double l, double h, double r) noexcept {
  const double last = x.duration();
  for (int it = 0; it < 60; ++it) {
    cplx z{0.0, 0.0}, dz{0.0, 0.0}, d2z{0.0, 0.0};
    for (std::size_t i = 0; i < x.s.size(); ++i) {
      const cplx c{-b.zeta * (last - x.s[i]), b.q * x.s[i]};
      const cplx e = x.a[i] * std::exp(r * c);
      z += e;
      dz += mul(c, e);
      d2z += mul(mul(c, c), e);
    }
    const double p1 = std::real(std::conj(z) * dz), p2 = std::norm(dz) + std::real(std::conj(z) * d2z);
    if (p1 == 0.0) return {r, z};
    (p1 > 0.0 ? l : h) = r;
    double next = r - p1 / p2;
    const bool newton = p2 < 0.0 && next > l && next < h;
    if (!newton) next = 0.5 * (l + h);
    const double scale = 1.0 + std::abs(r);
    const bool done = (newton && std::abs(next - r) <= 1e-6 * scale) || h - l <= 1e-12 * scale;
    const double d = next - r;
    r = next;
    if (done && newton && last * std::abs(d) <= 1e-5) return {r, z + d * dz + (0.5 * d * d) * d2z};
    if (done) break;
  }
  return {r, residual(b, x, r)};
}
// V on `points` ratios from lo to hi, each term by recurrence (e^{(lo + k h) c} = e^{lo c} (e^{h c})^k),
// restarted from a direct exp every 64 ratios: relative error ~ 64 eps of the terms, far below
// the verification's 1e-9 of vtol >= 1e-10; the ends (z_lo, z_hi) and the maxima are evaluated anew.
void grid_vib(const Band& b, const Train& x, std::size_t points, std::vector<double>& v, cplx& z_lo, cplx& z_hi) {
  const double h = (b.hi - b.lo) / static_cast<double>(points - 1);
  const double last = x.duration();
  const std::size_t n = x.s.size();
  std::vector<cplx> c(n), w(n), step(n);
  for (std::size_t i = 0; i < n; ++i) {
    c[i] = cplx{-b.zeta * (last - x.s[i]), b.q * x.s[i]};
    step[i] = std::exp(h * c[i]);
  }
  v.resize(points);
  for (std::size_t k = 0; k < points; ++k) {
    if (k % 64 == 0)
      for (std::size_t i = 0; i < n; ++i) w[i] = x.a[i] * std::exp((b.lo + h * static_cast<double>(k)) * c[i]);
    double re = 0.0, im = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      re += w[i].real();
      im += w[i].imag();
      w[i] = mul(w[i], step[i]);
    }
    // (not sqrt(re^2 + im^2): 5 % faster, but it moved durations by up to 9e-8, the search amplifying rounding)
    v[k] = std::abs(cplx{re, im});
  }
  z_lo = residual(b, x, b.lo);
  z_hi = residual(b, x, b.hi);
  v.front() = std::abs(z_lo);
  v.back() = std::abs(z_hi);
}
std::vector<Peak> peaks(const Band& b, const Train& x, std::size_t points) {
  std::vector<double> v;
  cplx z_lo, z_hi;
  grid_vib(b, x, points, v, z_lo, z_hi);
  const double h = (b.hi - b.lo) / static_cast<double>(points - 1);
  std::vector<Peak> out;
  if (v[0] >= v[1]) out.push_back({b.lo, v[0], z_lo});
  for (std::size_t k = 1; k + 1 < points; ++k) {
    if (v[k] >= v[k - 1] && v[k] > v[k + 1]) {
      // From the vertex of the parabola through the three ratios (within h / 2 of the middle one,
      // and near enough the maximum that the first Newton step is mostly below 1e-6).
      const double curve = v[k - 1] - 2.0 * v[k] + v[k + 1];
      const double shift = curve < 0.0 ? 0.5 * (v[k - 1] - v[k + 1]) / curve : 0.0;
      const RefinedPeak p =
          refine_peak(b, x, b.lo + h * static_cast<double>(k - 1), b.lo + h * static_cast<double>(k + 1),
                      b.lo + h * (static_cast<double>(k) + shift));
      out.push_back({p.r, std::max(v[k], std::abs(p.z)), p.z});
    }
  }
  if (v[points - 1] > v[points - 2]) out.push_back({b.hi, v[points - 1], z_hi});
  return out;
}
double max_vib(const std::vector<Peak>& p) noexcept {
  double m = 0.0;
  for (const auto& q : p) m = std::max(m, q.v);
  return m;
}

// ----- step 1: the grid LP ----------------------------------------------------------------

struct GridSolution {
  bool ok = false;
  double v = 1.0;               // the LP's max over the K projections and the frequency grid; certified: a
                                // bound of max V over the whole band
  Train train;                  // the nonzero grid impulses
  double T = 0.0;               // the LP's duration
  std::vector<double> support;  // the uncertified LP's nonzero grid times, as fractions of T
};

// The certified LP's margin (a fraction of vtol) for the sampling of the band, and the grid.
constexpr double cert_frequency_margin = 0.004;
constexpr std::size_t cert_max_frequencies = 40000;
constexpr double cert_time_fineness = 1.0;  // 10 grid times per half period

// A constraint of the LP: Re(z_T(r) e^{-i theta}) <= v.
struct Cut {
  double r, theta;
};

// The grid LP at duration T: amplitudes a_j >= 0, sum 1, at M grid times s_j in [0, T],
// minimizing v subject to cuts Re(z_T(r) e^{-i theta}) <= v, where z_T(r) = sum a_j e^{r c_j},
// c_j = -zeta (T - s_j) + i q s_j (z with the last impulse taken at T). min v is the matrix game
// max sum x s.t. (C + 2) x <= 1, x >= 0 (entries of C are in [-1, 1]); v = 1/sum x - 2. The LP
// is solved by exchange: on a working set of cuts, to which the most violated cut at each local
// maximum over a grid of F ratios is added until none is violated (ExchangeLp). Two kinds:
//  - not certified (uncertified_lp): the cuts are the F ratios (8 per oscillation of V plus 16)
//    times K = 12 directions theta_l = 2 pi l / K; the result is that LP's optimum, v its value,
//    neighbouring grid impulses merged at their centroid.
//  - certified (certified_lp): the cuts are tangents, theta = arg z_T(r), at ratios of a fine
//    grid of spacing h, and the train (the grid impulses as they are, normalized after dropping
//    those below 1e-12) is returned as soon as a bound of V over the whole band is <= vtol; v is
//    that bound: max_k V(r_k) + q^2 S^2 h^2 / 8, S its duration. (Between two ratios h apart z is
//    within |z''| h^2 / 8 of the chord, whose points are convex combinations of the ends, and
//    |z''| <= sum a_i |c_i|^2 <= q^2 S^2 since |c_i|^2 is convex in s_i and q >= zeta.) The LP
//    is infeasible (v > vtol returned) once the working set's value exceeds vtol - q^2 T^2 h^2 / 8.
constexpr std::size_t lp_directions = 12;  // K
constexpr int lp_rounds = 60;              // of the exchange

// The rows' feasibility margin (detail::GrowingLp): 1e-10 (above rounding: 1e-12 let the phases
// trade an infeasibility without end on the refined LP) but at most 1e-4 vtol (a row violated by
// e is a V off by ~2e; rows are ~2, so 1e-14 is the floor).
double lp_feasible_eps(double vtol) noexcept { return std::clamp(1e-3 * vtol, 1e-14, 1e-10); }

double lp_direction(std::size_t l) noexcept {
  return 2.0 * pi * static_cast<double>(l) / static_cast<double>(lp_directions);
}

// The oscillations of V over the band at duration T, and the uncertified LP's ratios F (8 per
// oscillation plus 16, 24 to 240).
double lp_humps(const Band& b, double T) noexcept { return T * b.q * (b.hi - b.lo) / pi; }
std::size_t lp_ratios(const Band& b, double T) noexcept {
  return static_cast<std::size_t>(std::clamp(std::ceil(8.0 * lp_humps(b, T)) + 16.0, 24.0, 240.0));
}
// The certified LP's ratios: spacing h at most sqrt(8 margin vtol) / (q T), so that the chord
// term costs at most the margin, from lp_ratios() up to cert_max_frequencies.
std::size_t certified_ratios(const Band& b, double T) noexcept {
  const std::size_t F0 = lp_ratios(b, T);
  const double hmax = std::sqrt(8.0 * cert_frequency_margin * b.vtol) / (b.q * T);
  // Clamped as a double: a tiny vtol makes the count overflow size_t (UB found by fuzz_design);
  // !(x >= lo) also sends a NaN to the lower end.
  const double wanted = std::ceil((b.hi - b.lo) / hmax) + 1.0;
  return !(wanted >= static_cast<double>(F0))
             ? F0
             : static_cast<std::size_t>(std::min(wanted, static_cast<double>(cert_max_frequencies)));
}

// Grid times T k_j / L: integers k_j increasing in [0, L] (the refined LP's columns are the coarse
// grid's and windows of refine_subdivision sub-steps: a lattice of 1/refine_subdivision coarse step).
struct Lattice {
  std::vector<std::size_t> k;
  std::size_t L = 1;
};

// What both kinds of grid LP share: M grid times on [0, T] (10 fine per half period of the
// highest frequency, 48 to 10 fine limit_half_periods()), F ratios on the band, the working set of
// cuts (first 2 ratios per oscillation of V plus 8 times every third of the K directions) and its
// LP, and after each solve the LP's nonzero impulses and z_T at every ratio from them.
class ExchangeLp {
 public:
  // On the uniform grid of grid_times() times.
  ExchangeLp(const Band& b, double T, double fine, std::size_t F)
      : ExchangeLp(b, T, uniform_lattice(grid_times(b, T, fine)), F, {}) {}
  // On the given lattice's times, the working set starting from `cuts`, or the default one if there
  // are none.
  ExchangeLp(const Band& b, double T, const Lattice& cols, std::size_t F, const std::vector<Cut>& cuts)
      : b_(b),
        T_(T),
        t_(lattice_times(cols, T)),
        M_(t_.size()),
        F_(F),
        h_((b.hi - b.lo) / static_cast<double>(F - 1)),
        cuts_(cuts),
        row_(M_),
        decay_(M_),
        z_(F),
        lp_(std::vector<double>(M_, 1.0), lp_feasible_eps(b.vtol)) {
    if (!cuts_.empty()) return;
    const auto F1 = static_cast<std::size_t>(std::clamp(std::ceil(2.0 * lp_humps(b, T)) + 8.0, 8.0, 80.0));
    for (std::size_t k = 0; k < F1; ++k) {
      const double r = b.lo + (b.hi - b.lo) * static_cast<double>(k) / static_cast<double>(F1 - 1);
      for (std::size_t l = 0; l < lp_directions; l += 3) cuts_.push_back({r, lp_direction(l)});
    }
  }

  double grid_time(std::size_t j) const noexcept { return t_[j]; }
  std::size_t columns() const noexcept { return M_; }
  const std::vector<std::size_t>& nonzero() const noexcept { return nz_; }  // after transform()
  const std::vector<Cut>& cuts() const noexcept { return cuts_; }
  void add_cut(const Cut& c) { cuts_.push_back(c); }
  double ratio(std::size_t k) const noexcept {
    return b_.lo + (b_.hi - b_.lo) * static_cast<double>(k) / static_cast<double>(F_ - 1);
  }
  std::size_t ratios() const noexcept { return F_; }
  double spacing() const noexcept { return h_; }
  const cplx& z(std::size_t k) const noexcept { return z_[k]; }
  double first() const noexcept { return grid_time(nz_.front()); }  // of the nonzero impulses
  double last() const noexcept { return grid_time(nz_.back()); }

  // Makes the cuts added since the last solve rows of the LP and solves it: false if it fails
  // (or cycles) or its value is not > 0; else working_value() is the working set's v.
  bool solve(bool capped = false) {
    lp_.reserve_rows(cuts_.size() + cuts_.size() / 2 + 16);  // (later rounds add a few cuts each)
    for (; in_lp_ < cuts_.size(); ++in_lp_) {
      fill_row(cuts_[in_lp_]);
      lp_.add_row(row_.data(), 1.0);
    }
    // capped: 20 pivots per row and column of the tableau, far above what a solve takes unless it cycles.
    if (!lp_.solve(capped ? 20 * (lp_.rows() + M_) : 20000) || !(lp_.value() > 0.0)) return false;
    x_ = &lp_.x();
    return true;
  }
  double working_value() const noexcept { return 1.0 / lp_.value() - 2.0; }

  // The impulses above 1e-12 of the LP's sum: false if there are none.
  bool select() {
    const std::vector<double>& x = *x_;
    nz_.clear();
    kept_ = 0.0;
    for (std::size_t j = 0; j < M_; ++j) {
      if (x[j] > 1e-12 * lp_.value()) {
        nz_.push_back(j);
        kept_ += x[j];
      }
    }
    return !nz_.empty();
  }
  // select(), and z_T at every ratio from them (normalized by their sum), by recurrence.
  bool transform() {
    if (!select()) return false;
    const std::vector<double>& x = *x_;
    w_.resize(nz_.size());
    step_.resize(nz_.size());
    for (std::size_t i = 0; i < nz_.size(); ++i) {
      const double s = grid_time(nz_[i]);
      const cplx cj{-b_.zeta * (T_ - s), b_.q * s};
      w_[i] = std::exp(b_.lo * cj);
      step_[i] = std::exp(h_ * cj);
    }
    for (std::size_t k = 0; k < F_; ++k) {
      cplx sum{0.0, 0.0};
      for (std::size_t i = 0; i < nz_.size(); ++i) {
        sum += x[nz_[i]] * w_[i];
        w_[i] = mul(w_[i], step_[i]);
      }
      z_[k] = sum / kept_;
    }
    return true;
  }

  // The nonzero impulses as they are (the certified train), from s = 0.
  Train kept_train() const {
    Train t;
    for (std::size_t j : nz_) {
      t.s.push_back(grid_time(j) - first());
      t.a.push_back((*x_)[j] / kept_);
    }
    return t;
  }
  // Each run of neighbouring grid impulses merged into one at their centroid (the uncertified train).
  Train merged_train() const {
    const std::vector<double>& x = *x_;
    Train t;
    std::size_t i = 0;
    while (i < nz_.size()) {
      double sa = 0.0, st = 0.0;
      std::size_t j = nz_[i];
      for (; i < nz_.size() && nz_[i] == j; ++i, ++j) {
        sa += x[j];
        st += x[j] * grid_time(j);
      }
      t.s.push_back(st / sa - first());
      t.a.push_back(sa / kept_);
    }
    t.s.front() = 0.0;
    return t;
  }

  // A cut at each local maximum of val (the value of each ratio) above v + tol, in the direction
  // theta(k): how many.
  template <class Theta>
  std::size_t add_cuts(const std::vector<double>& val, double v, double tol, Theta theta) {
    std::size_t added = 0;
    for (std::size_t k = 0; k < F_; ++k) {
      if (!(val[k] > v + tol)) continue;
      if ((k > 0 && val[k - 1] > val[k]) || (k + 1 < F_ && val[k + 1] >= val[k])) continue;
      cuts_.push_back({ratio(k), theta(k)});
      ++added;
    }
    return added;
  }

  // M: 10 fine per half period of the band's highest frequency, 48 to 10 fine limit_half_periods().
  static std::size_t grid_times(const Band& b, double T, double fine) noexcept {
    const double span = T * b.q * b.hi / pi;  // half periods of the highest frequency
    return static_cast<std::size_t>(
               std::clamp(std::ceil(10.0 * fine * span), 48.0, 10.0 * fine * limit_half_periods(b))) +
           1;
  }

 private:
  static Lattice uniform_lattice(std::size_t M) {
    Lattice c{std::vector<std::size_t>(M), M - 1};
    for (std::size_t j = 0; j < M; ++j) c.k[j] = j;
    return c;
  }
  static std::vector<double> lattice_times(const Lattice& c, double T) {
    std::vector<double> t(c.k.size());
    for (std::size_t j = 0; j < t.size(); ++j) t[j] = T * static_cast<double>(c.k[j]) / static_cast<double>(c.L);
    return t;
  }
  // The cut's row: 2 + e^{zeta r (s_j - T)} cos(r q s_j - theta), its decay kept for the next cut at
  // the same ratio (the starting cuts come 4 to a ratio). (Phasor recurrences along the columns
  // instead of the exp and the cos took a further 27 % off a design, but their rounding, 1e-14 of a
  // row, moved durations by up to 9e-8 through the search's choices: branch sispeed-recurrence.)
  void fill_row(const Cut& cut) {
    if (!(cut.r == decay_r_)) {
      for (std::size_t j = 0; j < M_; ++j) decay_[j] = std::exp(b_.zeta * cut.r * (t_[j] - T_));
      decay_r_ = cut.r;
    }
    for (std::size_t j = 0; j < M_; ++j) row_[j] = 2.0 + decay_[j] * std::cos(cut.r * b_.q * t_[j] - cut.theta);
  }

  const Band& b_;
  double T_;
  std::vector<double> t_;
  std::size_t M_, F_;
  double h_;
  std::vector<Cut> cuts_;
  std::vector<double> row_, decay_;
  double decay_r_ = -1.0;  // the ratio decay_ is for
  std::vector<cplx> z_, w_, step_;
  std::vector<std::size_t> nz_;
  double kept_ = 0.0;  // the sum of the nonzero impulses
  detail::GrowingLp lp_;
  std::size_t in_lp_ = 0;  // cuts already rows of lp_
  const std::vector<double>* x_ = nullptr;
};

// The value at each ratio and their max (from 0).
template <class Value>
double values(std::vector<double>& val, std::size_t F, Value value) {
  double vmax = 0.0;
  for (std::size_t k = 0; k < F; ++k) vmax = std::max(vmax, val[k] = value(k));
  return vmax;
}

GridSolution uncertified_lp(const Band& b, double T) {
  ExchangeLp lp(b, T, 1.0, lp_ratios(b, T));
  std::vector<double> val(lp.ratios());
  // The K-gon's value of z, and the direction that attains it; the directions' unit vectors once
  // (each projection took a sincos: a seventh of a narrow band's design).
  std::array<cplx, lp_directions> unit;
  for (std::size_t l = 0; l < lp_directions; ++l) unit[l] = std::polar(1.0, -lp_direction(l));
  const auto projection = [&](const cplx& z, std::size_t l) { return std::real(z * unit[l]); };
  const auto best_direction = [&](std::size_t k) {
    std::size_t best = 0;
    for (std::size_t l = 1; l < lp_directions; ++l)
      if (projection(lp.z(k), l) > projection(lp.z(k), best)) best = l;
    return lp_direction(best);
  };
  for (int round = 0;; ++round) {
    if (!lp.solve()) return {};
    const double vw = lp.working_value();
    if (!lp.transform()) return {};
    const double vmax = values(val, lp.ratios(), [&](std::size_t k) {
      double m = -1.0;
      for (std::size_t l = 0; l < lp_directions; ++l) m = std::max(m, projection(lp.z(k), l));
      return m;
    });
    // Converged to 1e-9 (or given up after lp_rounds: the starting point of the polish is all it is).
    if (vmax <= vw + 1e-9 || round == lp_rounds - 1) {
      GridSolution out{true, vw, lp.merged_train(), T, {}};
      for (std::size_t j : lp.nonzero()) out.support.push_back(lp.grid_time(j) / T);
      return out;
    }
    if (lp.add_cuts(val, vw, 1e-9, best_direction) == 0)  // (cannot happen)
      return {true, std::max(vmax, b.vtol * (1.0 + 1e-9)), {}, T, {}};
  }
}

GridSolution certified_lp(const Band& b, double T) {
  ExchangeLp lp(b, T, cert_time_fineness, certified_ratios(b, T));
  const double h = lp.spacing();
  const double chord_T = b.q * b.q * T * T * h * h / 8.0;
  std::vector<double> val(lp.ratios());
  for (int round = 0; round < lp_rounds; ++round) {
    if (!lp.solve()) return {};
    const double vw = lp.working_value();
    if (vw > b.vtol - chord_T) return {true, vw + chord_T, {}, T, {}};  // infeasible at T
    if (!lp.transform()) return {};
    // V(r_k), the first and last impulse times, and the bound of V between the ratios.
    const double last = lp.last(), first = lp.first();
    const double vmax = values(val, lp.ratios(), [&](std::size_t k) {
      return std::abs(lp.z(k)) * std::exp(b.zeta * lp.ratio(k) * (T - last));
    });
    const double chord = b.q * b.q * (last - first) * (last - first) * h * h / 8.0;
    if (vmax + chord <= b.vtol) return {true, vmax + chord, lp.kept_train(), T, {}};
    const auto tangent = [&](std::size_t k) { return std::arg(lp.z(k)); };
    if (lp.add_cuts(val, vw, 1e-9 * b.vtol, tangent) == 0)  // the margin is what fails
      return {true, std::max(vmax + chord, b.vtol * (1.0 + 1e-9)), {}, T, {}};
  }
  return {true, b.vtol * (1.0 + 1e-9), {}, T, {}};  // not decided: treated as infeasible
}

GridSolution grid_lp(const Band& b, double T, bool certified = false) {
  return certified ? certified_lp(b, T) : uncertified_lp(b, T);
}

// Illinois (regula falsi that halves the stale end's value) for the shortest T whose value
// lp(T).v is <= target, on the bracket [Ti, Tf] (fi > 0 >= ff, `feasible` = lp(Tf)), to `rel`
// relative. Solution: a type with ok and v; one that is not ok ends the search.
template <class Solution, class Lp>
Solution illinois(Lp&& lp, double target, double rel, double Ti, double fi, double Tf, double ff, Solution feasible) {
  int side = 0;
  for (int it = 0; it < 60 && Tf - Ti > rel * Tf; ++it) {
    double T = Tf - ff * (Tf - Ti) / (ff - fi);
    if (!(T > Ti && T < Tf)) T = 0.5 * (Ti + Tf);
    T = std::clamp(T, Ti + 0.02 * (Tf - Ti), Tf - 0.02 * (Tf - Ti));
    Solution g = lp(T);
    if (!g.ok) return g;
    const double f = g.v - target;
    if (f <= 0.0) {
      Tf = T;
      ff = f;
      feasible = std::move(g);
      if (side == 1) fi *= 0.5;
      side = 1;
    } else {
      Ti = T;
      fi = f;
      if (side == -1) ff *= 0.5;
      side = -1;
    }
  }
  return feasible;
}
GridSolution illinois(const Band& b, double target, bool certified, double rel, double Ti, double fi, double Tf,
                      double ff, GridSolution feasible) {
  return illinois([&](double T) { return grid_lp(b, T, certified); }, target, rel, Ti, fi, Tf, ff, std::move(feasible));
}

// The shortest T (to 5e-3 relative) whose grid LP reaches `target`; its solution. ok = false
// past the duration limit.
GridSolution shortest_grid(const Band& b, double target) {
  const double unit = pi / (b.q * b.hi);  // one half period of the highest frequency
  double Tf = unit;
  GridSolution feasible = grid_lp(b, Tf);
  double Ti = 0.0, fi = 1.0 - target;  // V -> 1 as T -> 0
  if (!feasible.ok) return feasible;
  const double limit = duration_limit(b);
  while (feasible.v > target) {  // grow until feasible, the last step to the limit itself
    Ti = Tf;
    fi = feasible.v - target;
    if (Tf >= limit) return {};
    Tf = std::min(1.5 * Tf, limit);
    feasible = grid_lp(b, Tf);
    if (!feasible.ok) return feasible;
  }
  const double ff = feasible.v - target;
  return illinois(b, target, false, 5e-3, Ti, fi, Tf, ff, std::move(feasible));
}

// The fallback: the shortest T (to 1e-3 relative) whose certified grid LP (bound of V on the
// whole band) is <= vtol, from the uncertified optimum T0 upwards.
GridSolution shortest_certified(const Band& b, double T0) {
  const double limit = duration_limit(b);
  double Ti = 0.0, fi = 1.0 - b.vtol;
  double Tf = T0, step = 0.01;
  GridSolution feasible = grid_lp(b, Tf, true);
  if (!feasible.ok) return feasible;
  while (feasible.v > b.vtol) {
    Ti = Tf;
    fi = feasible.v - b.vtol;
    if (Tf >= limit) return {};
    Tf = std::min(Tf * (1.0 + step), limit);
    step *= 2.0;
    feasible = grid_lp(b, Tf, true);
    if (!feasible.ok) return feasible;
  }
  if (Ti == 0.0) return feasible;  // certified at T0 already
  const double ff = feasible.v - b.vtol;
  return illinois(b, b.vtol, true, 1e-3, Ti, fi, Tf, ff, std::move(feasible));
}

// ----- step 3: the KKT polish -------------------------------------------------------------

// A point where V touches vtol: an edge of the band (r fixed) or an interior hump (r unknown,
// V' = 0 there); lambda is its multiplier.
struct Touch {
  double r;
  bool edge;
  double lambda = 0.0;
};

// P = V^2 / vtol^2 at r, its r-derivative, and its gradient in x = (s_1..s_n, a_1..a_n) with
// a_0 = 1 - sum a_i.
struct Sensitivity {
  double p, pr;
  std::vector<double> grad;
};
Sensitivity sensitivity(const Band& b, const Train& x, double r) {
  const std::size_t n = x.s.size() - 1;
  const cplx lam{b.zeta, b.q};
  const cplx mu = r * lam;
  const double last = x.duration();
  const double E = std::exp(-2.0 * b.zeta * r * last) / (b.vtol * b.vtol);
  std::vector<cplx> e(n + 1);
  cplx u{0.0, 0.0}, ur{0.0, 0.0};
  for (std::size_t i = 0; i <= n; ++i) {
    e[i] = std::exp(mu * x.s[i]);
    u += x.a[i] * e[i];
    ur += x.a[i] * lam * x.s[i] * e[i];
  }
  const double uu = std::norm(u);
  Sensitivity out{E * uu, E * (2.0 * std::real(std::conj(u) * ur) - 2.0 * b.zeta * last * uu),
                  std::vector<double>(2 * n)};
  for (std::size_t i = 1; i <= n; ++i) {
    out.grad[i - 1] = 2.0 * E * std::real(std::conj(u) * x.a[i] * mu * e[i]);
    out.grad[n + i - 1] = 2.0 * E * std::real(std::conj(u) * (e[i] - e[0]));
  }
  out.grad[n - 1] -= 2.0 * b.zeta * r * out.p;  // the e^{-zeta r S} factor
  return out;
}

// The unknowns of the KKT system, packed: s_1..s_n, a_1..a_n, r of each interior touch, lambdas.
struct Kkt {
  const Band& b;
  std::size_t n;  // impulses - 1
  std::vector<Touch> touches;

  std::size_t size() const noexcept {
    std::size_t h = 0;
    for (const auto& t : touches) h += t.edge ? 0 : 1;
    return 2 * n + h + touches.size();
  }
  std::vector<double> pack(const Train& x) const {
    std::vector<double> z(x.s.begin() + 1, x.s.end());
    z.insert(z.end(), x.a.begin() + 1, x.a.end());
    for (const auto& t : touches)
      if (!t.edge) z.push_back(t.r);
    for (const auto& t : touches) z.push_back(t.lambda);
    return z;
  }
  void unpack(const std::vector<double>& z, Train& x, std::vector<Touch>& ts) const {
    x.s.assign(1, 0.0);
    x.a.assign(1, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      x.s.push_back(z[i]);
      x.a.push_back(z[n + i]);
      x.a[0] -= z[n + i];
    }
    ts = touches;
    std::size_t k = 2 * n;
    for (auto& t : ts)
      if (!t.edge) t.r = z[k++];
    for (auto& t : ts) t.lambda = z[k++];
  }
  // Residual: P_j - 1, P_r at the humps, and e_{s_n} + sum lambda_j grad P_j.
  std::vector<double> residual(const std::vector<double>& z) const {
    Train x;
    std::vector<Touch> ts;
    unpack(z, x, ts);
    std::vector<double> f;
    f.reserve(size());
    std::vector<double> stat(2 * n, 0.0);
    stat[n - 1] = 1.0;
    std::vector<double> humps;
    for (const auto& t : ts) {
      const Sensitivity sv = sensitivity(b, x, t.r);
      f.push_back(sv.p - 1.0);
      if (!t.edge) humps.push_back(sv.pr);
      for (std::size_t k = 0; k < 2 * n; ++k) stat[k] += t.lambda * sv.grad[k];
    }
    f.insert(f.end(), humps.begin(), humps.end());
    f.insert(f.end(), stat.begin(), stat.end());
    return f;
  }
};

double norm2(const std::vector<double>& f) noexcept {
  double s = 0.0;
  for (double v : f) s += v * v;
  return s;
}

// A packed point is usable if times increase from 0 and interior touches stay inside the band.
bool admissible(const Kkt& kkt, const std::vector<double>& z) {
  Train x;
  std::vector<Touch> ts;
  kkt.unpack(z, x, ts);
  for (std::size_t i = 1; i < x.s.size(); ++i)
    if (!(x.s[i] > x.s[i - 1])) return false;
  for (const auto& t : ts)
    if (!t.edge && !(t.r > kkt.b.lo && t.r < kkt.b.hi)) return false;
  return true;
}

// Levenberg-Marquardt on the KKT residual, Jacobian by central differences. True when the
// residual is at rounding level.
bool solve_kkt(const Kkt& kkt, std::vector<double>& z, double& budget) {
  const std::size_t N = z.size();
  std::vector<double> f = kkt.residual(z);
  double F = norm2(f);
  double mu = 1e-8;
  std::vector<double> J(N * N), JtJ(N * N), g(N), zt(N);
  for (int it = 0; it < 100; ++it) {
    if (F < 1e-26) return true;
    const double cube = static_cast<double>(N) * static_cast<double>(N) * static_cast<double>(N);
    budget -= cube;  // the Jacobian's J'J
    if (budget < 0.0) return false;
    for (std::size_t c = 0; c < N; ++c) {  // column c of J
      const double h = 1e-6 * std::max(1.0, std::abs(z[c]));
      zt = z;
      zt[c] = z[c] + h;
      const std::vector<double> fp = kkt.residual(zt);
      zt[c] = z[c] - h;
      const std::vector<double> fm = kkt.residual(zt);
      for (std::size_t i = 0; i < N; ++i) J[i * N + c] = (fp[i] - fm[i]) / (2.0 * h);
    }
    for (std::size_t i = 0; i < N; ++i) {
      double gi = 0.0;
      for (std::size_t k = 0; k < N; ++k) gi += J[k * N + i] * f[k];
      g[i] = -gi;
      for (std::size_t j = 0; j < N; ++j) {
        double v = 0.0;
        for (std::size_t k = 0; k < N; ++k) v += J[k * N + i] * J[k * N + j];
        JtJ[i * N + j] = v;
      }
    }
    bool improved = false;
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      budget -= cube / 3.0;  // an elimination
      std::vector<double> a = JtJ, d = g;
      for (std::size_t i = 0; i < N; ++i) a[i * N + i] += mu * std::max(JtJ[i * N + i], 1e-12);
      if (detail::lu_solve(a.data(), N, d.data(), N)) {
        for (std::size_t i = 0; i < N; ++i) zt[i] = z[i] + d[i];
        if (admissible(kkt, zt)) {
          std::vector<double> ft = kkt.residual(zt);
          const double Ft = norm2(ft);
          if (Ft < F) {
            z = zt;
            f = std::move(ft);
            F = Ft;
            mu = std::max(mu / 10.0, 1e-15);
            improved = true;
            continue;
          }
        }
      }
      mu *= 8.0;
    }
    if (!improved) return F < 1e-20;
  }
  return F < 1e-20;
}

// The touches of a train: the local maxima of V above 0.9 vtol.
std::vector<Touch> find_touches(const Band& b, const Train& x) {
  const std::vector<Peak> p = peaks(b, x, 2001);
  std::vector<Touch> out;
  for (const auto& q : p)
    if (q.v >= 0.9 * b.vtol) out.push_back({q.r, q.r == b.lo || q.r == b.hi, 0.0});
  return out;
}

// Least-squares multipliers for e_{s_n} + sum lambda_j grad P_j = 0.
void initial_multipliers(const Band& b, const Train& x, std::vector<Touch>& ts) {
  const std::size_t p = ts.size(), n2 = 2 * (x.s.size() - 1);
  std::vector<std::vector<double>> G(p);
  for (std::size_t j = 0; j < p; ++j) G[j] = sensitivity(b, x, ts[j].r).grad;
  std::vector<double> a(p * p), rhs(p);
  for (std::size_t i = 0; i < p; ++i) {
    rhs[i] = -G[i][n2 / 2 - 1];
    for (std::size_t j = 0; j < p; ++j) {
      double v = 0.0;
      for (std::size_t k = 0; k < n2; ++k) v += G[i][k] * G[j][k];
      a[i * p + j] = v + (i == j ? 1e-12 * (1.0 + v) : 0.0);
    }
  }
  if (!detail::lu_solve(a.data(), p, rhs.data(), p)) rhs.assign(p, 0.0);
  for (std::size_t j = 0; j < p; ++j) ts[j].lambda = std::max(rhs[j], 0.0);
}

// Drops impulse i (shifting times so that the first stays at 0; V is invariant to a shift).
void drop_impulse(Train& x, std::size_t i) {
  x.s.erase(x.s.begin() + static_cast<std::ptrdiff_t>(i));
  x.a.erase(x.a.begin() + static_cast<std::ptrdiff_t>(i));
  const double s0 = x.s.front();
  double sum = 0.0;
  for (auto& s : x.s) s -= s0;
  for (double a : x.a) sum += a;
  for (auto& a : x.a) a /= sum;
}

// Turns the interior touch nearest an edge (within 5% of the band) into that edge's touch, or
// drops it if the edge is a touch already. False if there is none.
bool to_edge(const Band& b, std::vector<Touch>& ts) {
  const double near = 0.05 * (b.hi - b.lo);
  std::size_t k = ts.size();
  double dist = near;
  for (std::size_t j = 0; j < ts.size(); ++j) {
    if (ts[j].edge) continue;
    const double d = std::min(ts[j].r - b.lo, b.hi - ts[j].r);
    if (d < dist) {
      dist = d;
      k = j;
    }
  }
  if (k == ts.size()) return false;
  const double edge = ts[k].r - b.lo < b.hi - ts[k].r ? b.lo : b.hi;
  bool have = false;
  for (const auto& t : ts) have = have || (t.edge && t.r == edge);
  if (have) {
    ts.erase(ts.begin() + static_cast<std::ptrdiff_t>(k));
  } else {
    ts[k].r = edge;
    ts[k].edge = true;
  }
  return true;
}

constexpr double accept_tol = 1e-9;  // V <= vtol (1 + accept_tol) over the band
// A polished duration past this factor of the LP's is a far KKT point (a local optimum): not it.
constexpr double polish_max_growth = 1.2;
// The work of the Levenberg-Marquardt iterations over all rounds of the active-set loop, in
// multiply-adds of their dense algebra (then the fallback). The polishes that
// succeed use ~1e6-1e7 (7 impulses: 86 iterations).
constexpr double polish_budget = 4e7;

// The polished train, or an empty one if the active-set loop did not certify a solution.
Train polish(const Band& b, Train x) {
  std::vector<Touch> ts = find_touches(b, x);
  double budget = polish_budget;
  for (int round = 0; round < 16 && budget > 0.0; ++round) {
    if (x.s.size() < 2 || x.s.size() > max_impulses || ts.empty()) return {};
    initial_multipliers(b, x, ts);
    Kkt kkt{b, x.s.size() - 1, ts};
    std::vector<double> z = kkt.pack(x);
    const bool converged = solve_kkt(kkt, z, budget);
    Train y;
    std::vector<Touch> ty;
    kkt.unpack(z, y, ty);
    // A negative amplitude: drop that impulse.
    std::size_t worst = y.a.size();
    for (std::size_t i = 0; i < y.a.size(); ++i)
      if (y.a[i] < 0.0 && (worst == y.a.size() || y.a[i] < y.a[worst])) worst = i;
    if (worst < y.a.size()) {
      drop_impulse(y, worst);
      x = y;
      ts = find_touches(b, x);
      continue;
    }
    if (!converged && to_edge(b, ty)) {  // a hump that wants to leave the band: an edge touch
      x = y;
      ts = ty;
      continue;
    }
    if (!converged) {  // else often a spurious small impulse of the grid solution: drop the smallest
      std::size_t small = 0;
      for (std::size_t i = 1; i < x.a.size(); ++i)
        if (x.a[i] < x.a[small]) small = i;
      drop_impulse(x, small);
      ts = find_touches(b, x);
      continue;
    }
    // A negative multiplier: that constraint is not active.
    std::size_t neg = ty.size();
    for (std::size_t j = 0; j < ty.size(); ++j)
      if (ty[j].lambda < -1e-9 && (neg == ty.size() || ty[j].lambda < ty[neg].lambda)) neg = j;
    if (neg < ty.size()) {
      ty.erase(ty.begin() + static_cast<std::ptrdiff_t>(neg));
      x = y;
      ts = ty;
      continue;
    }
    // A hump above vtol that is not a touch: add it.
    const std::vector<Peak> p = peaks(b, y, 4001);
    bool added = false;
    for (const auto& q : p) {
      if (q.v <= b.vtol * (1.0 + accept_tol)) continue;
      bool known = false;
      for (const auto& t : ty) known = known || std::abs(t.r - q.r) < 1e-6 * (b.hi - b.lo);
      if (!known) {
        ty.push_back({q.r, q.r == b.lo || q.r == b.hi, 0.0});
        added = true;
      }
    }
    if (added) {
      std::sort(ty.begin(), ty.end(), [](const Touch& l, const Touch& r) { return l.r < r.r; });
      x = y;
      ts = ty;
      continue;
    }
    if (max_vib(p) <= b.vtol * (1.0 + accept_tol)) return y;
    return {};
  }
  return {};
}

// ----- step 4: the refined LP (fine columns at the support, exchange on continuous ratios) -----

// The grid LP restricted to a grid of spacing delta is longer than the continuous optimum by
// O(delta^2) (an impulse between two grid times is their mean, z off by at most r^2 delta^2 / 8):
// 0.1-0.3% at 10 times per half period. The refined LP keeps that grid and adds, around each
// support time of the coarse solution (as a fraction of T, so that the columns scale with T),
// refine_subdivision columns per coarse step over +-1 step: the optimum's impulses lie within a
// step of the coarse ones, and its error drops by refine_subdivision^2 (measured: 16 instead of 8
// shortens T by at most 1.1e-5, for up to twice the time). Its constraints are exchanged on the continuous band:
// tangent cuts at every local maximum of |z_T| refined by golden section, until none exceeds the working set's value by
// refine_exchange_tol. From one T to the next the cuts binding (to refine_carry_tol) are carried: the search's later
// LPs start from their final working set.
constexpr double refine_subdivision = 8.0;
constexpr int refine_rounds = 60;
constexpr double refine_rel = 1e-7;  // the search on T
// A cut is added where |z_T| exceeds the working value by this (relative) and 4 lp_feasible_eps
// (what the rows' margin lets V exceed it by: ~2 per unit of margin): above the LP's rounding.
constexpr double refine_exchange_tol = 1e-7;
constexpr double refine_carry_tol = 1e-8;
// A stalled exchange's fresh tableau keeps the cuts within this (relative) of the working value, at
// most this many times per LP.
constexpr double refine_keep_tol = 1e-2;
constexpr int refine_rebuilds = 4;

struct RefinedSolution {
  bool ok = false;
  double v = 1.0;               // max V of the train over the band (refined maxima), the search's value
  Train train;                  // the nonzero impulses as they are
  Train merged;                 // runs of neighbouring columns merged at their centroid (the polish's start)
  std::vector<double> support;  // the nonzero times / T
  std::vector<Cut> cuts;        // the exchange's cuts (the next T's starting working set)
  double T = 0.0;               // the LP's duration
};

// The columns: the uniform grid of `coarse` steps and, around each of `centres` (fractions of T),
// refine_subdivision per step over +-1 step, on the lattice of refine_subdivision per step; sorted,
// duplicates dropped.
Lattice refined_columns(std::size_t coarse, const std::vector<double>& centres) {
  const auto sub = static_cast<std::size_t>(refine_subdivision);
  Lattice c{{}, sub * (coarse - 1)};
  for (std::size_t j = 0; j < coarse; ++j) c.k.push_back(sub * j);
  const auto L = static_cast<double>(c.L);
  for (double f : centres) {
    const auto k = static_cast<std::ptrdiff_t>(std::llround(std::clamp(f, 0.0, 1.0) * L));
    for (auto i = -static_cast<std::ptrdiff_t>(sub); i <= static_cast<std::ptrdiff_t>(sub); ++i)
      c.k.push_back(static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(k + i, 0, static_cast<std::ptrdiff_t>(c.L))));
  }
  std::sort(c.k.begin(), c.k.end());
  c.k.erase(std::unique(c.k.begin(), c.k.end()), c.k.end());
  return c;
}

// The model the LP constrains: its nonzero impulses at their times and |z_T| with the last at T
// (a zero impulse appended at T when the LP leaves it unused).
Train model_train(const ExchangeLp& lp, double T) {
  Train x;
  const Train kept = lp.kept_train();
  for (std::size_t i = 0; i < kept.s.size(); ++i) {
    x.s.push_back(kept.s[i] + lp.first());
    x.a.push_back(kept.a[i]);
  }
  if (x.s.back() < T) {
    x.s.push_back(T);
    x.a.push_back(0.0);
  }
  return x;
}

RefinedSolution refined_lp(const Band& b, double T, const Lattice& columns, const std::vector<Cut>& start) {
  const auto F = static_cast<std::size_t>(std::ceil(24.0 * lp_humps(b, T)) + 64.0);
  std::optional<ExchangeLp> lp;
  lp.emplace(b, T, columns, F, start);
  double last_vw = -1.0;
  int rebuilds = 0;
  for (int round = 0; round < refine_rounds; ++round) {
    if (!lp->solve(true)) return {};
    const double vw = lp->working_value();
    if (!lp->select()) return {};  // (the model's V is from its train: z_T at the ratios is not needed)
    const Train model = model_train(*lp, T);
    // The cuts added last round left the LP as it was: its tableau, after many pivots among
    // near-parallel columns, no longer sees rows the train violates (seen on 20:1 bands, the
    // exchange stalling at a gap of 1e-5). A fresh tableau of the cuts that bind or nearly do.
    if (vw == last_vw && rebuilds < refine_rebuilds) {
      std::vector<Cut> keep;
      for (const Cut& c : lp->cuts())
        if (std::real(residual(b, model, c.r) * std::polar(1.0, -c.theta)) >= vw * (1.0 - refine_keep_tol))
          keep.push_back(c);
      lp.emplace(b, T, columns, F, keep);
      ++rebuilds;
      last_vw = -1.0;
      continue;
    }
    last_vw = vw;
    const std::vector<Peak> p = peaks(b, model, F);
    std::size_t added = 0;
    for (const Peak& q : p) {
      if (!(q.v > vw * (1.0 + refine_exchange_tol) + 4.0 * lp_feasible_eps(b.vtol))) continue;
      lp->add_cut({q.r, std::arg(q.z)});
      ++added;
    }
    if (added > 0 && round + 1 < refine_rounds) continue;
    RefinedSolution out{true, 0.0, lp->kept_train(), lp->merged_train(), {}, {}, T};
    out.v = max_vib(peaks(b, out.train, F));
    for (std::size_t j : lp->nonzero()) out.support.push_back(lp->grid_time(j) / T);
    // The next T's working set: the cuts binding here or nearly (a nearby T binds them).
    for (const Cut& c : lp->cuts())
      if (std::real(residual(b, model, c.r) * std::polar(1.0, -c.theta)) >= vw * (1.0 - refine_carry_tol))
        out.cuts.push_back(c);
    return out;
  }
  return {};
}

// A bracket [Ti, Tf] of the shortest T with lp(T).v <= vtol, from T (at = lp(T)): steps from T by
// secant extrapolation (the first of 0.3 |v - vtol| / vtol relative, 1e-5 at least; each at least
// double the last), to the duration limit. feasible = lp(Tf); false if an LP fails or the limit
// is passed.
struct Bracket {
  double Ti, fi, Tf, ff;
  RefinedSolution feasible;
};
template <class Lp>
bool bracket(Lp& lp, const Band& b, double T, RefinedSolution at, Bracket& out) {
  const double limit = duration_limit(b);
  double T0 = T, f0 = at.v - b.vtol;
  const double dir = f0 > 0.0 ? 1.0 : -1.0;
  double step = T * std::max(1e-5, 0.3 * std::abs(f0) / b.vtol);
  RefinedSolution last = std::move(at);
  for (int it = 0; it < 40; ++it) {
    const double T1 = T0 + dir * step;
    if (!(T1 <= limit && T1 > 0.0)) return false;
    RefinedSolution s = lp(T1);
    if (!s.ok) return false;
    const double f1 = s.v - b.vtol;
    if ((f1 > 0.0) != (f0 > 0.0)) {
      out = dir > 0.0 ? Bracket{T0, f0, T1, f1, std::move(s)} : Bracket{T1, f1, T0, f0, std::move(last)};
      return true;
    }
    const double secant = f1 != f0 ? -f1 * (T1 - T0) / (f1 - f0) : 0.0;  // from T1 to the root
    step = std::max(2.0 * step, 1.5 * dir * secant);
    T0 = T1;
    f0 = f1;
    last = std::move(s);
  }
  return false;
}

// A working set for the LP at T: a tangent cut at every local maximum of V of x (a solution at a
// nearby T, its last impulse taken at T). The optimum's binding cuts are at its equiripple peaks,
// which a nearby solution's are next to; the default set (2 ratios per oscillation of V times 4
// directions) is most of the rows a wide band's first solve carries, and its dual simplex stalls
// there (38783 pivots on 0.224:4.48 at zeta 0.05 against a few hundred).
std::vector<Cut> peak_cuts(const Band& b, Train x, double T) {
  std::vector<Cut> out;
  if (x.s.empty() || !(x.s.back() <= T)) return out;
  if (x.s.back() < T) {
    x.s.push_back(T);
    x.a.push_back(0.0);
  }
  const auto F = static_cast<std::size_t>(std::ceil(24.0 * lp_humps(b, T)) + 64.0);
  for (const Peak& q : peaks(b, x, F)) out.push_back({q.r, std::arg(q.z)});
  return out;
}

// The shortest T (to refine_rel) whose refined LP's train has max V <= vtol, the columns around
// the coarse solution's support, the search from the coarse T. When the optimum's support leaves
// the windows (a time in the outer quarter of a window), the windows are recentred on it and the
// search repeated from there (twice at most).
RefinedSolution shortest_refined(const Band& b, const GridSolution& coarse) {
  const std::size_t M = coarse.support.empty() ? 0 : ExchangeLp::grid_times(b, coarse.T, 1.0);
  std::vector<double> centres = coarse.support;
  std::vector<Cut> carry = peak_cuts(b, coarse.train, coarse.T);
  RefinedSolution best;
  double T = coarse.T;
  for (int pass = 0; pass < 3 && M > 1; ++pass) {
    const Lattice columns = refined_columns(M, centres);
    const auto lp = [&](double t) {
      RefinedSolution s = refined_lp(b, t, columns, carry);
      if (!s.ok && !carry.empty()) s = refined_lp(b, t, columns, {});  // the default working set
      carry = s.cuts.empty() && s.ok ? peak_cuts(b, s.train, t) : s.cuts;
      return s;
    };
    RefinedSolution at = lp(T);
    Bracket br;
    if (!at.ok || !bracket(lp, b, T, std::move(at), br)) return best;
    best = illinois(lp, b.vtol, refine_rel, br.Ti, br.fi, br.Tf, br.ff, std::move(br.feasible));
    T = best.T;
    // Inside the windows: every support time within 3/4 of a window of its centre.
    const double reach = 0.75 / static_cast<double>(M - 1);
    bool inside = true;
    for (double f : best.support) {
      double d = 1.0;
      for (double c : centres) d = std::min(d, std::abs(f - c));
      inside = inside && d <= reach;
    }
    if (inside) break;
    centres = best.support;
  }
  return best;
}

}  // namespace

Expected<Shaper> design_si(const Mode& mode, double vtol, double band_low, double band_high) {
  const ShaperFamily& limits = *find_shaper_family(ShaperType::si);
  if (!(vtol > 0.0 && vtol < 1.0)) return {Status::bad_vtol, vtol};
  if (!valid_band(mode.wn(), band_low, band_high))
    return {Status::bad_band, band_low > 0.0 && valid::finite(band_low) ? band_high : band_low};
  const double zeta = mode.zeta();
  if (!(zeta <= limits.zeta_max)) return {Status::zeta_out_of_range, zeta};
  // The search grows without bound as vtol shrinks (1e-12 on 0.999:1.001 took 47 s; 1.4e-240 on a
  // band of width 1e-4 ran for minutes and took gigabytes: found by fuzz_design), while 1e-10
  // takes at most 0.1 s on the bands measured. A vibration below 1e-10 of the unshaped one is
  // nothing a machine shows, so such a vtol has no solution here.
  if (vtol < limits.vtol_min) return Status::no_solution;
  const Band b{zeta, std::sqrt(1.0 - zeta * zeta), vtol, band_low, band_high};

  const GridSolution grid = shortest_grid(b, vtol);
  if (!grid.ok) return Status::no_solution;
  Train x;
  const RefinedSolution fine = shortest_refined(b, grid);
  if (fine.ok && fine.train.s.size() <= max_impulses &&
      max_vib(peaks(b, fine.train, 4001)) <= b.vtol * (1.0 + accept_tol))
    x = fine.train;
  if (x.s.empty() && grid.train.s.size() <= max_impulses) x = polish(b, grid.train);
  // A KKT point of the polish far from the LP's solution (a local optimum, longer): not it.
  if (!x.s.empty() && !(x.duration() <= polish_max_growth * grid.T)) x = Train{};
  if (x.s.empty()) {  // the fallback: a certified grid-LP solution, slightly longer
    const GridSolution cert = shortest_certified(b, grid.T);
    if (!cert.ok || cert.train.s.size() > max_impulses) return Status::no_solution;
    if (!(max_vib(peaks(b, cert.train, 4001)) <= b.vtol * (1.0 + accept_tol))) return Status::no_solution;
    x = cert.train;
  }

  std::vector<Impulse> p(x.s.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = {x.s[i] / mode.wn(), x.a[i]};
  return Shaper::make(std::move(p), ShaperType::si);
}

}  // namespace posicast
