// The EI family and UM-ZV, solved from their defining constraints (rt/shaper_families.hpp;
// docs/theory.md, "The EI family and UM-ZV").
//
// Normalized units: tau = wn t, r = w/wn. For impulses (a_j, tau_j), j = 0..n-1, tau_0 = 0, the
// residual vector of rt/shaper.hpp at Mode(r wn, zeta) is
//   E(r) = sum_j a_j exp(r d_j),  d_j = zeta (tau_j - tau_{n-1}) + i sqrt(1 - zeta^2) tau_j,   (E)
// and V(r) = |E(r)| once sum_j a_j = 1. A family is a row of points at increasing r, zero, hump,
// zero, ..., zero, the middle one at r = 1:
//   zero:  Re E(r) = 0, Im E(r) = 0;   hump:  |E(r)| = Vtol, d|E|/dr = Re(conj(E) E_r)/|E| = 0.
// The r of the other points are unknowns with the amplitudes and the times, so with sum a_j = 1
// the system is square (2n - 1 + points - 1 unknowns, 1 + 2 points equations). Newton solves it
// with its analytic Jacobian, continued in zeta from Singhose's closed form at zeta = 0.
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "newton.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace {
using detail::Matrix;
using detail::Vector;
using cplx = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr std::size_t S = detail::kMaxUnknowns;
constexpr double kTol = 1e-12;   // Newton's residual
constexpr double kCheck = 1e-9;  // every constraint of the result
constexpr int kMaxIter = 12;
constexpr int kBudget = 200;

// n impulses; `points` zeros and humps alternating (odd index: hump), the middle one at r = 1.
struct Family {
  ShaperType type;
  std::size_t n;
  std::size_t points;
  std::size_t design() const noexcept { return points / 2; }
  std::size_t unknowns() const noexcept { return 2 * n - 1 + points - 1; }
  // x = [a_0..a_{n-1}, tau_1..tau_{n-1}, r of each point but the design one]
  std::size_t r_index(std::size_t p) const noexcept { return 2 * n - 1 + (p < design() ? p : p - 1); }
  double r(const Vector& x, std::size_t p) const noexcept { return p == design() ? 1.0 : x[r_index(p)]; }
  double tau(const Vector& x, std::size_t j) const noexcept { return j == 0 ? 0.0 : x[n + j - 1]; }
};
constexpr Family kEi{ShaperType::ei, 3, 3};
constexpr Family kTwoHump{ShaperType::two_hump_ei, 4, 5};
constexpr Family kThreeHump{ShaperType::three_hump_ei, 5, 7};

// E, E_r, E_rr at r, and (when dE is given) the gradients of E and E_r in the unknowns.
struct Residual {
  cplx E, Er, Err;
};
Residual residual(const Family& f, double zeta, const Vector& x, double r, cplx* dE, cplx* dEr) noexcept {
  const double s = std::sqrt(1.0 - zeta * zeta);
  const cplx mu{zeta, s};
  const std::size_t n = f.n;
  const double tn = f.tau(x, n - 1);
  Residual v{};
  cplx d[8], e[8];
  for (std::size_t j = 0; j < n; ++j) {
    const double tj = f.tau(x, j);
    d[j] = {zeta * (tj - tn), s * tj};
    e[j] = std::exp(r * d[j]);
    v.E += x[j] * e[j];
    v.Er += x[j] * d[j] * e[j];
    v.Err += x[j] * d[j] * d[j] * e[j];
  }
  if (dE == nullptr) return v;
  for (std::size_t k = 0; k < f.unknowns(); ++k) dE[k] = dEr[k] = 0.0;
  for (std::size_t j = 0; j < n; ++j) {  // amplitudes
    dE[j] = e[j];
    dEr[j] = d[j] * e[j];
  }
  for (std::size_t j = 1; j < n; ++j) {  // times: d d_j/d tau_k = mu [j = k] - zeta [k = n-1]
    dE[n + j - 1] = r * x[j] * mu * e[j];
    dEr[n + j - 1] = x[j] * mu * e[j] * (1.0 + r * d[j]);
  }
  dE[2 * n - 2] -= r * zeta * v.E;
  dEr[2 * n - 2] -= zeta * (v.E + r * v.Er);
  return v;
}

