#include "box_signal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "posicast/rt/detail/phasor.hpp"
#include "posicast/rt/detail/unrolled.hpp"  // POSICAST_INLINE_LAMBDA

// The sums over the knots run in four lanes (detail::Lanes4, the same bits on any x86 and in the
// browser); on x86 the hot ones are also compiled for AVX2 and chosen at run time (no FMA: the
// clones round as the default build does).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define POSICAST_BOX_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define POSICAST_BOX_CLONES
#endif

namespace posicast::box {

using detail::Lanes4;

namespace {
// 1 / z without libgcc's general complex division (__divdc3: its scaling guards against overflow
// that |z| = wn in [1e-9, 1e9] cannot reach).
std::complex<double> inverse(std::complex<double> z) noexcept { return std::conj(z) / std::norm(z); }

// Scratch reused by one thread's worst_over_plant calls (hundreds of thousands in a box design).
struct Workspace {
  std::vector<double> values, phasors;
  std::vector<std::pair<double, std::pair<int, int>>> peaks;
};
Workspace& workspace() {
  thread_local Workspace w;
  return w;
}
}  // namespace

Signal signal_of(const PiecewiseLinear& y) {
  Signal s;
  s.tf = y.settle_time();
  const std::vector<Knot>& k = y.knots();
  s.tau.reserve(k.size() + 3), s.jump.reserve(k.size() + 3), s.dslope.reserve(k.size() + 3);
  double prev_t = 0.0, prev_y = 0.0, slope_in = 0.0;
  bool first = true;
  for (std::size_t i = 0; i < k.size();) {
    std::size_t j = i;
    while (j + 1 < k.size() && k[j + 1].t == k[i].t) ++j;  // a jump: two knots at one time
    const double t = k[i].t, left = first ? 0.0 : k[i].y, right = k[j].y;
    if (!first && t > prev_t) slope_in = (left - prev_y) / (t - prev_t);
    double slope_out = 0.0;
    if (j + 1 < k.size()) slope_out = (k[j + 1].y - right) / (k[j + 1].t - t);
    const double a = s.tf - t;
    if (t <= s.tf) s.tau.push_back(t - s.tf), s.jump.push_back(right - left), s.dslope.push_back(slope_in - slope_out);
    s.m2 += std::abs(right - left) * a * a;
    s.m1 += std::abs(right - left) * a;
    if (j + 1 < k.size()) {  // the ramp to the next knot: |slope| times the integrals of (t_f - t)^n
      const double b = s.tf - k[j + 1].t, m = std::abs(slope_out);
      s.m2 += m * (a * a * a - b * b * b) / 3.0;
      s.m1 += m * (a * a - b * b) / 2.0;
    }
    prev_t = t, prev_y = right, slope_in = slope_out, first = false;
    i = j + 1;
  }
  s.count = s.tau.size();
  const std::size_t padded = (s.count + 3) / 4 * 4;
  s.tau.resize(padded), s.jump.resize(padded), s.dslope.resize(padded);
  return s;
}

POSICAST_BOX_CLONES
std::complex<double> r_of(const Signal& s, double wn, double zeta) noexcept {
  const double wd = wn * std::sqrt(1.0 - zeta * zeta), sigma = wn * zeta;
  Lanes4 jr{}, ji{}, dr{}, di{};  // sum_k jump_k e^{lambda tau_k}, sum_k dslope_k e^{lambda tau_k}
  for (std::size_t k = 0; k < s.tau.size(); k += 4) {
    Lanes4 t, j, d, er, ei;
    detail::load4(t, &s.tau[k]), detail::load4(j, &s.jump[k]), detail::load4(d, &s.dslope[k]);
    detail::phasor4(t, sigma, wd, er, ei);
    jr += j * er, ji += j * ei, dr += d * er, di += d * ei;
  }
  const std::complex<double> a(detail::sum4(jr), detail::sum4(ji)), b(detail::sum4(dr), detail::sum4(di));
  return a + b * inverse(std::complex<double>(sigma, wd));
}

namespace {
// R and its first two derivatives in lambda (Newton's steps of the refinement):
// R = S_J0 + S_D0 / lambda, R' = S_J1 + S_D1 / lambda - S_D0 / lambda^2,
// R'' = S_J2 + S_D2 / lambda - 2 S_D1 / lambda^2 + 2 S_D0 / lambda^3, S_Xn = sum X_k tau_k^n e^{lambda tau_k}.
struct RWithDerivatives {
  std::complex<double> r, d1, d2;
};
POSICAST_BOX_CLONES
RWithDerivatives r_with_derivatives(const Signal& s, std::complex<double> lambda) noexcept {
  Lanes4 sum[12] = {};  // S_J0, S_J1, S_J2, S_D0, S_D1, S_D2: real and imaginary parts
  for (std::size_t k = 0; k < s.tau.size(); k += 4) {
    Lanes4 t, j, d, pr, pi;
    detail::load4(t, &s.tau[k]), detail::load4(j, &s.jump[k]), detail::load4(d, &s.dslope[k]);
    detail::phasor4(t, lambda.real(), lambda.imag(), pr, pi);
    const Lanes4 t2 = t * t;
    const Lanes4 jr = j * pr, ji = j * pi, dr = d * pr, di = d * pi;
    sum[0] += jr, sum[1] += ji, sum[2] += t * jr, sum[3] += t * ji, sum[4] += t2 * jr, sum[5] += t2 * ji;
    sum[6] += dr, sum[7] += di, sum[8] += t * dr, sum[9] += t * di, sum[10] += t2 * dr, sum[11] += t2 * di;
  }
  const auto at = [&](int i) { return std::complex<double>(detail::sum4(sum[i]), detail::sum4(sum[i + 1])); };
  const std::complex<double> j0 = at(0), j1 = at(2), j2 = at(4), d0 = at(6), d1 = at(8), d2 = at(10);
  const std::complex<double> il = inverse(lambda), il2 = il * il;
  return {j0 + il * d0, j1 + il * d1 - il2 * d0, j2 + il * d2 - 2.0 * il2 * d1 + 2.0 * il2 * il * d0};
}

// lambda = wn (zeta + i sqrt(1 - zeta^2)) along one axis of the box at a point, with its first two
// derivatives along that axis.
struct LambdaOnAxis {
  std::complex<double> l, d1, d2;
};
LambdaOnAxis lambda_on_axis(double wn, double zeta, bool along_zeta) noexcept {
  const double c = std::sqrt(1.0 - zeta * zeta);
  const std::complex<double> mu(zeta, c);
  if (!along_zeta) return {wn * mu, mu, 0.0};
  return {wn * mu, wn * std::complex<double>(1.0, -zeta / c), wn * std::complex<double>(0.0, -1.0 / (c * c * c))};
}

// The largest |R| along one axis in [lo, hi] from x0: safeguarded Newton on d|R|^2/dx = 0 (the
// bracket kept by the derivative's sign, a bisection where Newton leaves it or |R|^2 is not concave,
// an end tried where the slope points out of the bracket). Returns the best point evaluated.
double refine_axis(const Signal& s, double wn, double zeta, bool along_zeta, double lo, double hi, double x0) {
  double a = lo, b = hi, x = std::clamp(x0, lo, hi), best_x = x, best_f = -1.0;
  const double tol = 1e-12 * std::max(hi - lo, 1e-300);
  bool tried_end = false;
  for (int it = 0; it < 60 && b - a > tol; ++it) {
    const LambdaOnAxis l = lambda_on_axis(along_zeta ? wn : x, along_zeta ? x : zeta, along_zeta);
    const RWithDerivatives r = r_with_derivatives(s, l.l);
    const std::complex<double> rx = r.d1 * l.d1, rxx = r.d2 * l.d1 * l.d1 + r.d1 * l.d2;
    const double f = std::norm(r.r), f1 = 2.0 * std::real(std::conj(r.r) * rx);
    const double f2 = 2.0 * (std::norm(rx) + std::real(std::conj(r.r) * rxx));
    if (f > best_f) best_f = f, best_x = x;
    if (f1 > 0.0) a = x;
    else if (f1 < 0.0) b = x;
    else break;
    double next = f2 < 0.0 ? x - f1 / f2 : (f1 > 0.0 ? b : a);
    if (!(next > a && next < b)) {
      const double end = f1 > 0.0 ? hi : lo;
      if (!tried_end && (end == b || end == a) && x != end) next = end, tried_end = true;
      else next = 0.5 * (a + b);
    }
    if (std::abs(next - x) <= tol) break;
    x = next;
  }
  return best_x;
}

struct Axis {
  double lo, h;
  int n;  // points lo + i h, i < n (n = 1: the known value)
  double at(int i) const noexcept { return lo + h * i; }
};

// n points over the interval at most `step` apart (at least 2 unless known), at most `cap`.
Axis axis(Interval v, double step, int cap) {
  if (v.known()) return {v.lo, 0.0, 1};
  const int n = static_cast<int>(std::clamp(std::ceil((v.hi - v.lo) / step), 1.0, double(cap - 1))) + 1;
  return {v.lo, (v.hi - v.lo) / (n - 1), n};
}

struct Grid {
  Axis w, z;
};

Grid grid_for(const Signal& s, Interval wn, Interval zeta, BoxSearch search, double certify_to) {
  const double tf = std::max(s.tf, 1e-9 / wn.hi);
  const double phase = search == BoxSearch::coarse ? 0.5 : 0.125;  // rad of R's phase per step, about
  double hw = phase / tf, hz = phase / (wn.hi * tf);
  const int cap = search == BoxSearch::coarse ? 400 : 20000;
  if (search == BoxSearch::certified) {  // (h_w^2 M_w + h_z^2 M_z) / 8 <= certify_to
    const double c = 1.0 - zeta.hi * zeta.hi;
    const double mz = wn.hi * wn.hi * s.m2 / c + wn.hi * s.m1 / (c * std::sqrt(c));
    if (s.m2 > 0.0) hw = std::min(hw, std::sqrt(4.0 * certify_to / s.m2));
    if (mz > 0.0) hz = std::min(hz, std::sqrt(4.0 * certify_to / mz));
  }
  return {axis(wn, hw, cap), axis(zeta, hz, search == BoxSearch::coarse ? 16 : 400)};
}

// |R| at every grid point, rows of zeta, wn fastest. Along a row the phasors e^{lambda tau_k} are
// advanced by e^{h_w mu tau_k} (mu = zeta + i sqrt(1 - zeta^2)): one complex multiply per knot and
// point where r_of takes an exp and a sincos. Each phasor is recomputed every kAnchor points, so
// the recurrence's rounding stays below (4 kAnchor + 8 + n) eps sum_k |coefficient_k| (|phasor|
// <= 1, each multiply adding at most ~3 eps to it, the kernel's phasors within 1.2 eps; n for the
// sums, n / 4 terms in each lane and two to join the lanes): returned, for the certified bound.
POSICAST_BOX_CLONES
double grid_magnitudes(const Signal& s, const Grid& g, std::vector<double>& v) {
  constexpr int kAnchor = 32;
  const std::size_t n = s.tau.size();
  std::vector<double>& scratch = workspace().phasors;
  scratch.resize(4 * n);
  double *er = scratch.data(), *ei = er + n, *qr = ei + n, *qi = qr + n;
  const auto phasors = [&](double sigma, double wd, double* re, double* im) POSICAST_INLINE_LAMBDA {
    for (std::size_t k = 0; k < n; k += 4) {
      Lanes4 t, pr, pi;
      detail::load4(t, &s.tau[k]);
      detail::phasor4(t, sigma, wd, pr, pi);
      detail::store4(re + k, pr), detail::store4(im + k, pi);
    }
  };
  for (int j = 0; j < g.z.n; ++j) {
    const double z = g.z.at(j), c = std::sqrt(1.0 - z * z);
    phasors(g.w.h * z, g.w.h * c, qr, qi);
    for (int i = 0; i < g.w.n; ++i) {
      const double w = g.w.at(i);
      if (i % kAnchor == 0) phasors(w * z, w * c, er, ei);
      Lanes4 ar{}, ai{}, br{}, bi{};
      for (std::size_t k = 0; k < n; k += 4) {
        Lanes4 pr, pi, ur, ui, jk, dk;
        detail::load4(pr, er + k), detail::load4(pi, ei + k), detail::load4(ur, qr + k), detail::load4(ui, qi + k);
        detail::load4(jk, &s.jump[k]), detail::load4(dk, &s.dslope[k]);
        ar += jk * pr, ai += jk * pi, br += dk * pr, bi += dk * pi;
        detail::store4(er + k, pr * ur - pi * ui), detail::store4(ei + k, pr * ui + pi * ur);
      }
      // R = A + B / (w mu), 1 / mu = conj(mu).
      const double bre = detail::sum4(br), bim = detail::sum4(bi);
      const double re = detail::sum4(ar) + (bre * z + bim * c) / w, im = detail::sum4(ai) + (bim * z - bre * c) / w;
      v[static_cast<std::size_t>(j) * g.w.n + i] = std::sqrt(re * re + im * im);
    }
  }
  double coefficients = 0.0;  // |jump| + |dslope| / |lambda|, |lambda| >= the lowest wn
  for (std::size_t k = 0; k < s.count; ++k) coefficients += std::abs(s.jump[k]) + std::abs(s.dslope[k]) / g.w.lo;
  return (4.0 * kAnchor + 8.0 + static_cast<double>(n)) * std::numeric_limits<double>::epsilon() * coefficients;
}
}  // namespace

double plant_cost(const Signal& s, Interval wn, Interval zeta, BoxSearch search, double certify_to) {
  const Grid g = grid_for(s, wn, zeta, search, certify_to);
  return double(g.w.n) * g.z.n * static_cast<double>(std::max<std::size_t>(1, s.count));
}

PlantWorst worst_over_plant(const Signal& s, Interval wn, Interval zeta, BoxSearch search, double certify_to, Cut cut,
                            double scale, double floor, double sway_floor) {
  const Grid g = grid_for(s, wn, zeta, search, certify_to);
  std::vector<double>& v = workspace().values;
  v.resize(static_cast<std::size_t>(g.w.n) * g.z.n);
  PlantWorst out;
  out.wn = wn.lo, out.zeta = zeta.lo;  // where a worst of 0 is (the grid's first point), not (0, 0) outside the box
  const auto at = [&](int i, int j) -> double& { return v[static_cast<std::size_t>(j) * g.w.n + i]; };
  const auto note = [&](double w, double z, double r) {
    out.sway = std::max(out.sway, r / (w * std::sqrt(1.0 - z * z)));
    if (r > out.value) out.value = r, out.wn = w, out.zeta = z;
  };
  const double rounding = grid_magnitudes(s, g, v);
  for (int j = 0; j < g.z.n; ++j)
    for (int i = 0; i < g.w.n; ++i) note(g.w.at(i), g.z.at(j), at(i, j));
  const double c = 1.0 - zeta.hi * zeta.hi;
  const double mz = wn.hi * wn.hi * s.m2 / c + wn.hi * s.m1 / (c * std::sqrt(c));
  out.bound = out.value + rounding + (g.w.h * g.w.h * s.m2 + g.z.h * g.z.h * mz) / 8.0;
  if (cut.loses(out.value / scale)) return out;
  if (const double reach = out.bound + rounding;
      reach < floor && reach / (wn.lo * std::sqrt(c)) * (1.0 + 1e-12) < sway_floor)
    return out.reach = reach, out;
  // The largest local maxima in wn (each row), refined in wn, then zeta, then wn again.
  std::vector<std::pair<double, std::pair<int, int>>>& peaks = workspace().peaks;
  peaks.clear();
  for (int j = 0; j < g.z.n; ++j)
    for (int i = 0; i < g.w.n; ++i)
      if ((i == 0 || at(i, j) >= at(i - 1, j)) && (i + 1 == g.w.n || at(i, j) >= at(i + 1, j)))
        peaks.push_back({at(i, j), {i, j}});
  const std::size_t keep = search == BoxSearch::coarse ? 1 : 4;
  std::partial_sort(peaks.begin(), peaks.begin() + static_cast<long>(std::min(keep, peaks.size())), peaks.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t p = 0; p < std::min(keep, peaks.size()); ++p) {
    double w = g.w.at(peaks[p].second.first), z = g.z.at(peaks[p].second.second);
    for (int round = 0; round < (search == BoxSearch::coarse ? 1 : 2); ++round) {
      const double hw = g.w.h / (1 + 3 * round), hz = g.z.h / (1 + 3 * round);
      if (g.w.n > 1) w = refine_axis(s, w, z, false, std::max(wn.lo, w - hw), std::min(wn.hi, w + hw), w);
      if (g.z.n > 1) z = refine_axis(s, w, z, true, std::max(zeta.lo, z - hz), std::min(zeta.hi, z + hz), z);
    }
    note(w, z, std::abs(r_of(s, w, z)));
  }
  out.bound = std::max(out.bound, out.value);
  return out;
}

}  // namespace posicast::box
