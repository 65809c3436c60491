// UM-SI: the shortest unity-magnitude shaper whose V(w) <= Vtol over a band of ratios
// (rt/shaper_families.hpp; docs/theory.md, "UM-SI").
//
// The constraints are Singhose's: the unity-magnitude (UM) constraint of Singhose, Seering and
// Singer's time-optimal negative shapers (amplitudes +1, -1, ..., +1, an odd count, so the gain
// sum a_j = 1), and the specified insensitivity of Singhose, Seering and Singer's SI shapers
// (V <= Vtol at every frequency of the band, the last impulse as early as possible). In
// normalized units tau = wn t, r = w/wn (wn the design mode's), with the design damping held:
//   minimize tau_{n-1} over 0 = tau_0 < tau_1 < ... < tau_{n-1}                          (U0)
//   subject to |E(r)| <= Vtol for every r in [lo, hi],                                     (U1)
//     E(r) = sum_j (-1)^j exp(r d_j),  d_j = zeta (tau_j - tau_{n-1}) + i sqrt(1 - zeta^2) tau_j,
//   and tau_j - tau_{j-1} >= kGap (a pulse an on-off drive can make).                      (U2)
// E is linear in each term's exponential, so it is E that is linearized (|E| is small beside its
// terms, which have modulus ~1: |E|^2 linearized is wrong by more than Vtol^2 after steps of
// 0.01 T): dE/dtau_k = (-1)^k r mu e_k - [k = n-1] r zeta E, mu = zeta + i sqrt(1 - zeta^2), e_k
// the k-th term (U3), and |E| <= Vtol is kept as kCuts tangent cuts Re(E e^{-i phi}) <= Vtol
// around the circle, the first at E's own phase (exact there; 3.5 % loose at worst between cuts).
// It is a semi-infinite program in n - 1 unknowns. From each UM family (um_zv, um_zvd, um_ei,
// um_2hump_ei, um_3hump_ei) placed to cover the band (its V <= Vtol interval's low edge on lo),
// which is feasible: a few steps of sequential linear programming with a trust region (the LP
// of (U0)-(U2) linearized by (U3) at the band's edges and at every local maximum of |E| refined
// on the continuous band, an exchange; the merit an exact L-infinity penalty on the violation),
// which only has to reach the optimum's basin; then the KKT system of the constraints active
// there (peaks at Vtol, gaps at kGap) solved by damped Newton to machine precision (class Kkt).
// Determinism: SLP's accept/reject decisions and its LP's vertex turn on rounding, so its path,
// and with it the local optimum it reaches, used to depend on libm's last bits and on 1-ulp
// changes of the inputs (a measured 8 % on a 0.85:1.15 band). Its iterates now live on a lattice
// of 2^-18 in tau (a step that rounding moves by less lands on the same iterate), its LP has one
// optimal vertex (distinct costs on every |delta_k|) and few, well-separated rows; the optimum
// itself is the KKT point, which does not depend on the path to it. The shortest candidate (the
// optimized ones and the starts, durations compared to 1e-9 with the earlier start first on a
// tie) that verifies on a dense grid is the design. So um_si is never longer than the shortest
// covering family, has at most 9 impulses, and is a local optimum (no proof of global).
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "newton.hpp"
#include "posicast/rt/shaper_families.hpp"
#include "simplex.hpp"