// F(x) and J(x) of the family's system at (zeta, vtol).
void ei_system(const Family& f, double zeta, double vtol, const Vector& x, Vector& F, Matrix& J) noexcept {
  const std::size_t N = f.unknowns();
  for (std::size_t k = 0; k < N * S; ++k) J[k] = 0.0;
  F[0] = -1.0;
  for (std::size_t j = 0; j < f.n; ++j) {
    F[0] += x[j];
    J[j] = 1.0;
  }
  cplx dE[S], dEr[S];
  for (std::size_t p = 0; p < f.points; ++p) {
    const double r = f.r(x, p);
    const Residual v = residual(f, zeta, x, r, dE, dEr);
    if (p != f.design()) {
      dE[f.r_index(p)] = v.Er;
      dEr[f.r_index(p)] = v.Err;
    }
    double* row1 = &J[(1 + 2 * p) * S];
    double* row2 = row1 + S;
    if (p % 2 == 0) {  // zero
      F[1 + 2 * p] = v.E.real();
      F[2 + 2 * p] = v.E.imag();
      for (std::size_t k = 0; k < N; ++k) {
        row1[k] = dE[k].real();
        row2[k] = dE[k].imag();
      }
    } else {  // hump
      const double m = std::abs(v.E);
      const double h = (std::conj(v.E) * v.Er).real() / m;
      F[1 + 2 * p] = m - vtol;
      F[2 + 2 * p] = h;
      for (std::size_t k = 0; k < N; ++k) {
        row1[k] = (std::conj(v.E) * dE[k]).real() / m;
        row2[k] = ((std::conj(dE[k]) * v.Er + std::conj(v.E) * dEr[k]).real() - h * row1[k]) / m;
      }
    }
  }
}

// Singhose's closed forms at zeta = 0 (tau_j = j pi), with the frequencies of their zeros and humps:
// ei:  (1+V)/4, (1-V)/2, (1+V)/4; V(r) = |2 a_0 cos(pi r) + a_1|.
// 2hump_ei: a_0 = a_3 = (3X^2 + 2X + 3V^2)/(16X), X = (V^2 (sqrt(1-V^2) + 1))^(1/3), a_1 = a_2 = 1/2 - a_0;
//   V(r) = |8 a_0 c^3 + (1 - 8 a_0) c|, c = cos(pi r/2): humps at c^2 = (8a_0 - 1)/(24 a_0), zeros at
//   c^2 = (8a_0 - 1)/(8 a_0).
// 3hump_ei: a_0 = a_4 = (1 + 3V + 2 sqrt(2V(V+1)))/16, a_1 = a_3 = (1-V)/4, a_2 = 1 - 2(a_0 + a_1);
//   V(r) = |4 a_0 c^2 + 2 a_1 c + a_2 - 2 a_0|, c = cos(pi r): side humps at c = -a_1/(4 a_0), zeros at
//   its roots.
Vector closed_form(const Family& f, double V) noexcept {
  Vector x{};
  double r[7] = {};
  if (f.n == 3) {
    const double a0 = (1.0 + V) / 4.0;
    x[0] = x[2] = a0;
    x[1] = (1.0 - V) / 2.0;
    r[0] = std::acos(-x[1] / (2.0 * a0)) / kPi;
  } else if (f.n == 4) {
    const double X = std::cbrt(V * V * (std::sqrt(1.0 - V * V) + 1.0));
    const double a0 = (3.0 * X * X + 2.0 * X + 3.0 * V * V) / (16.0 * X);
    x[0] = x[3] = a0;
    x[1] = x[2] = 0.5 - a0;
    r[0] = 2.0 / kPi * std::acos(std::sqrt((8.0 * a0 - 1.0) / (8.0 * a0)));
    r[1] = 2.0 / kPi * std::acos(std::sqrt((8.0 * a0 - 1.0) / (24.0 * a0)));
  } else {
    const double a0 = (1.0 + 3.0 * V + 2.0 * std::sqrt(2.0 * V * (V + 1.0))) / 16.0;
    const double a1 = (1.0 - V) / 4.0;
    const double a2 = 1.0 - 2.0 * (a0 + a1);
    x[0] = x[4] = a0;
    x[1] = x[3] = a1;
    x[2] = a2;
    const double disc = std::sqrt(a1 * a1 - 4.0 * a0 * (a2 - 2.0 * a0));
    r[0] = std::acos((-a1 + disc) / (4.0 * a0)) / kPi;
    r[1] = std::acos(-a1 / (4.0 * a0)) / kPi;
    r[2] = std::acos((-a1 - disc) / (4.0 * a0)) / kPi;
  }
  for (std::size_t j = 1; j < f.n; ++j) x[f.n + j - 1] = static_cast<double>(j) * kPi;
  const std::size_t d = f.design();
  for (std::size_t p = 0; p < d; ++p) {  // symmetric about r = 1
    x[f.r_index(p)] = r[p];
    x[f.r_index(f.points - 1 - p)] = 2.0 - r[p];
  }
  return x;
}

