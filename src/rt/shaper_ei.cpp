// The EI family, the unity-magnitude families and SNA-ZVD, solved from their defining constraints
// (rt/shaper_families.hpp; docs/theory.md, "The EI family and UM-ZV" and "Unity-magnitude and
// specified-negative-amplitude shapers").
//
// Normalized units: tau = wn t, r = w/wn. For impulses (a_j, tau_j), j = 0..n-1, tau_0 = 0, the
// residual vector of rt/shaper.hpp at Mode(r wn, zeta) is
//   E(r) = sum_j a_j exp(r d_j),  d_j = zeta (tau_j - tau_{n-1}) + i sqrt(1 - zeta^2) tau_j,   (E)
// and V(r) = |E(r)| once sum_j a_j = 1. A family is a row of points at increasing r, zero, hump,
// zero, ..., zero, the middle one at r = 1:
//   zero:  Re E(r) = 0, Im E(r) = 0;   hump:  |E(r)| = Vtol, d|E|/dr = Re(conj(E) E_r)/|E| = 0;
//   double zero (ZVD, the only point): E = 0 and E_r = 0 at r = 1.
// The amplitudes are unknowns (positive, sum 1: the EI family) or given: +-1 alternating (unity
// magnitude) or 1, -N, N, -N, N (SNA). The r of the other points are unknowns with the times (and
// the free amplitudes), so the system is square. Newton solves it with its analytic Jacobian, at
// zeta = 0 from a closed form or a published solution (continued there in Vtol or N to the one
// asked for), then continued in zeta.
#include <cmath>
#include <complex>
#include <numbers>
#include <utility>
#include <vector>

#include "newton.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace {
using detail::kMaxUnknowns;
using detail::Matrix;
using detail::Vector;
using cplx = std::complex<double>;
using std::numbers::pi;
constexpr std::size_t kMaxImpulses = 9;
constexpr double kTol = 1e-12;   // Newton's residual
constexpr double kCheck = 1e-9;  // every constraint of the result
constexpr int kMaxIter = 12;
constexpr int kBudget = 200;

// How the amplitudes are found: unknowns (positive, sum 1), +-1 alternating, or 1, -N, N, -N, N.
enum class Amplitudes : unsigned char { free, unity, specified };

// n impulses; `points` zeros and humps alternating (odd index: hump), the middle one at r = 1, or
// (double_zero) one point where E and E_r vanish.
struct ZeroHumpFamily {
  ShaperType type;
  std::size_t n;
  std::size_t points;
  Amplitudes amplitudes = Amplitudes::free;
  bool double_zero = false;
  double negative = 1.0;  // N, for Amplitudes::specified
  std::size_t free_amplitudes() const noexcept { return amplitudes == Amplitudes::free ? n : 0; }
  std::size_t design() const noexcept { return points / 2; }
  bool humps() const noexcept { return points > 1; }
  std::size_t unknowns() const noexcept { return free_amplitudes() + n - 1 + points - 1; }
  // x = [a_0..a_{n-1} (free only), tau_1..tau_{n-1}, r of each point but the design one]
  std::size_t tau_index(std::size_t j) const noexcept { return free_amplitudes() + j - 1; }
  std::size_t r_index(std::size_t p) const noexcept { return free_amplitudes() + n - 1 + (p < design() ? p : p - 1); }
  double r(const Vector& x, std::size_t p) const noexcept { return p == design() ? 1.0 : x[r_index(p)]; }
  double tau(const Vector& x, std::size_t j) const noexcept { return j == 0 ? 0.0 : x[tau_index(j)]; }
  double a(const Vector& x, std::size_t j) const noexcept {
    switch (amplitudes) {
      case Amplitudes::free: return x[j];
      case Amplitudes::unity: return j % 2 == 0 ? 1.0 : -1.0;
      case Amplitudes::specified: return j == 0 ? 1.0 : j % 2 == 1 ? -negative : negative;
    }
    return 0.0;
  }
};
constexpr ZeroHumpFamily kEi{ShaperType::ei, 3, 3};
constexpr ZeroHumpFamily kTwoHump{ShaperType::two_hump_ei, 4, 5};
constexpr ZeroHumpFamily kThreeHump{ShaperType::three_hump_ei, 5, 7};
constexpr ZeroHumpFamily kUmZv{ShaperType::um_zv, 3, 1, Amplitudes::unity};
constexpr ZeroHumpFamily kUmZvd{ShaperType::um_zvd, 5, 1, Amplitudes::unity, true};
constexpr ZeroHumpFamily kUmEi{ShaperType::um_ei, 5, 3, Amplitudes::unity};
constexpr ZeroHumpFamily kUmTwoHump{ShaperType::um_two_hump_ei, 7, 5, Amplitudes::unity};
constexpr ZeroHumpFamily kUmThreeHump{ShaperType::um_three_hump_ei, 9, 7, Amplitudes::unity};
constexpr ZeroHumpFamily kSnaZvd{ShaperType::sna_zvd, 5, 1, Amplitudes::specified, true};