namespace posicast {

namespace {
using cplx = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr double kGap = 0.005 * 2.0 * kPi;  // (U2): 0.005 of the undamped period
constexpr int kCuts = 12;                   // the polygon around |E| <= Vtol at each point
constexpr int kMaxSteps = 150;              // per penalty
constexpr double kAccept = 1e-9;            // the result: V <= Vtol (1 + kAccept) over the band

struct Problem {
  double zeta, s, vtol, lo, hi;
};

// e^z as std::exp(cplx) but without glibc's cexp (its rounding-mode guard cost as much as its
// exp and sincos here): the same value to an ulp or so.
cplx exp_of(const cplx& z) noexcept { return std::polar(std::exp(z.real()), z.imag()); }

// E, E_r, E_rr at r for the train tau (amplitudes (-1)^j).
struct Eval {
  cplx E, Er, Err;
};
Eval evaluate(const Problem& p, const std::vector<double>& tau, double r) noexcept {
  const double last = tau.back();
  Eval v{};
  for (std::size_t j = 0; j < tau.size(); ++j) {
    const cplx d{p.zeta * (tau[j] - last), p.s * tau[j]};
    const cplx e = (j % 2 == 0 ? 1.0 : -1.0) * exp_of(r * d);
    v.E += e;
    v.Er += d * e;
    v.Err += d * d * e;
  }
  return v;
}

// E(r) and dE/dtau_k for k = 1..n-1 (U3), into dE[k - 1].
cplx linearized(const Problem& p, const std::vector<double>& tau, double r, std::vector<cplx>& dE) {
  const std::size_t n = tau.size();
  const double last = tau.back();
  const cplx mu{p.zeta, p.s};
  cplx E = 0.0;
  dE.resize(n - 1);
  for (std::size_t j = 0; j < n; ++j) {
    const cplx d{p.zeta * (tau[j] - last), p.s * tau[j]};
    const cplx e = (j % 2 == 0 ? 1.0 : -1.0) * exp_of(r * d);
    E += e;
    if (j > 0) dE[j - 1] = r * mu * e;
  }
  dE[n - 2] -= r * p.zeta * E;
  return E;
}

// A local maximum of |E|^2 = g over the band: interior (edge 0, r refined by Newton on
// dg/dr = 0 inside its grid cell) or at an edge (-1 low, +1 high) that |E| falls from.
struct Peak {
  double r, g;
  int edge;
};

// The ratios the LP constrains: the edges and the peaks (an exchange: only where |E| is locally
// largest, so that no two rows are nearly parallel and the LP's vertex is well conditioned);
// and the largest V there.
struct Points {
  std::vector<double> r;
  std::vector<Peak> peaks;
  double max_v = 0.0;
};
Points constraint_points(const Problem& p, const std::vector<double>& tau) {
  const double span = p.hi - p.lo;
  const auto G = static_cast<std::size_t>(48.0 + std::ceil(16.0 * span * tau.back() / kPi));
  const double h = span / static_cast<double>(G);
  std::vector<double> g(G + 1);
  {  // |E|^2 on the grid by each term's geometric recurrence in r (one exp per term, not per point)
    const double last = tau.back();
    std::vector<cplx> term(tau.size()), ratio(tau.size());
    for (std::size_t j = 0; j < tau.size(); ++j) {
      const cplx d{p.zeta * (tau[j] - last), p.s * tau[j]};
      term[j] = (j % 2 == 0 ? 1.0 : -1.0) * exp_of(p.lo * d);
      ratio[j] = exp_of(h * d);
    }
    for (std::size_t i = 0; i <= G; ++i) {
      cplx E = 0.0;
      for (std::size_t j = 0; j < tau.size(); ++j) {
        E += term[j];
        term[j] *= ratio[j];
      }
      g[i] = std::norm(E);
    }
  }
  Points out;
  const auto add = [&](double r, double gr) {
    out.r.push_back(r);
    out.max_v = std::max(out.max_v, std::sqrt(gr));
  };
  add(p.lo, g[0]);
  add(p.hi, g[G]);
  if (g[0] >= g[1]) out.peaks.push_back({p.lo, g[0], -1});
  if (g[G] >= g[G - 1]) out.peaks.push_back({p.hi, g[G], 1});
  for (std::size_t i = 1; i < G; ++i) {
    const double r = p.lo + h * static_cast<double>(i);
    if (g[i] >= g[i - 1] && g[i] >= g[i + 1]) {
      const double a = r - h, b = r + h;
      double x = r;
      for (int it = 0; it < 8; ++it) {  // an iterate that repeats would repeat to the end
        const Eval v = evaluate(p, tau, x);
        const double slope = (std::conj(v.E) * v.Er).real();
        const double curvature = std::norm(v.Er) + (std::conj(v.E) * v.Err).real();
        if (!(curvature < 0.0)) break;
        const double next = std::clamp(x - slope / curvature, a, b);
        if (next == x) break;
        x = next;
      }
      const double gx = std::norm(evaluate(p, tau, x).E);
      add(x, gx);
      if (x > p.lo && x < p.hi) out.peaks.push_back({x, gx, 0});
    }
  }
  return out;
}

double merit(const std::vector<double>& tau, double max_v, double vtol, double penalty) noexcept {
  return tau.back() + penalty * std::max(0.0, max_v - vtol);
}

// The SLP's iterates live on a lattice of kQuantum in tau (a power of two, so sums stay exact):
// a step the rounding of the problem's data moves by less than that (libm's last bits, a 1-ulp
// change of an input) lands on the same iterate, and so the same path and optimum. 2^-18 (4e-6
// of a radian): on 2^-26 the LP's ill-conditioned vertices still crossed a lattice line now and
// then (a 9-impulse start's race, measured); the SLP needs only the basin, Kkt does the rest.
constexpr double kQuantum = 0x1p-18;
double on_lattice(double x) noexcept { return std::round(x / kQuantum) * kQuantum; }

// One trust-region LP step from tau: delta with |delta_k| <= radius, (U2) exactly, (U1)
// linearized at `pts` (relaxed by theta in [0, 1] where tau violates it, so that delta = 0 is
// feasible; theta = 1 is the linearized constraint itself, worth kTheta in the objective).
// Variables (all >= 0, as lp_maximize takes them): p_k, q_k (delta = p - q), theta. Costs of about
// kMove on every p_k and q_k, all distinct, make the optimal vertex unique (tau_{n-1} alone leaves
// the other times free, and the simplex chose among tied vertices by rounding).
// The gaps are kept kQuantum above kGap, so that delta rounded to the lattice keeps (U2).
std::optional<std::vector<double>> lp_step(const Problem& p, const std::vector<double>& tau, const Points& pts,
                                           double radius) {
  constexpr double kTheta = 1e3, kMove = 1e-4;
  const std::size_t m = tau.size() - 1, cols = 2 * m + 1;
  std::vector<double> A, b;
  A.reserve((3 * m + 1 + kCuts * pts.r.size()) * cols);
  b.reserve(3 * m + 1 + kCuts * pts.r.size());
  const auto row = [&](double rhs) {
    A.resize(A.size() + cols, 0.0);
    b.push_back(rhs);
    return A.size() - cols;
  };
  for (std::size_t k = 0; k < 2 * m; ++k) A[row(radius) + k] = 1.0;
  A[row(1.0) + 2 * m] = 1.0;
  // A row that no delta within the radius can violate is left out (it cannot change the LP's
  // optimum, and most cuts away from E's phase and most gaps are such rows once the radius is
  // small; the simplex's time goes with its rows): a gap's left side is at most 2 radius, a cut's
  // radius sum_k |a_k| (a 1e-3 margin against rounding).
  for (std::size_t j = 1; j <= m; ++j) {  // delta_{j-1} - delta_j <= tau_j - tau_{j-1} - gap
    const double gap_slack = std::max(0.0, tau[j] - tau[j - 1] - kGap - kQuantum);
    if (2.0 * radius * (1.0 + 1e-3) < gap_slack) continue;
    const std::size_t i = row(gap_slack);
    if (j > 1) {
      A[i + j - 2] = 1.0;
      A[i + m + j - 2] = -1.0;
    }
    A[i + j - 1] = -1.0;
    A[i + m + j - 1] = 1.0;
  }
  std::vector<cplx> dE;
  cplx turn[kCuts];  // e^{-2 pi i cut / kCuts}
  for (int cut = 0; cut < kCuts; ++cut) turn[cut] = std::polar(1.0, -2.0 * kPi * cut / kCuts);
  for (double r : pts.r) {
    const cplx E = linearized(p, tau, r, dE);
    const cplx facing = std::abs(E) > 0.0 ? std::conj(E) / std::abs(E) : cplx{1.0, 0.0};  // e^{-i arg E}
    for (int cut = 0; cut < kCuts; ++cut) {  // the first one tangent at E's phase
      const cplx u = facing * turn[cut];     // the cut Re(E u) <= Vtol
      const double slack = p.vtol - (E * u).real(), relax = std::max(0.0, -slack);
      double reach = 0.0;
      for (std::size_t k = 0; k < m; ++k) reach += std::abs((dE[k] * u).real());
      if (radius * reach * (1.0 + 1e-3) < slack) continue;
      const std::size_t i = row(slack + relax);
      for (std::size_t k = 0; k < m; ++k) {
        A[i + k] = (dE[k] * u).real();
        A[i + m + k] = -A[i + k];
      }
      A[i + 2 * m] = relax;
    }
  }
  std::vector<double> c(cols);
  for (std::size_t k = 0; k < m; ++k) {  // weights all distinct: no two vertices tie in the cost
    c[k] = -kMove * (1.0 + static_cast<double>(k) / static_cast<double>(m));
    c[m + k] = -kMove * (1.3 + 0.7 * static_cast<double>(k) / static_cast<double>(m));
  }
  c[m - 1] -= 1.0;
  c[2 * m - 1] += 1.0;
  c[2 * m] = kTheta;
  const detail::LpSolution lp = detail::lp_maximize(A, b.size(), cols, b, c);
  if (!lp.ok) return std::nullopt;
  std::vector<double> delta(m);
  for (std::size_t k = 0; k < m; ++k) delta[k] = on_lattice(lp.x[k] - lp.x[m + k]);
  return delta;
}

// Trust-region SLP toward aim.vtol from tau (on the lattice), accepting a step when it lowers the
// merit tau_{n-1} + penalty max(0, max V - aim.vtol), until the step rounds to nothing, the radius
// falls below the lattice or the progress (less than kStall T in the merit over 10 accepted steps)
// vanishes; best: the shortest iterate with V <= limit at its points.
void descend(const Problem& aim, double penalty, double limit, int steps, std::vector<double>& tau,
             std::vector<double>& best) {
  constexpr double kStall = 1e-6;
  Points pts = constraint_points(aim, tau);
  double phi = merit(tau, pts.max_v, aim.vtol, penalty);
  double radius = on_lattice(0.05 * tau.back()), checkpoint = phi;
  const double max_radius = on_lattice(0.25 * tau.back());
  for (int step = 0, accepted = 0; step < steps && radius >= kQuantum; ++step) {
    const std::optional<std::vector<double>> delta = lp_step(aim, tau, pts, radius);
    if (!delta) {
      radius = on_lattice(0.25 * radius);
      continue;
    }
    std::vector<double> next = tau;
    double size = 0.0;
    for (std::size_t k = 0; k < delta->size(); ++k) {
      next[k + 1] += (*delta)[k];
      size = std::max(size, std::abs((*delta)[k]));
    }
    if (size == 0.0) break;  // converged to the lattice
    const Points next_pts = constraint_points(aim, next);
    const double next_phi = merit(next, next_pts.max_v, aim.vtol, penalty);
    if (!(next_phi < phi)) {
      radius = on_lattice(0.25 * std::min(radius, size));
      continue;
    }
    tau = std::move(next);
    pts = next_pts;
    phi = next_phi;
    if (pts.max_v <= limit && tau.back() < best.back()) best = tau;
    if (size >= 0.5 * radius) radius = std::min(2.0 * radius, max_radius);
    if (++accepted % 10 == 0) {
      if (checkpoint - phi < kStall * tau.back()) break;
      checkpoint = phi;
    }
  }
}

// The KKT point of (U0)-(U2) with the constraints active at tau (peaks with V within kActive of
// Vtol, gaps within a few lattice steps of kGap), by damped Newton to machine precision: it does
// not depend on the SLP's path to it, only on which local optimum that path reached. Unknowns:
// the times tau_1..tau_{n-1}, each interior peak's ratio, the multipliers; equations:
// stationarity e_{n-1} + sum lambda_i grad g_i + sum mu_j grad h_j = 0, g_i = |E(r_i)|^2 / Vtol^2
// - 1 = 0, dg_i/dr = 0 at interior peaks, h_j = kGap - (tau_j - tau_{j-1}) = 0; the Jacobian
// analytic (residual()). An active set whose multipliers come out negative loses its most
// negative member, one whose solution closes a gap below kGap or exceeds Vtol at another peak
// gains it, each round started from the last; nullopt when it does not settle in 6 rounds, or
// the result is not a feasible KKT point.
class Kkt {
 public:
  Kkt(const Problem& p, std::size_t n) : p_(p), n_(n) {}

