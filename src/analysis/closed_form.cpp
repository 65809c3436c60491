#include "posicast/analysis/closed_form.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "posicast/analysis/check.hpp"

namespace posicast::closed_form {

namespace {
constexpr double pi = std::numbers::pi;

// e^{-pi zeta/sqrt(1-zeta^2)} = e^{-sigma t2}: the decay over the ZV shaper's duration.
double zv_decay(double zeta) {
  require(check::damping_ratio(zeta), "zeta");
  return std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta));
}
double zv_a1(double zeta) { return 1.0 / (1.0 + zv_decay(zeta)); }  // eq. (2) rewritten

void check_step(double H, double d) {
  require(check::positive(H), "H");
  require(check::non_negative(d), "d");
}
void check_K(double K) { require(check::positive(K), "K"); }

// A ramp of height x at the rate H K / T, undamped: |(KH/2 pi j)(e^{2 pi j x/(KH)} - 1)|, written
// as a sine so that it keeps full precision for large K (the exponential form cancels).
double ramp_r(double x, double H, double K) { return K * H / pi * std::abs(std::sin(pi * x / (K * H))); }
}  // namespace

double zv_step_deadzone(double H, double d, double zeta) {  // eq. (12)
  check_step(H, d);
  const double a1 = zv_a1(zeta);
  if (d < a1 * H) return d * zv_decay(zeta);
  if (d < H) return H - d;
  return 0.0;
}

double step_deadzone(double H, double d) {  // eq. (14)
  check_step(H, d);
  return d < H ? H - d : 0.0;
}

double rate_limited_step(double H, double K) {  // eq. (18)
  check_step(H, 0.0);
  check_K(K);
  return ramp_r(H, H, K);
}

bool rate_limited_zv_step_deadzone_applies(double H, double d, double K) {
  return d >= 0.5 * H || K >= 1.0 - 2.0 * d / H;
}

double rate_limited_zv_step_deadzone(double H, double d, double K) {  // eqs. (20)-(23)
  check_step(H, d);
  check_K(K);
  if (!rate_limited_zv_step_deadzone_applies(H, d, K))
    throw Error("eq. (20) needs K >= 1 - 2d/H: the two ramps would overlap");
  if (d >= H) return 0.0;
  // Eq. (20) with t_a, t_b of (21)-(22): e^{j t_a} + e^{j t_b} = e^{j pi/K}(e^{-2 pi j d/(KH)} - 1),
  // so |R| = ramp_r(d). With t_c of (23) (d/H for the printed d): 1 + e^{j t_c} gives ramp_r(H - d).
  return d < 0.5 * H ? ramp_r(d, H, K) : ramp_r(H - d, H, K);
}

double rate_limit_ratio(double H, double d, double K) {  // eq. (16) = (20)/(18)
  const double unit = rate_limited_step(H, K);
  if (!(unit > 1e-12 * H))
    throw Error("the rate-limited unit step leaves no vibration at this K: eq. (16) is undefined");
  return rate_limited_zv_step_deadzone(H, d, K) / unit;
}

double zv_step_inverse_deadzone_abs(double H, double D, double zeta) {  // eqs. (28)-(29)
  require(check::positive(H), "H");
  require(check::finite(D), "D");
  const double a1 = zv_a1(zeta);
  if (D <= -H) return 0.0;
  if (D <= -a1 * H) return std::abs(H + D);
  return std::abs(D) * zv_decay(zeta);
}

double zv_step_inverse_deadzone(double H, double d, double E, double zeta) {  // eqs. (26)-(27)
  check_step(H, d);
  require(check::finite(E), "E");
  if (E < -1.0) throw Error("E must be >= -1 (d_m = d (1 + E) cannot be negative)");
  const double dm = d * (1.0 + E);
  const double a1 = zv_a1(zeta);
  if (d < a1 * H + dm) return std::abs(d * E) * zv_decay(zeta);
  if (d < H + dm) return std::abs(H + d * E);
  return 0.0;
}

