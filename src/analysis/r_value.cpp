#include "posicast/analysis/r_value.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"
#include "weight.hpp"

namespace posicast {

namespace {
using cplx = std::complex<double>;
using detail::weight;

// (e^z - 1)/z without cancellation for small |z|.
cplx expm1_over(cplx z) noexcept {
  if (std::abs(z) < 1e-3) return 1.0 + z * (0.5 + z * (1.0 / 6.0 + z * (1.0 / 24.0 + z / 120.0)));
  const double a = z.real();
  const double b = z.imag();
  const double sb2 = std::sin(0.5 * b);
  const cplx em1{std::expm1(a) * std::cos(b) - 2.0 * sb2 * sb2, std::exp(a) * std::sin(b)};
  return em1 / z;
}

// Contribution of one straight piece from (t0, y0) to (t1, y1) (t1 == t0: a jump) to eq. (7):
// a jump dy gives dy e^{lambda t0}; a ramp gives dy (e^{lambda t1} - e^{lambda t0})/(lambda h).
cplx piece(const Mode& m, double t0, double t1, double dy, double tf) noexcept {
  const double h = t1 - t0;
  if (h == 0.0) return dy * weight(m, t0, tf);
  const cplx z = m.lambda() * h;
  if (std::abs(z) <= 0.5) return dy * weight(m, t0, tf) * expm1_over(z);
  return dy * (weight(m, t1, tf) - weight(m, t0, tf)) / z;
}

// A finite command can still give no finite R: a change past DBL_MAX (u from -1e308 to 1e308),
// or a phase wd t past DBL_MAX (cos of it is NaN), or parts whose |R| is past it. Refuse it
// rather than return NaN or inf.
RValue finite_or_refuse(RValue r) {
  if (!std::isfinite(std::abs(r.R)))
    throw Error("the R-value overflows: the command's changes, or its times times wd, exceed the range of double");
  return r;
}
}  // namespace

RValue r_value(const PiecewiseLinear& command, const Mode& mode, double tf) {
  require(check::finite(tf), "tf");
  const double settle = command.settle_time();
  if (tf < settle) throw Error(fmt::format("tf={} is before the command settles at t={}", tf, settle));
  const auto& k = command.knots();
  cplx sum{0.0, 0.0};
  if (!k.empty()) sum += piece(mode, k[0].t, k[0].t, k[0].y, tf);  // from 0 before the first knot
  for (std::size_t i = 0; i + 1 < k.size(); ++i) sum += piece(mode, k[i].t, k[i + 1].t, k[i + 1].y - k[i].y, tf);
  return finite_or_refuse({sum, tf});
}

RValue r_value(const PiecewiseLinear& command, const Mode& mode) {
  return r_value(command, mode, command.settle_time());
}

RValue r_value(std::span<const double> t, std::span<const double> u, Interp interp, const Mode& mode) {
  return r_value(PiecewiseLinear::from_samples(t, u, interp), mode);
}

PhasorSequence::PhasorSequence(const Mode& mode, double t0, double dt, double tf, unsigned anchor)
    : sigma_(mode.sigma()),
      wd_(mode.wd()),
      t0_(t0),
      dt_(dt),
      tf_(tf),
      step_(std::polar(std::exp(mode.sigma() * dt), mode.wd() * dt)),
      anchor_(anchor == 0 ? 1 : anchor),
      until_anchor_(anchor_) {
  require(check::finite(t0), "t0");
  require(check::positive(dt), "dt");
  require(check::finite(tf), "tf");
  w_ = at(0);
}

std::complex<double> PhasorSequence::at(std::uint64_t k) const noexcept {
  using ld = long double;
  const ld t = static_cast<ld>(t0_) + static_cast<ld>(k) * static_cast<ld>(dt_);
  const ld mag = std::exp(static_cast<ld>(sigma_) * (t - static_cast<ld>(tf_)));
  const ld phase = static_cast<ld>(wd_) * t;
  return {static_cast<double>(mag * std::cos(phase)), static_cast<double>(mag * std::sin(phase))};
}

namespace {
constexpr std::size_t kBlock = 1024;     // samples weighed from one anchor
constexpr std::size_t kExactEvery = 64;  // blocks between anchors from the exact exponential
constexpr std::size_t kGroup = 16;       // samples tested for a change at once
constexpr std::size_t kLanes = 8;        // partial sums of a block

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define POSICAST_R_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define POSICAST_R_CLONES
#endif

// Whether any of the kGroup samples a[i] differs from b[i] (NaN differs from everything): the
// compares as vectors, OR-ed lane by lane, then one horizontal test per group (a scalar loop
// compiles into a chain of kGroup branches; per 8, 16 or 32 samples all ran within 3-5% of
// the read-once floor, 16 the best by a hair).
#if defined(__GNUC__)
using Lanes4 = double __attribute__((vector_size(32)));
using Mask = long long __attribute__((vector_size(32)));
inline bool changes(const double* a, const double* b) noexcept {
  Mask m{};
  for (std::size_t q = 0; q < kGroup; q += 4) {
    Lanes4 x, y;
    __builtin_memcpy(&x, a + q, sizeof x);
    __builtin_memcpy(&y, b + q, sizeof y);
    m |= x != y;
  }
  return (m[0] | m[1] | m[2] | m[3]) != 0;
}
static_assert(kGroup % 4 == 0, "changes() compares vectors of 4");
#else
inline bool changes(const double* a, const double* b) noexcept {
  bool any = false;
  for (std::size_t i = 0; i < kGroup; ++i) any |= a[i] != b[i];
  return any;
}
#endif

// sum_m (a[m] - b[m]) T[m] over m < len, T = (tre, tim): the block's changes weighed relative to
// its first sample, in kLanes partial sums (sample m into lane m % kLanes). Groups of kGroup
// samples without a change are skipped after one vector compare (a held command changes
// seldom); a group with one is multiplied out, lane by lane. A non-finite sample makes the sum
// non-finite (a jump into or out of it), which the caller checks.
POSICAST_R_CLONES
cplx block_sum(const double* a, const double* b, std::size_t len, const double* tre, const double* tim) noexcept {
  double re[kLanes] = {};
  double im[kLanes] = {};
  std::size_t m = 0;
  for (; m + kGroup <= len; m += kGroup) {
    if (!changes(a + m, b + m)) continue;
    for (std::size_t i = 0; i < kGroup; ++i) {
      const double du = a[m + i] - b[m + i];
      re[i % kLanes] += du * tre[m + i];
      im[i % kLanes] += du * tim[m + i];
    }
  }
  for (; m < len; ++m) {
    const double du = a[m] - b[m];
    re[m % kLanes] += du * tre[m];
    im[m % kLanes] += du * tim[m];
  }
  static_assert(kLanes == 8 && kGroup % kLanes == 0, "the lanes are summed as a tree of 8; a group starts at lane 0");
  return {((re[0] + re[1]) + (re[2] + re[3])) + ((re[4] + re[5]) + (re[6] + re[7])),
          ((im[0] + im[1]) + (im[2] + im[3])) + ((im[4] + im[5]) + (im[6] + im[7]))};
}
}  // namespace

RValue r_value_uniform(double t0, double dt, std::span<const double> u, Interp interp, const Mode& mode) {
  require(check::finite(t0), "t0");
  require(check::positive(dt), "dt");
  // The last sample that changes the command: the signal settles there (eq. 6). A NaN differs
  // from everything, so a trailing NaN is found here; the samples after `last` equal u[last].
  std::size_t last = u.size();
  for (std::size_t k = u.size(); k-- > 0;)
    if (u[k] != (k == 0 ? 0.0 : u[k - 1])) {
      last = k;
      break;
    }
  if (last == u.size()) return {{0.0, 0.0}, t0};  // all zero
  const double tf = t0 + static_cast<double>(last) * dt;
  // Both interpretations jump from 0 to u_0 at t0. Then hold jumps by u_{j+1} - u_j at t_{j+1};
  // linear ramps by the same amounts over (t_j, t_{j+1}), each weighted e^{lambda t_j} times one
  // common factor (e^{lambda dt} - 1)/(lambda dt). So R = u_0 w_0 + F sum_j du_j w_{j + off}.
  // A block of kBlock changes starting at j0 is weighed as w_{j0 + off} sum_m du_{j0 + m} T[m],
  // T[m] = e^{lambda dt m} (small arguments: double exp and sincos, to an ulp); the anchors
  // w_{j0 + off} follow from one another by e^{lambda dt kBlock}, and every kExactEvery blocks
  // from the exact (extended precision) exponential, so rounding never accumulates.
  const bool hold = interp == Interp::hold;
  const std::size_t off = hold ? 1 : 0;
  const PhasorSequence exact(mode, t0, dt, tf);
  const std::size_t width = std::min(kBlock, last);
  std::vector<double> tre(width), tim(width);
  for (std::size_t m = 0; m < width; ++m) {
    const cplx w =
        std::polar(std::exp(mode.sigma() * dt * static_cast<double>(m)), mode.wd() * dt * static_cast<double>(m));
    tre[m] = w.real();
    tim[m] = w.imag();
  }
  const cplx next_block = std::polar(std::exp(mode.sigma() * dt * static_cast<double>(kBlock)),
                                     mode.wd() * dt * static_cast<double>(kBlock));
  const double* a = u.data() + 1;  // du_j = a[j] - b[j]
  const double* b = u.data();
  cplx sum{0.0, 0.0};
  cplx anchor{0.0, 0.0};
  for (std::size_t j0 = 0, block = 0; j0 < last; j0 += kBlock, ++block) {
    anchor = block % kExactEvery == 0 ? exact.at(j0 + off) : anchor * next_block;
    const cplx part = block_sum(a + j0, b + j0, std::min(kBlock, last - j0), tre.data(), tim.data());
    if (part.real() != 0.0 || part.imag() != 0.0) sum += anchor * part;  // 0 * an overflowed anchor is no NaN
  }
  if (!hold) sum *= expm1_over(mode.lambda() * dt);
  const cplx R = u[0] * exact.at(0) + sum;
  if (!std::isfinite(R.real()) || !std::isfinite(R.imag()))
    for (std::size_t k = 0; k <= last; ++k)
      if (!std::isfinite(u[k])) throw Error(fmt::format("sample {} is not finite", k));
  return finite_or_refuse({R, tf});
}

PiecewiseLinear LaplaceCommand::to_piecewise_linear() const {
  // Breakpoints are the term delays; between them the command is affine.
  std::vector<double> times;
  for (const auto& s : steps) times.push_back(s.t0);
  for (const auto& r : ramps) times.push_back(r.t0);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  auto value = [&](double t, bool right) {
    double v = 0.0;
    for (const auto& s : steps)
      if (right ? s.t0 <= t : s.t0 < t) v += s.h;
    for (const auto& r : ramps)
      if (r.t0 < t) v += r.slope * (t - r.t0);
    return v;
  };
  std::vector<Knot> knots;
  for (double t : times) {
    const double l = value(t, false);
    const double r = value(t, true);
    if (l != r) knots.push_back({t, l});
    knots.push_back({t, r});
  }
  return tidy(std::move(knots));
}

// Eq. (9) evaluated term by term: at s = -sigma - i wd, e^{-s t0} = e^{lambda t0} and
// 1/s = -1/lambda.
RValue r_value_laplace(const LaplaceCommand& command, const Mode& mode) {
  double slope = 0.0;
  double scale = 0.0;
  double tf = 0.0;
  for (const auto& s : command.steps) {
    require(check::finite(s.t0), "step delay");
    require(check::finite(s.h), "step height");
    tf = std::max(tf, s.t0);
  }
  for (const auto& r : command.ramps) {
    require(check::finite(r.t0), "ramp delay");
    require(check::finite(r.slope), "ramp slope");
    slope += r.slope;
    scale += std::abs(r.slope);
    tf = std::max(tf, r.t0);
  }
  if (std::abs(slope) > 1e-12 * scale)
    throw Error(fmt::format("ramp slopes sum to {}, so the command never settles (eq. 6)", slope));
  cplx sum{0.0, 0.0};
  for (const auto& s : command.steps) sum += s.h * weight(mode, s.t0, tf);
  cplx ramps{0.0, 0.0};
  for (const auto& r : command.ramps) ramps += r.slope * weight(mode, r.t0, tf);
  sum -= ramps / mode.lambda();
  return finite_or_refuse({sum, tf});
}

}  // namespace posicast