// The shape of a solution: amplitudes > 0, times and frequencies strictly increasing, humps
// local maxima of V.
bool ordered(const Family& f, double zeta, const Vector& x) noexcept {
  for (std::size_t j = 0; j < f.n; ++j)
    if (!(x[j] > 0.0)) return false;
  for (std::size_t j = 1; j < f.n; ++j)
    if (!(f.tau(x, j) > f.tau(x, j - 1))) return false;
  double last = 0.0;
  for (std::size_t p = 0; p < f.points; ++p) {
    const double r = f.r(x, p);
    if (!(r > last)) return false;
    last = r;
    if (p % 2 == 1) {
      const Residual v = residual(f, zeta, x, r, nullptr, nullptr);
      const double m = std::abs(v.E);
      const double h = (std::conj(v.E) * v.Er).real() / m;
      if (!(((std::conj(v.E) * v.Err).real() + std::norm(v.Er) - h * h) / m < 0.0)) return false;
    }
  }
  return true;
}

// The result, checked on the shaper itself: sum a = 1, every constraint to kCheck (V from the
// shaper's own times scaled back by wn), and V <= Vtol + kCheck on a grid between the outer zeros.
bool verified(const Family& f, const Shaper& shaper, double wn, double zeta, double vtol, const Vector& x) noexcept {
  const auto& imp = shaper.impulses();
  if (imp.size() != f.n) return false;
  Vector y{};
  double sum = -1.0;
  for (std::size_t j = 0; j < f.n; ++j) {
    y[j] = imp[j].a;
    sum += imp[j].a;
    if (j > 0) y[f.n + j - 1] = imp[j].t * wn;
  }
  if (!(std::abs(sum) <= kCheck)) return false;
  for (std::size_t p = 0; p < f.points; ++p) {
    const Residual v = residual(f, zeta, y, f.r(x, p), nullptr, nullptr);
    const double m = std::abs(v.E);
    if (p % 2 == 0 ? !(m <= kCheck)
                   : !(std::abs(m - vtol) <= kCheck && std::abs((std::conj(v.E) * v.Er).real() / m) <= kCheck))
      return false;
  }
  const double lo = f.r(x, 0), hi = f.r(x, f.points - 1);
  constexpr int kGrid = 256;
  for (int i = 1; i < kGrid; ++i) {
    const double r = lo + (hi - lo) * i / kGrid;
    if (!(std::abs(residual(f, zeta, y, r, nullptr, nullptr).E) <= vtol + kCheck)) return false;
  }
  return true;
}