// E, E_r, E_rr at r, and (when dE is given) the gradients of E and E_r in the unknowns.
struct Residual {
  cplx E, Er, Err;
};
Residual residual(const ZeroHumpFamily& f, double zeta, const Vector& x, double r, cplx* dE, cplx* dEr) noexcept {
  const double s = std::sqrt(1.0 - zeta * zeta);
  const cplx mu{zeta, s};
  const std::size_t n = f.n;
  const double tn = f.tau(x, n - 1);
  Residual v{};
  cplx d[kMaxImpulses], e[kMaxImpulses];
  for (std::size_t j = 0; j < n; ++j) {
    const double tj = f.tau(x, j), aj = f.a(x, j);
    d[j] = {zeta * (tj - tn), s * tj};
    e[j] = std::exp(r * d[j]);
    v.E += aj * e[j];
    v.Er += aj * d[j] * e[j];
    v.Err += aj * d[j] * d[j] * e[j];
  }
  if (dE == nullptr) return v;
  for (std::size_t k = 0; k < f.unknowns(); ++k) dE[k] = dEr[k] = 0.0;
  for (std::size_t j = 0; j < f.free_amplitudes(); ++j) {  // amplitudes
    dE[j] = e[j];
    dEr[j] = d[j] * e[j];
  }
  for (std::size_t j = 1; j < n; ++j) {  // times: d d_j/d tau_k = mu [j = k] - zeta [k = n-1]
    const double aj = f.a(x, j);
    dE[f.tau_index(j)] = r * aj * mu * e[j];
    dEr[f.tau_index(j)] = aj * mu * e[j] * (1.0 + r * d[j]);
  }
  dE[f.tau_index(n - 1)] -= r * zeta * v.E;
  dEr[f.tau_index(n - 1)] -= zeta * (v.E + r * v.Er);
  return v;
}