  std::optional<std::vector<double>> solve(const std::vector<double>& start) {
    constexpr double kActive = 1e-3;
    const Points pts = constraint_points(p_, start);
    peaks_.clear();
    gaps_.clear();
    for (const Peak& k : pts.peaks)
      if (k.g >= p_.vtol * p_.vtol * (1.0 - kActive)) peaks_.push_back(k);
    for (std::size_t j = 1; j < n_; ++j)
      if (start[j] - start[j - 1] < kGap + 4.0 * kQuantum) gaps_.push_back(j);
    std::vector<double> from = start;  // each round from the last one's solution (its peaks' ratios too)
    for (int round = 0; round < 6; ++round) {
      std::optional<std::vector<double>> tau = newton(from);
      if (!tau) return std::nullopt;
      from = *tau;
      for (std::size_t i = 0, ki = 0; i < peaks_.size(); ++i)
        if (peaks_[i].edge == 0) peaks_[i].r = z_[n_ - 1 + ki++];
      // The most negative multiplier leaves the active set.
      std::size_t worst = z_.size();
      double most = -1e-12;
      for (std::size_t i = n_ - 1 + interior(); i < z_.size(); ++i)
        if (z_[i] < most) most = z_[i], worst = i;
      if (worst < z_.size()) {
        const std::size_t i = worst - (n_ - 1 + interior());
        if (i < peaks_.size()) peaks_.erase(peaks_.begin() + static_cast<std::ptrdiff_t>(i));
        else gaps_.erase(gaps_.begin() + static_cast<std::ptrdiff_t>(i - peaks_.size()));
        continue;
      }
      // A gap below kGap or a peak above Vtol joins it.
      bool joined = false;
      for (std::size_t j = 1; j < n_; ++j)
        if (!((*tau)[j] - (*tau)[j - 1] >= kGap * (1.0 - 1e-12)) &&
            std::find(gaps_.begin(), gaps_.end(), j) == gaps_.end())
          gaps_.push_back(j), joined = true;
      if (joined) continue;
      // Met: V <= Vtol (1 + kMet) at every peak. The rounding floor of |E| is ~1e-15 absolute
      // (terms of modulus ~1), so Newton's solution leaves V / Vtol - 1 at up to ~1e-15 / Vtol:
      // 1.8e-12 measured at Vtol 0.003125 (the explorer's log box), where the 1e-12 this was
      // rejected one of two 1-ulp neighbours' optimum and so moved the design by 9e-4. 1e-10 is
      // a tenth of what the result is verified to (kAccept).
      constexpr double kMet = 1e-10;
      const Points after = constraint_points(p_, *tau);
      if (after.max_v <= p_.vtol * (1.0 + kMet)) return tau;
      for (const Peak& k : after.peaks)
        if (k.g > p_.vtol * p_.vtol * (1.0 + 2.0 * kMet)) {
          bool known = false;
          for (const Peak& q : peaks_) known = known || (q.edge == k.edge && std::abs(q.r - k.r) < 1e-6);
          if (!known) peaks_.push_back(k), joined = true;
        }
      if (!joined) return std::nullopt;
    }
    return std::nullopt;
  }

