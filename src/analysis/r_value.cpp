#include "posicast/analysis/r_value.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"

namespace posicast {

namespace {
using cplx = std::complex<double>;
constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL;

// exp(lambda t - sigma tf): the weight of eq. (7) with the exp(-sigma tf) folded in, so that
// the real exponent sigma (t - tf) <= 0 never overflows however long the command.
cplx weight(const Mode& m, double t, double tf) noexcept {
  return std::polar(std::exp(m.sigma() * (t - tf)), m.wd() * t);
}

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
  if (tf < settle)
    throw Error(fmt::format("tf={} is before the command settles at t={}", tf, settle));
  const auto& k = command.knots();
  cplx sum{0.0, 0.0};
  if (!k.empty()) sum += piece(mode, k[0].t, k[0].t, k[0].y, tf);  // from 0 before the first knot
  for (std::size_t i = 0; i + 1 < k.size(); ++i)
    sum += piece(mode, k[i].t, k[i + 1].t, k[i + 1].y - k[i].y, tf);
  return finite_or_refuse({sum, tf});
}

RValue r_value(const PiecewiseLinear& command, const Mode& mode) {
  return r_value(command, mode, command.settle_time());
}

RValue r_value(std::span<const double> t, std::span<const double> u, Interp interp,
               const Mode& mode) {
  return r_value(PiecewiseLinear::from_samples(t, u, interp), mode);
}

PhasorSequence::PhasorSequence(const Mode& mode, double t0, double dt, double tf, unsigned anchor)
    : sigma_(mode.sigma()), wd_(mode.wd()), t0_(t0), dt_(dt), tf_(tf),
      step_(std::polar(std::exp(mode.sigma() * dt), mode.wd() * dt)), anchor_(anchor == 0 ? 1 : anchor),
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

RValue r_value_uniform(double t0, double dt, std::span<const double> u, Interp interp,
                       const Mode& mode) {
  require(check::finite(t0), "t0");
  require(check::positive(dt), "dt");
  // Non-finite samples have all exponent bits set: an integer test, so the scan vectorizes.
  std::uint64_t bad = 0;
  for (double x : u) bad |= static_cast<std::uint64_t>((std::bit_cast<std::uint64_t>(x) & kExponent) == kExponent);
  if (bad != 0)
    for (std::size_t k = 0; k < u.size(); ++k)
      if (!std::isfinite(u[k])) throw Error(fmt::format("sample {} is not finite", k));
  // The last sample that changes the command: the signal settles there (eq. 6).
  std::size_t last = u.size();
  for (std::size_t k = u.size(); k-- > 0;)
    if (u[k] != (k == 0 ? 0.0 : u[k - 1])) {
      last = k;
      break;
    }
  if (last == u.size()) return {{0.0, 0.0}, t0};
  const double tf = t0 + static_cast<double>(last) * dt;
  // Both interpretations jump from 0 to u_0 at t0. Then hold jumps by u_{j+1} - u_j at t_{j+1};
  // linear ramps by the same amounts over (t_j, t_{j+1}), each weighted e^{lambda t_j} times one
  // common factor (e^{lambda dt} - 1)/(lambda dt). So R = u_0 w_0 + F sum_j du_j w_{j + off}.
  const bool hold = interp == Interp::hold;
  const std::size_t off = hold ? 1 : 0;
  const PhasorSequence anchor(mode, t0, dt, tf);
  // Four interleaved phasor chains (independent multiplications, so they pipeline), each
  // re-anchored to the extended-precision exponential at every block of 1024 samples.
  const std::complex<double> s4 = std::polar(std::exp(4.0 * mode.sigma() * dt), 4.0 * mode.wd() * dt);
  double re[4] = {0, 0, 0, 0};
  double im[4] = {0, 0, 0, 0};
  const double* a = u.data() + 1;  // du_j = a[j] - b[j]
  const double* b = u.data();
  constexpr std::size_t block = 1024;
  for (std::size_t j0 = 0; j0 < last; j0 += block) {
    const std::size_t j1 = std::min(last, j0 + block);
    // A held command changes seldom: when a block has few changes, weigh just those, directly.
    std::size_t changes = 0;
    for (std::size_t j = j0; j < j1; ++j) changes += a[j] != b[j];
    if (changes <= 8) {
      for (std::size_t j = j0; changes > 0 && j < j1; ++j) {
        if (a[j] == b[j]) continue;
        const std::complex<double> w = anchor.at(j + off);
        re[0] += (a[j] - b[j]) * w.real();
        im[0] += (a[j] - b[j]) * w.imag();
        --changes;
      }
      continue;
    }
    double wr[4], wi[4];
    for (std::size_t c = 0; c < 4; ++c) {
      const std::complex<double> w = anchor.at(j0 + c + off);
      wr[c] = w.real();
      wi[c] = w.imag();
    }
    std::size_t j = j0;
    for (; j + 4 <= j1; j += 4) {
      for (std::size_t c = 0; c < 4; ++c) {
        const double du = a[j + c] - b[j + c];
        re[c] += du * wr[c];
        im[c] += du * wi[c];
        const double r = wr[c] * s4.real() - wi[c] * s4.imag();
        wi[c] = wr[c] * s4.imag() + wi[c] * s4.real();
        wr[c] = r;
      }
    }
    for (std::size_t c = 0; j < j1; ++j, ++c) {  // the last, partial group
      const double du = a[j] - b[j];
      re[c] += du * wr[c];
      im[c] += du * wi[c];
    }
  }
  std::complex<double> sum{(re[0] + re[1]) + (re[2] + re[3]), (im[0] + im[1]) + (im[2] + im[3])};
  if (!hold) sum *= expm1_over(mode.lambda() * dt);
  return finite_or_refuse({u[0] * anchor.at(0) + sum, tf});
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