Expected<Shaper> design(const Family& f, const Mode& mode, double vtol) {
  // Below vtol_min the zeros and humps merge (ZV-D^k) and Newton's reach shrinks.
  const ShaperFamily& limits = *find_shaper_family(f.type);
  if (!(vtol > 0.0 && vtol < 1.0)) return {Status::bad_vtol, vtol};
  const double zeta = mode.zeta();
  if (!(zeta <= limits.zeta_max)) return {Status::zeta_out_of_range, zeta};
  if (vtol < limits.vtol_min) return {Status::no_solution, vtol};
  Vector x = closed_form(f, vtol);
  const auto system = [&f, vtol](double z, const Vector& y, Vector& F, Matrix& J) { ei_system(f, z, vtol, y, F, J); };
  const auto valid = [&f](double z, const Vector& y) { return ordered(f, z, y); };
  if (!detail::continuation(system, valid, x, f.unknowns(), zeta, 0.05, 1e-3, 0.1, kTol, kMaxIter, 0.5, kBudget))
    return {Status::no_solution, vtol};
  std::vector<Impulse> imp(f.n);
  for (std::size_t j = 0; j < f.n; ++j) imp[j] = {f.tau(x, j) / mode.wn(), x[j]};
  Expected<Shaper> shaper = Shaper::make(std::move(imp), f.type);
  if (!shaper || !verified(f, *shaper, mode.wn(), zeta, vtol, x)) return {Status::no_solution, vtol};
  return shaper;
}

// UM-ZV: 1 - exp(mu tau_1) + exp(mu tau_2) = 0, mu = zeta + i sqrt(1 - zeta^2) (E at r = 1 times
// exp(zeta tau_2)); x = [tau_1, tau_2].
void um_zv_system(double zeta, const Vector& x, Vector& F, Matrix& J) noexcept {
  const cplx mu{zeta, std::sqrt(1.0 - zeta * zeta)};
  const cplx e1 = std::exp(mu * x[0]), e2 = std::exp(mu * x[1]);
  const cplx G = 1.0 - e1 + e2, G1 = -mu * e1, G2 = mu * e2;
  F[0] = G.real();
  F[1] = G.imag();
  J[0] = G1.real();
  J[1] = G2.real();
  J[S] = G1.imag();
  J[S + 1] = G2.imag();
}
}  // namespace

Expected<Shaper> design_ei(const Mode& mode, double vtol) { return design(kEi, mode, vtol); }
Expected<Shaper> design_two_hump_ei(const Mode& mode, double vtol) { return design(kTwoHump, mode, vtol); }
Expected<Shaper> design_three_hump_ei(const Mode& mode, double vtol) { return design(kThreeHump, mode, vtol); }

Expected<Shaper> design_um_zv(const Mode& mode) {
  const double zeta = mode.zeta();
  // t3 - t2 = 0.0057 T at 0.8 and -> 0 near 0.95 (rt/shaper_families.hpp)
  if (!(zeta <= find_shaper_family(ShaperType::um_zv)->zeta_max)) return {Status::zeta_out_of_range, zeta};
  Vector x{};
  x[0] = kPi / 3.0;  // T/6 and T/3 in tau = wn t
  x[1] = 2.0 * kPi / 3.0;
  const auto valid = [](double, const Vector& y) { return y[0] > 0.0 && y[1] > y[0]; };
  if (!detail::continuation(um_zv_system, valid, x, 2, zeta, 0.1, 1e-3, 0.1, kTol, kMaxIter, 0.5, kBudget))
    return {Status::zeta_out_of_range, zeta};
  return Shaper::make({{0.0, 1.0}, {x[0] / mode.wn(), -1.0}, {x[1] / mode.wn(), 1.0}}, ShaperType::um_zv);
}

}  // namespace posicast