namespace {
// A level through the inverse dead-zone (eq. 25: x + sgn(x) d_m, 0 -> 0) and then the dead-zone
// (x - clamp(x, -d, d)), written as rt/actuator.hpp writes the blocks so that a level on a
// threshold goes the same way as through the chain. d_m = 0 is the identity, bit for bit.
double through_drive(double L, double d, double d_m) {
  const double u = L == 0.0 ? 0.0 : L + std::copysign(d_m, L);
  return u - std::clamp(u, -d, d);
}

void check_width(double w, const char* name) {
  require(check::non_negative(w), name);
  if (!(w <= 1e150)) throw Error(std::string(name) + " must be at most 1e150");
}

// The R-value of the staircase f(L_k), f applied to the levels in impulse order (f may keep state).
template <class F>
RValue levels_r(const Shaper& shaper, const Mode& mode, double H, F&& f) {
  require(check::finite(H), "H");
  require(check::damping_ratio(mode.zeta()), "zeta");
  const std::vector<Impulse>& imp = shaper.impulses();
  std::vector<double> jump(imp.size());
  double level = 0.0;             // L_k, summed in impulse order as shape() sums the shifted copies
  double out = 0.0;               // f(L_k); f(L_0) = f(0) = 0
  std::size_t last = imp.size();  // the last impulse whose jump reaches G (none yet)
  for (std::size_t k = 0; k < imp.size(); ++k) {
    level += H * imp[k].a;
    const double next = f(level);
    jump[k] = next - out;
    if (next != out) last = k;
    out = next;
  }
  if (last == imp.size()) return {{0.0, 0.0}, imp.front().t};
  const double tf = imp[last].t;
  const double sigma = mode.sigma();
  const double wd = mode.wd();
  std::complex<double> R{0.0, 0.0};
  for (std::size_t k = 0; k <= last; ++k)
    if (jump[k] != 0.0) R += jump[k] * std::polar(std::exp(sigma * (imp[k].t - tf)), wd * imp[k].t);
  if (!std::isfinite(R.real()) || !std::isfinite(R.imag()))
    throw Error("the generalized closed form overflows double precision for these values");
  return {R, tf};
}

RValue staircase_r(const Shaper& shaper, const Mode& mode, double H, double d, double d_m) {
  require(check::finite(H), "H");
  check_width(d, "d");
  check_width(d_m, "d_m");
  return levels_r(shaper, mode, H, [&](double L) { return through_drive(L, d, d_m); });
}
}  // namespace

RValue shaped_step_drive(const Shaper& shaper, const Mode& mode, double H, const Drive& drive) {
  if (drive.rate_limit) throw Error("the generalized closed form is for a drive without a rate limit");
  const Chain chain = drive_chain(drive);                // throws Error with the first invalid parameter's Status
  std::vector<double> held(chain.blocks().size(), 0.0);  // each backlash's output, from rest
  return levels_r(shaper, mode, H, [&](double L) {
    for (std::size_t i = 0; i < chain.blocks().size(); ++i) {
      const Block& b = chain.blocks()[i];
      if (const Backlash* bl = std::get_if<Backlash>(&b)) L = held[i] = bl->next(held[i], L);
      else
        L = std::visit(
            [L](const auto& blk) -> double {
              if constexpr (requires { blk(L); }) return blk(L);
              else return L;  // the rate limiter: excluded above
            },
            b);
    }
    return L;
  });
}

RValue shaped_step_deadzone(const Shaper& shaper, const Mode& mode, double H, double d) {  // eq. (12) generalized
  return staircase_r(shaper, mode, H, d, 0.0);
}

RValue shaped_step_inverse_deadzone(const Shaper& shaper, const Mode& mode, double H, double d,
                                    double d_m) {  // eqs. (26)/(28) generalized
  return staircase_r(shaper, mode, H, d, d_m);
}

}  // namespace posicast::closed_form