// F(x) and J(x) of the family's system at (zeta, vtol): sum a = 1 (free amplitudes), then two rows
// per point (four for a double zero).
void system_at(const ZeroHumpFamily& f, double zeta, double vtol, const Vector& x, Vector& F, Matrix& J) noexcept {
  const std::size_t N = f.unknowns();
  for (std::size_t k = 0; k < N * kMaxUnknowns; ++k) J[k] = 0.0;
  std::size_t row = 0;
  if (f.amplitudes == Amplitudes::free) {
    F[0] = -1.0;
    for (std::size_t j = 0; j < f.n; ++j) {
      F[0] += x[j];
      J[j] = 1.0;
    }
    row = 1;
  }
  cplx dE[kMaxUnknowns], dEr[kMaxUnknowns];
  for (std::size_t p = 0; p < f.points; ++p, row += 2) {
    const double r = f.r(x, p);
    const Residual v = residual(f, zeta, x, r, dE, dEr);
    if (p != f.design()) {
      dE[f.r_index(p)] = v.Er;
      dEr[f.r_index(p)] = v.Err;
    }
    double* row1 = &J[row * kMaxUnknowns];
    double* row2 = row1 + kMaxUnknowns;
    if (p % 2 == 0) {  // zero
      F[row] = v.E.real();
      F[row + 1] = v.E.imag();
      for (std::size_t k = 0; k < N; ++k) {
        row1[k] = dE[k].real();
        row2[k] = dE[k].imag();
      }
      if (f.double_zero) {  // and its slope in r
        row += 2;
        F[row] = v.Er.real();
        F[row + 1] = v.Er.imag();
        double* row3 = &J[row * kMaxUnknowns];
        for (std::size_t k = 0; k < N; ++k) {
          row3[k] = dEr[k].real();
          row3[kMaxUnknowns + k] = dEr[k].imag();
        }
      }
    } else {  // hump
      const double m = std::abs(v.E);
      const double h = (std::conj(v.E) * v.Er).real() / m;
      F[row] = m - vtol;
      F[row + 1] = h;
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
Vector closed_form(const ZeroHumpFamily& f, double V) noexcept {
  Vector x{};
  double r[7] = {};
  if (f.n == 3) {
    const double a0 = (1.0 + V) / 4.0;
    x[0] = x[2] = a0;
    x[1] = (1.0 - V) / 2.0;
    r[0] = std::acos(-x[1] / (2.0 * a0)) / pi;
  } else if (f.n == 4) {
    const double X = std::cbrt(V * V * (std::sqrt(1.0 - V * V) + 1.0));
    const double a0 = (3.0 * X * X + 2.0 * X + 3.0 * V * V) / (16.0 * X);
    x[0] = x[3] = a0;
    x[1] = x[2] = 0.5 - a0;
    r[0] = 2.0 / pi * std::acos(std::sqrt((8.0 * a0 - 1.0) / (8.0 * a0)));
    r[1] = 2.0 / pi * std::acos(std::sqrt((8.0 * a0 - 1.0) / (24.0 * a0)));
  } else {
    const double a0 = (1.0 + 3.0 * V + 2.0 * std::sqrt(2.0 * V * (V + 1.0))) / 16.0;
    const double a1 = (1.0 - V) / 4.0;
    const double a2 = 1.0 - 2.0 * (a0 + a1);
    x[0] = x[4] = a0;
    x[1] = x[3] = a1;
    x[2] = a2;
    const double disc = std::sqrt(a1 * a1 - 4.0 * a0 * (a2 - 2.0 * a0));
    r[0] = std::acos((-a1 + disc) / (4.0 * a0)) / pi;
    r[1] = std::acos(-a1 / (4.0 * a0)) / pi;
    r[2] = std::acos((-a1 - disc) / (4.0 * a0)) / pi;
  }
  for (std::size_t j = 1; j < f.n; ++j) x[f.tau_index(j)] = static_cast<double>(j) * pi;
  const std::size_t d = f.design();
  for (std::size_t p = 0; p < d; ++p) {  // symmetric about r = 1
    x[f.r_index(p)] = r[p];
    x[f.r_index(f.points - 1 - p)] = 2.0 - r[p];
  }
  return x;
}

// The starts of the unity-magnitude families at zeta = 0 (times in units of the period T, then the
// r of the points but the design one), and the Vtol they are for: UM-ZV exactly (T/6, T/3); UM-ZVD
// and UM-EI, 2-hump and 3-hump EI at Vtol = 0.05 from Singhose's published solutions (the zeta^0
// terms of the fits in Vaughan's input-shaping toolbox, to ~1e-4), with the zeros and humps of
// their V read off a grid of step 1e-3. Newton refines each at zeta = 0 before anything else.
struct Start {
  double vtol;
  double t[kMaxImpulses - 1];
  double r[6];
};
Start published(ShaperType type) noexcept {
  switch (type) {
    case ShaperType::um_zvd: return {0.0, {0.08945, 0.36613, 0.64277, 0.73228}, {}};
    case ShaperType::um_ei: return {0.05, {0.09374, 0.36798, 0.64256, 0.73664}, {0.873, 1.12}};
    case ShaperType::um_two_hump_ei:
      return {0.05, {0.059696, 0.40067, 0.59292, 0.78516, 1.1264, 1.1864}, {0.704, 0.836, 1.155, 1.267}};
    case ShaperType::um_three_hump_ei:
      return {0.05,
              {0.042745, 0.42418, 0.56353, 0.83047, 1.0976, 1.2371, 1.6189, 1.6619},
              {0.573, 0.688, 0.839, 1.156, 1.287, 1.377}};
    default: return {0.0, {1.0 / 6.0, 1.0 / 3.0}, {}};  // um_zv (and sna_zvd starts from um_zvd)
  }
}
Vector start_of(const ZeroHumpFamily& f, const Start& s) noexcept {
  Vector x{};
  for (std::size_t j = 1; j < f.n; ++j) x[f.tau_index(j)] = 2.0 * pi * s.t[j - 1];
  for (std::size_t p = 0, k = 0; p < f.points; ++p)
    if (p != f.design()) x[f.r_index(p)] = s.r[k++];
  return x;
}

// The shape of a solution: amplitudes > 0 (free ones), times and frequencies strictly increasing,
// humps local maxima of V.
bool ordered(const ZeroHumpFamily& f, double zeta, const Vector& x) noexcept {
  for (std::size_t j = 0; j < f.free_amplitudes(); ++j)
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

// The result, checked on the shaper itself: its amplitudes (the family's, sum 1), every constraint
// to kCheck (V from the shaper's own times scaled back by wn), and V <= Vtol + kCheck on a grid
// between the outer zeros.
bool verified(const ZeroHumpFamily& f, const Shaper& shaper, double wn, double zeta, double vtol,
              const Vector& x) noexcept {
  const auto& imp = shaper.impulses();
  if (imp.size() != f.n) return false;
  Vector y{};
  double sum = -1.0;
  for (std::size_t j = 0; j < f.n; ++j) {
    if (f.amplitudes == Amplitudes::free) y[j] = imp[j].a;
    if (j > 0) y[f.tau_index(j)] = imp[j].t * wn;
  }
  for (std::size_t j = 0; j < f.n; ++j) {
    if (imp[j].a != f.a(y, j)) return false;
    sum += imp[j].a;
  }
  if (!(std::abs(sum) <= kCheck)) return false;
  for (std::size_t p = 0; p < f.points; ++p) {
    const Residual v = residual(f, zeta, y, f.r(x, p), nullptr, nullptr);
    const double m = std::abs(v.E);
    if (p % 2 == 0 ? !(m <= kCheck) || (f.double_zero && !(std::abs(v.Er) <= kCheck))
                   : !(std::abs(m - vtol) <= kCheck && std::abs((std::conj(v.E) * v.Er).real() / m) <= kCheck))
      return false;
  }
  if (!f.humps()) return true;
  const double lo = f.r(x, 0), hi = f.r(x, f.points - 1);
  constexpr int kGrid = 256;
  for (int i = 1; i < kGrid; ++i) {
    const double r = lo + (hi - lo) * i / kGrid;
    if (!(std::abs(residual(f, zeta, y, r, nullptr, nullptr).E) <= vtol + kCheck)) return false;
  }
  return true;
}

// Up to two more Newton steps past kTol, each kept only if it lowers max |F| (to rounding, ~1e-16,
// rather than the 1e-12 the continuation stops at).
template <class System>
void polish(const System& system, double zeta, Vector& x, std::size_t n) noexcept {
  Vector F{}, G{};
  Matrix J{}, unused{};
  for (int step = 0; step < 2; ++step) {
    system(zeta, x, F, J);
    const double before = detail::max_abs(F, n);
    Vector dx = F;
    if (!detail::lu_solve(J, dx, n)) return;
    Vector y = x;
    for (std::size_t i = 0; i < n; ++i) y[i] -= dx[i];
    system(zeta, y, G, unused);
    if (!(detail::max_abs(G, n) < before)) return;
    x = y;
  }
}

// Carries x, a solution at zeta = 0 for the parameter `from` (Vtol, or N for SNA), to `to` there.
bool at_zeta_zero(ZeroHumpFamily& f, double vtol, double from, double to, Vector& x) noexcept {
  const double sign = to >= from ? 1.0 : -1.0;
  const bool specified = f.amplitudes == Amplitudes::specified;
  const auto system = [&f, vtol, from, sign, specified](double s, const Vector& y, Vector& F, Matrix& J) {
    ZeroHumpFamily g = f;
    if (specified) g.negative = from + sign * s;
    system_at(g, 0.0, specified ? vtol : from + sign * s, y, F, J);
  };
  const auto valid = [&f](double, const Vector& y) { return ordered(f, 0.0, y); };
  return detail::continuation(system, valid, x, f.unknowns(), std::abs(to - from), 0.02, 1e-4, 0.1, kTol, kMaxIter, 0.5,
                              kBudget);
}

// The family's shaper at the mode (N in f.negative for SNA); `fail` is the Status of a path that
// does not reach it.
Expected<Shaper> design(ZeroHumpFamily f, const Mode& mode, double vtol, Status fail) {
  // Below vtol_min the zeros and humps merge (ZV-D^k) and Newton's reach shrinks.
  const ShaperFamily& limits = *find_shaper_family(f.type);
  if (f.humps() && !(vtol > 0.0 && vtol < 1.0)) return {Status::bad_vtol, vtol};
  const double zeta = mode.zeta();
  if (!(zeta <= limits.zeta_max)) return {Status::zeta_out_of_range, zeta};
  if (f.humps() && vtol < limits.vtol_min) return {Status::no_solution, vtol};
  const double blamed = fail == Status::zeta_out_of_range       ? zeta
                        : f.amplitudes == Amplitudes::specified ? f.negative
                                                                : vtol;
  Vector x{};
  if (f.amplitudes == Amplitudes::free) {
    x = closed_form(f, vtol);
  } else {
    const Start s = published(f.amplitudes == Amplitudes::specified ? ShaperType::um_zvd : f.type);
    x = start_of(f, s);
    const double target = f.amplitudes == Amplitudes::specified ? f.negative : vtol;
    const double from = f.amplitudes == Amplitudes::specified ? 1.0 : s.vtol;
    if (f.amplitudes == Amplitudes::specified) f.negative = from;
    if (!at_zeta_zero(f, vtol, from, f.humps() || f.amplitudes == Amplitudes::specified ? target : from, x))
      return {fail, blamed};
    if (f.amplitudes == Amplitudes::specified) f.negative = target;
  }
  const auto system = [&f, vtol](double z, const Vector& y, Vector& F, Matrix& J) { system_at(f, z, vtol, y, F, J); };
  const auto valid = [&f](double z, const Vector& y) { return ordered(f, z, y); };
  if (!detail::continuation(system, valid, x, f.unknowns(), zeta, 0.05, 1e-3, 0.1, kTol, kMaxIter, 0.5, kBudget))
    return {fail, blamed};
  polish(system, zeta, x, f.unknowns());
  std::vector<Impulse> imp(f.n);
  for (std::size_t j = 0; j < f.n; ++j) imp[j] = {f.tau(x, j) / mode.wn(), f.a(x, j)};
  Expected<Shaper> shaper = Shaper::make(std::move(imp), f.type);
  if (!shaper || !verified(f, *shaper, mode.wn(), zeta, vtol, x)) return {fail, blamed};
  return shaper;
}
}  // namespace

Expected<Shaper> design_ei(const Mode& mode, double vtol) { return design(kEi, mode, vtol, Status::no_solution); }
Expected<Shaper> design_two_hump_ei(const Mode& mode, double vtol) {
  return design(kTwoHump, mode, vtol, Status::no_solution);
}
Expected<Shaper> design_three_hump_ei(const Mode& mode, double vtol) {
  return design(kThreeHump, mode, vtol, Status::no_solution);
}
// t3 - t2 = 0.0057 T at zeta 0.8 and -> 0 near 0.95 (rt/shaper_families.hpp)
Expected<Shaper> design_um_zv(const Mode& mode) { return design(kUmZv, mode, 0.0, Status::zeta_out_of_range); }
Expected<Shaper> design_um_zvd(const Mode& mode) { return design(kUmZvd, mode, 0.0, Status::no_solution); }
Expected<Shaper> design_um_ei(const Mode& mode, double vtol) { return design(kUmEi, mode, vtol, Status::no_solution); }
Expected<Shaper> design_um_two_hump_ei(const Mode& mode, double vtol) {
  return design(kUmTwoHump, mode, vtol, Status::no_solution);
}
Expected<Shaper> design_um_three_hump_ei(const Mode& mode, double vtol) {
  return design(kUmThreeHump, mode, vtol, Status::no_solution);
}
Expected<Shaper> design_sna_zvd(const Mode& mode, double negative) {
  if (!(negative >= sna_negative_min && negative <= sna_negative_max)) return {Status::bad_impulse, negative};
  ZeroHumpFamily f = kSnaZvd;
  f.negative = negative;
  return design(f, mode, 0.0, Status::no_solution);
}

}  // namespace posicast