 private:
  std::size_t interior() const noexcept {
    std::size_t k = 0;
    for (const Peak& q : peaks_) k += q.edge == 0 ? 1 : 0;
    return k;
  }
  std::vector<double> times(const std::vector<double>& z) const {
    std::vector<double> tau(n_, 0.0);
    for (std::size_t j = 1; j < n_; ++j) tau[j] = z[j - 1];
    return tau;
  }
  // F at z (size N = m + k + a + b: times, interior ratios, peak multipliers, gap multipliers).
  // F at z, and its Jacobian into J (N x N, row-major) when J is not null. With e_k the terms of
  // E at r, d_k their exponents' rates (E = sum e_k, E_r = sum d_k e_k) and mu = zeta + i s:
  // dE/dtau_j (U3), d2E/dtau_j dtau_l = r^2 mu e_j ([j = l] mu - [l = n-1] zeta) - [j = n-1] r zeta
  // dE/dtau_l, dE_r/dtau_j = mu e_j (1 + r d_j) - [j = n-1] zeta (E + r E_r).
  void residual(const std::vector<double>& z, std::vector<double>& F, std::vector<double>* J = nullptr) {
    const std::size_t m = n_ - 1, k = interior(), a = peaks_.size(), N = z.size();
    std::vector<double>& tau = tau_;  // times(z), in scratch reused from call to call
    tau.assign(n_, 0.0);
    for (std::size_t j = 1; j < n_; ++j) tau[j] = z[j - 1];
    const double v2 = p_.vtol * p_.vtol, last = tau.back();
    const cplx mu{p_.zeta, p_.s};
    F.assign(N, 0.0);
    F[m - 1] = 1.0;
    if (J != nullptr) J->assign(N * N, 0.0);
    const auto at = [&](std::size_t row, std::size_t col) -> double& { return (*J)[row * N + col]; };
    e_.resize(n_), d_.resize(n_), dE_.resize(n_), dEr_.resize(n_);
    std::vector<cplx>&e = e_, &d = d_, &dE = dE_, &dEr = dEr_;
    for (std::size_t i = 0, ki = 0; i < a; ++i) {
      const bool inside = peaks_[i].edge == 0;
      const std::size_t rc = m + ki;  // the ratio's column (interior peaks)
      const double r = inside ? z[rc] : peaks_[i].r;
      const std::size_t li = m + k + i;
      const double lambda = z[li];
      cplx E = 0.0, Er = 0.0, Err = 0.0;
      for (std::size_t q = 0; q < n_; ++q) {
        d[q] = {p_.zeta * (tau[q] - last), p_.s * tau[q]};
        e[q] = (q % 2 == 0 ? 1.0 : -1.0) * exp_of(r * d[q]);
        E += e[q];
        Er += d[q] * e[q];
        Err += d[q] * d[q] * e[q];
      }
      for (std::size_t q = 1; q < n_; ++q) {  // index q: tau_q, column q - 1
        dE[q] = r * mu * e[q] - (q == n_ - 1 ? r * p_.zeta * E : 0.0);
        dEr[q] = mu * e[q] * (1.0 + r * d[q]) - (q == n_ - 1 ? p_.zeta * (E + r * Er) : 0.0);
      }
      for (std::size_t q = 1; q < n_; ++q) F[q - 1] += lambda * 2.0 * (std::conj(E) * dE[q]).real() / v2;
      F[li] = std::norm(E) / v2 - 1.0;
      if (inside) F[rc] = 2.0 * (std::conj(E) * Er).real() / v2;
      if (J != nullptr) {
        for (std::size_t q = 1; q < n_; ++q) {
          for (std::size_t l = 1; l < n_; ++l) {
            const cplx H = r * r * mu * e[q] * ((q == l ? mu : 0.0) - (l == n_ - 1 ? p_.zeta : 0.0)) -
                           (q == n_ - 1 ? r * p_.zeta * dE[l] : 0.0);
            at(q - 1, l - 1) += lambda * 2.0 * (std::conj(dE[l]) * dE[q] + std::conj(E) * H).real() / v2;
          }
          at(q - 1, li) = 2.0 * (std::conj(E) * dE[q]).real() / v2;
          at(li, q - 1) = at(q - 1, li);
          if (inside) {
            at(q - 1, rc) = lambda * 2.0 * (std::conj(Er) * dE[q] + std::conj(E) * dEr[q]).real() / v2;
            at(rc, q - 1) = 2.0 * (std::conj(dE[q]) * Er + std::conj(E) * dEr[q]).real() / v2;
          }
        }
        if (inside) {
          at(li, rc) = F[rc];
          at(rc, rc) = 2.0 * (std::norm(Er) + (std::conj(E) * Err).real()) / v2;
        }
      }
      ki += inside ? 1 : 0;
    }
    for (std::size_t i = 0; i < gaps_.size(); ++i) {
      const std::size_t j = gaps_[i], gi = m + k + a + i;  // h = kGap - tau_j + tau_{j-1}
      const double mult = z[gi];
      F[j - 1] -= mult;
      if (j > 1) F[j - 2] += mult;
      F[gi] = kGap - tau[j] + tau[j - 1];
      if (J != nullptr) {
        at(j - 1, gi) = at(gi, j - 1) = -1.0;
        if (j > 1) at(j - 2, gi) = at(gi, j - 2) = 1.0;
      }
    }
  }
  // The multipliers' start in z_: least squares of stationarity, (G G') y = -G e_{n-1}, G's rows
  // the constraints' gradients in the times (F's columns for them, as F is linear in y).
  void start_multipliers(std::size_t m, std::size_t k, std::vector<double>& F, std::vector<double>& Fp) {
    const std::size_t c = z_.size() - m - k;
    std::vector<double> G(c * m), GG(c * c), y(c);
    residual(z_, F);
    for (std::size_t i = 0; i < c; ++i) {
      std::vector<double> w = z_;
      w[m + k + i] = 1.0;
      residual(w, Fp);
      for (std::size_t j = 0; j < m; ++j) G[i * m + j] = Fp[j] - F[j];
    }
    for (std::size_t i = 0; i < c; ++i) {
      y[i] = -G[i * m + m - 1];
      for (std::size_t l = 0; l < c; ++l) {
        double s = 0.0;
        for (std::size_t j = 0; j < m; ++j) s += G[i * m + j] * G[l * m + j];
        GG[i * c + l] = s;
      }
    }
    if (detail::lu_solve(GG.data(), c, y.data(), c))
      for (std::size_t i = 0; i < c; ++i) z_[m + k + i] = y[i];
  }
  std::optional<std::vector<double>> newton(const std::vector<double>& start) {
    const std::size_t m = n_ - 1, k = interior(), a = peaks_.size(), N = m + k + a + gaps_.size();
    if (a + gaps_.size() == 0 || N > 64) return std::nullopt;
    z_.assign(N, 0.0);
    for (std::size_t j = 0; j < m; ++j) z_[j] = start[j + 1];
    for (std::size_t i = 0, ki = 0; i < a; ++i)
      if (peaks_[i].edge == 0) z_[m + ki++] = peaks_[i].r;
    std::vector<double> F, Fp, J(N * N), step, trial;
    start_multipliers(m, k, F, Fp);
    // Damped: a step is cut to kReach of the duration and halved until |F|^2 falls below the
    // largest of the last kWatch iterations' (non-monotone: the damped phase follows a curved
    // valley of |F|^2, where a strict decrease takes steps ~2^-8 of Newton's; 10 % fewer
    // iterations over the comparison cases, the optima the same to 1e-14), the first trial at
    // most twice the step the last iteration took (each halving from 1 cost a residual, 8 a
    // step), and a failure 12 halvings below the full step. Up to 600 steps:
    // a cap it nearly meets would make success, and so the design, turn on rounding (measured at 200).
    constexpr double kReach = 0.1;
    const double scale = start.back();
    bool done = false;
    double last = 1.0;  // the last step's alpha
    constexpr int kWatch = 4;
    double watched[kWatch] = {};  // |F|^2 of the last kWatch iterations
    for (int it = 0; it < 600 && !done; ++it) {
      residual(z_, F, &J);  // F as without J
      double size = 0.0;
      for (double f : F) size = std::max(size, std::abs(f));
      if (!std::isfinite(size)) return std::nullopt;
      step = F;
      if (!detail::lu_solve(J.data(), N, step.data(), N)) return std::nullopt;
      double moved = 0.0;
      for (std::size_t c = 0; c < m + k; ++c) moved = std::max(moved, std::abs(step[c]));
      if (!std::isfinite(moved)) return std::nullopt;
      const double full = std::min(1.0, kReach * scale / moved);
      double alpha = std::min(full, 2.0 * last);
      trial.resize(N);
      double now = 0.0;  // |F|^2, which Newton's direction descends
      for (double f : F) now += f * f;
      watched[it % kWatch] = now;
      const double bar = *std::max_element(watched, watched + kWatch);
      for (;;) {
        for (std::size_t c = 0; c < N; ++c) trial[c] = z_[c] - alpha * step[c];
        residual(trial, Fp);
        double next = 0.0;
        for (double f : Fp) next += f * f;
        if (next < (1.0 - 0.1 * alpha) * bar) break;
        if (alpha < 0x1p-11 * full) {
          if (size < 1e-10) {  // at the rounding floor
            done = true;
            break;
          }
          return std::nullopt;
        }
        alpha *= 0.5;
      }
      if (done) break;
      last = alpha;
      z_ = trial;
      done = alpha == 1.0 && moved <= 1e-14 * scale;
    }
    if (!done) return std::nullopt;
    std::vector<double> tau = times(z_);
    for (std::size_t i = 0, ki = 0; i < a; ++i)
      if (peaks_[i].edge == 0) {
        const double r = z_[m + ki++];
        if (!(r > p_.lo && r < p_.hi)) return std::nullopt;
      }
    return tau;
  }

  const Problem& p_;
  std::size_t n_;
  std::vector<Peak> peaks_;
  std::vector<std::size_t> gaps_;
  std::vector<double> z_;
  std::vector<double> tau_;  // residual()'s scratch
  std::vector<cplx> e_, d_, dE_, dEr_;
};

// (U0)-(U2): from each start (feasible; put on the lattice) kRaceSteps steps of descend toward
// Vtol (1 - kTighten) (1e-5: room for the lattice, whose steps move V by about 1e-6 of Vtol, so
// that an iterate that meets the aim meets Vtol; 1e-6 left a start that does not polish with no
// feasible iterate, measured), then Kkt from where they end. A start that does not polish there is
// carried on (kMaxSteps more at a penalty growing tenfold, exact once above the constraints'
// multipliers, polishing after each) only while its SLP iterate is shorter than the shortest
// polished optimum so far. Each start's optimum: its polished KKT point, else (not polished) the
// shortest iterate whose V <= Vtol (1 + kAccept / 10) at its constraint points (the start itself
// if none is shorter). The SLP's only job is to bring each start into its optimum's basin.
std::vector<std::vector<double>> optimize(const Problem& p, const std::vector<std::vector<double>>& starts) {
  constexpr double kTighten = 1e-5, kFirstPenalty = 50.0;
  constexpr int kRaceSteps = 30;
  Problem aim = p;
  aim.vtol = p.vtol * (1.0 - kTighten);
  const double limit = p.vtol * (1.0 + 0.1 * kAccept);
  const std::size_t count = starts.size();
  std::vector<std::vector<double>> best = starts, tau(count);
  std::vector<bool> polished(count, false);
  double shortest = INFINITY;  // the shortest polished optimum
  for (std::size_t i = 0; i < count; ++i) {
    tau[i] = starts[i];
    for (double& x : tau[i]) x = on_lattice(x);
    descend(aim, kFirstPenalty, limit, kRaceSteps, tau[i], best[i]);
    if (std::optional<std::vector<double>> t = Kkt(p, tau[i].size()).solve(tau[i])) {
      best[i] = std::move(*t);
      polished[i] = true;
      shortest = std::min(shortest, best[i].back());
    }
  }
  // A start whose race did not reach a polishable point is carried on only if it may still win.
  // In the starts' order (fewer impulses first: their KKT systems are the smaller), so that an
  // optimum found can rule out the rest.
  // Kkt is a function of its start: one the SLP did not move from (a higher penalty that took no
  // step; the last three often do not) fails again, and is not tried again.
  for (std::size_t i = 0; i < count; ++i) {
    if (polished[i] || !(tau[i].back() < shortest)) continue;
    std::vector<double> failed = tau[i];  // the race's end, which Kkt refused
    for (double penalty = kFirstPenalty; penalty <= 5e4; penalty *= 10.0) {
      descend(aim, penalty, limit, kMaxSteps, tau[i], best[i]);
      if (tau[i] == failed) continue;
      failed = tau[i];
      if (std::optional<std::vector<double>> t = Kkt(p, tau[i].size()).solve(tau[i])) {
        best[i] = std::move(*t);
        shortest = std::min(shortest, best[i].back());
        break;
      }
    }
  }
  return best;
}

// The mode r rad/s at zeta, for r in [1e-3, 20] (valid, so make() cannot refuse it).
Mode unit_mode(double r, double zeta) noexcept { return *Mode::make(r, zeta); }

// A screen for residual_vibration at the modes r wn, zeta along ratios r, r + h, r + 2h, ... (h
// fixed): the shaper's residual sum_j a_j e^{r d_j} / gain, d_j = wn (zeta (t_j - t_n) + i
// sqrt(1 - zeta^2) t_j), each term advanced by one complex multiply and re-anchored by an exp at
// the ratio the caller gives every kAnchor points, where residual_vibration takes an exp and a
// sincos per term and point. Its error against residual_vibration, for |a_j| / gain <= 1 (unity
// magnitude) and ratios up to 20: under (2 kAnchor + 8) eps per term from the recurrence, and
// 2 h |d_j| kAnchor eps from a caller's ratios that drift from r + i h by rounding, about 1e-12
// for 9 terms of t_n <= 20, so kScreen (1e-9) is a wide margin: a value further than that from a
// limit is on the same side of it as residual_vibration's, and only the others need
// residual_vibration.
class Screen {
 public:
  static constexpr int kAnchor = 32;
  static constexpr double kScreen = 1e-9;
  // |E|^2 at or under below(limit): V <= limit; over beyond(limit): V > limit.
  static double below(double limit) noexcept { return (limit - kScreen) * (limit - kScreen); }
  static double beyond(double limit) noexcept { return (limit + kScreen) * (limit + kScreen); }
  Screen(const Shaper& s, double wn, double zeta, double h) {
    const double tn = s.duration(), wd = std::sqrt(1.0 - zeta * zeta);
    for (const Impulse& i : s.impulses()) {
      d_.push_back({wn * zeta * (i.t - tn), wn * wd * i.t});
      a_.push_back(i.a / s.gain());
      ratio_.push_back(exp_of(h * d_.back()));
    }
    term_.resize(d_.size());
  }
  // |E|^2 at r, the anchor of the next kAnchor - 1 values (next()).
  double at(double r) {
    for (std::size_t j = 0; j < d_.size(); ++j) term_[j] = a_[j] * exp_of(r * d_[j]);
    return next();
  }
  // |E|^2 at the ratio h past the last one.
  double next() noexcept {
    cplx E = 0.0;
    for (std::size_t j = 0; j < d_.size(); ++j) {
      E += term_[j];
      term_[j] *= ratio_[j];
    }
    return std::norm(E);
  }

 private:
  std::vector<cplx> d_, ratio_, term_;
  std::vector<double> a_;
};

// The ratios [lo, hi] around r = 1 where the unit-mode shaper's V <= vtol: outward from r = 1 in
// steps of 1e-3 to the first sample above, then bisection to 1e-13. {0, 0} when V(1) > vtol.
// The walk's samples are screened (Screen): residual_vibration only within kScreen of the limit.
std::pair<double, double> covered(const Shaper& unit, double zeta, double vtol) {
  const double limit = vtol * (1.0 + kAccept);
  const auto above = [&](double r) { return !(residual_vibration(unit, unit_mode(r, zeta)) <= limit); };
  if (above(1.0)) return {0.0, 0.0};
  const double below = Screen::below(limit), beyond = Screen::beyond(limit);
  double edge[2] = {};
  for (int side = 0; side < 2; ++side) {
    const double step = side == 0 ? -1e-3 : 1e-3;
    Screen screen(unit, 1.0, zeta, step);
    const auto screened_above = [&](double r, int i) {
      const double v2 = i % Screen::kAnchor == 0 ? screen.at(r) : screen.next();
      if (v2 <= below) return false;
      if (v2 > beyond) return true;
      return above(r);  // near the limit, or NaN
    };
    double in = 1.0, out = 1.0 + step;
    for (int i = 0; !screened_above(out, i) && out > 1e-3 && out < 20.0; ++i) {
      in = out;
      out += step;
    }
    for (int i = 0; i < 60 && std::abs(out - in) > 1e-13; ++i) {
      const double mid = 0.5 * (in + out);
      (above(mid) ? out : in) = mid;
    }
    edge[side] = in;
  }
  return {edge[0], edge[1]};
}

// Each UM family at the unit mode and the ratios [lo, hi] around 1 where its V <= vtol (lo 0 for
// none); left out where it has no design.
struct Cover {
  std::vector<double> t;
  double lo, hi;
};

// The families' covers depend on zeta and vtol alone, not on the band: the box design's walk asks
// one (zeta, vtol) at up to ~9 bands in a row, and designing the five families took a third of its
// um_si time. So each thread keeps the last pair's (an exact match of the bits: the same values as
// computed again, so no design depends on what was asked before it); the firmware build
// (POSICAST_RT_ONLY) designs them every time. Returned by value (a few dozen doubles).
std::vector<Cover> covers(double zeta, double vtol) {
  struct Last {
    std::uint64_t zeta = 0, vtol = 0;
    bool valid = false;
    std::vector<Cover> covers;
  };
#if POSICAST_RT_ONLY
  Last last_alone;  // the firmware build keeps no thread-local state (its toolchain may have no TLS)
  Last& last = last_alone;
#else
  thread_local Last last;
#endif
  std::uint64_t z = 0, v = 0;  // the bits (memcpy: emscripten's libc++ has no std::bit_cast)
  std::memcpy(&z, &zeta, sizeof z);
  std::memcpy(&v, &vtol, sizeof v);
  if (last.valid && last.zeta == z && last.vtol == v) return last.covers;
  last.valid = false;
  last.covers.clear();
  const Mode unit = unit_mode(1.0, zeta);
  for (const ShaperType t : {ShaperType::um_zv, ShaperType::um_zvd, ShaperType::um_ei, ShaperType::um_two_hump_ei,
                             ShaperType::um_three_hump_ei}) {
    const Expected<Shaper> s = design_shaper(t, unit, ShaperDesign{.vtol = vtol});
    if (!s) continue;
    const auto [lo, hi] = covered(*s, zeta, vtol);
    Cover c{{}, lo, hi};
    for (const Impulse& i : s->impulses()) c.t.push_back(i.t);
    last.covers.push_back(std::move(c));
  }
  last.zeta = z, last.vtol = v, last.valid = true;
  return last.covers;
}

// Each UM family at the unit mode, placed so that its V <= vtol interval [lo, hi] covers the
// band with lo on band_low (the highest design frequency that does): normalized times
// tau_j = t_j lo / band_low. The families that cannot cover it are left out.
std::vector<std::vector<double>> covering_starts(const Problem& p) {
  std::vector<std::vector<double>> out;
  for (const Cover& c : covers(p.zeta, p.vtol)) {
    if (!(c.lo > 0.0) || c.hi / c.lo < p.hi / p.lo) continue;
    std::vector<double> tau;
    for (double t : c.t) tau.push_back(t * c.lo / p.lo);
    out.push_back(std::move(tau));
  }
  return out;
}

// The shaper of normalized times tau at the mode, if V <= vtol (1 + kAccept) on 4001 ratios of
// the band (residual_vibration, not this file's E).
std::optional<Shaper> verified(const Problem& p, const Mode& mode, const std::vector<double>& tau) {
  std::vector<Impulse> imp(tau.size());
  for (std::size_t j = 0; j < tau.size(); ++j) imp[j] = {tau[j] / mode.wn(), j % 2 == 0 ? 1.0 : -1.0};
  Expected<Shaper> s = Shaper::make(std::move(imp), ShaperType::um_si);
  if (!s) return std::nullopt;
  constexpr int kGrid = 4000;
  const double limit = p.vtol * (1.0 + kAccept), below = Screen::below(limit);
  Screen screen(*s, mode.wn(), p.zeta, (p.hi - p.lo) / kGrid);
  for (int i = 0; i <= kGrid; ++i) {
    const double r = p.lo + (p.hi - p.lo) * i / kGrid;
    const double v2 = i % Screen::kAnchor == 0 ? screen.at(r) : screen.next();
    if (v2 <= below) continue;  // residual_vibration's is <= limit too
    if (!(residual_vibration(*s, unit_mode(r * mode.wn(), p.zeta)) <= limit)) return std::nullopt;
  }
  return std::move(*s);
}
}  // namespace

Expected<Shaper> design_um_si(const Mode& mode, double vtol, double band_low, double band_high) {
  if (!(vtol > 0.0 && vtol < 1.0)) return {Status::bad_vtol, vtol};
  if (!valid_band(mode.wn(), band_low, band_high)) return {Status::bad_band, band_high};
  const double zeta = mode.zeta();
  const ShaperFamily& limits = *find_shaper_family(ShaperType::um_si);
  if (!(zeta <= limits.zeta_max)) return {Status::zeta_out_of_range, zeta};
  if (vtol < limits.vtol_min) return {Status::no_solution, vtol};
  const Problem p{zeta, std::sqrt(1.0 - zeta * zeta), vtol, band_low, band_high};
  // Every start and its optimum, the shortest first; the first that verifies is the design. The
  // durations are compared on a lattice of 1e-9 of the shortest start's, the earlier candidate
  // first on a tie: two starts that reach one optimum (to rounding) give the same design.
  std::vector<std::vector<double>> candidates = covering_starts(p);
  if (candidates.empty()) return {Status::no_solution, band_high};
  for (std::vector<double>& optimum : optimize(p, candidates)) candidates.push_back(std::move(optimum));
  double unit = INFINITY;
  for (const std::vector<double>& tau : candidates) unit = std::min(unit, 1e-9 * tau.back());
  const auto key = [unit](const std::vector<double>& tau) { return std::round(tau.back() / unit); };
  std::stable_sort(candidates.begin(), candidates.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  for (const std::vector<double>& tau : candidates)
    if (std::optional<Shaper> s = verified(p, mode, tau)) return std::move(*s);
  return {Status::no_solution, band_high};
}

}  // namespace posicast
