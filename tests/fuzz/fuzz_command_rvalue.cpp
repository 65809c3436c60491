// fuzz_command_rvalue: a sampled command through a shaper and the drive, exactly, and its R-value.
//
// From the bytes: a mode, samples (t strictly increasing: a start and positive steps) joined by
// hold or linear, a shaper (design_shaper for each designable family, or custom impulses), a drive
// (make_drive_chain: any of inverse dead-zone, dead-zone, rate limiter) and a plant; then
//   signal = exact_output(chain, shape(from_samples(t, u, interp), shaper)),  R = r_value(signal, mode).
//
// Two regimes, chosen by the first byte:
//  - wild (odd first byte): every number is Bytes::raw(), any double. posicast::Error is an
//    accepted outcome; when none is thrown, |R| must be finite (finding K1, fixed: r_value
//    refuses a finite signal whose R overflows; tests/analysis/test_r_value.cpp).
//  - moderate (even first byte): numbers in the ranges below, where no Error may be thrown and R
//    must agree with two independent computations:
//      wn in [0.2, 20] rad/s, zeta in [0, 0.5], 1..24 samples, t0 in [0, 2] s, steps in
//      [0.01, 2] s, u in [-4, 4]; custom shapers of 1..4 impulses, t in [0, 3] s, a in [-1, 2];
//      inverse width and dead-zone width in [0, 2], rate limit in [0.1, 20] /s (log-uniform).
//    (a) eq. (9), r_value_laplace, with the signal written as delayed steps (its jumps) and delayed
//        ramps (its slope changes), at the same t_f:
//          |R - R_laplace| <= 1e-6 S1 + 1e-9 S2,
//        S1 = sum |jump| e^{sigma (t - t_f)} + sum |rise of a segment| e^{sigma (t_end - t_f)} (the
//        size of the sum), S2 = sum |slope change| e^{sigma (t - t_f)} / |lambda|: eq. (9) weighs
//        a ramp by slope/lambda and cancels between its ends, so its rounding grows with S2.
//    (b) the exact plant (analysis/exact_plant.hpp): residual(simulate(plant, signal, t_f),
//        final value).amplitude / p_unit = |R| (eq. 8), to 1e-6 max(1, max |signal|, S1).
//    Rounding makes both differences ~1e-13 here; a wrong jump, ramp or weight is an O(1) error.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/shaper_families.hpp"

using namespace posicast;

namespace {

struct Input {
  bool wild = false;
  double wn = 1.0, zeta = 0.0;
  Interp interp = Interp::hold;
  PlantKind plant = PlantKind::crane_payload;
  std::vector<double> t, u;
  int shaper = 0;  // index into designable_shaper_types(), or their count: custom
  std::vector<Impulse> impulses;
  Drive drive;
};

Input decode(fuzz::Bytes& in) {
  Input x;
  const std::uint8_t flags = in.u8();
  x.wild = flags & 1;
  x.interp = (flags & 2) ? Interp::linear : Interp::hold;
  x.plant = (flags & 4) ? PlantKind::oscillator : PlantKind::crane_payload;
  const auto num = [&](double lo, double hi) { return x.wild ? in.raw() : in.in(lo, hi); };
  x.wn = x.wild ? in.raw() : in.log_in(0.2, 20.0);
  x.zeta = num(0.0, 0.5);
  const int n = 1 + in.u8() % 24;
  double t = num(0.0, 2.0);
  for (int k = 0; k < n; ++k) {
    if (k > 0) t += x.wild ? std::abs(in.raw()) : in.in(0.01, 2.0);
    x.t.push_back(t);
    x.u.push_back(num(-4.0, 4.0));
  }
  x.shaper = in.u8() % (static_cast<int>(designable_shaper_types().size()) + 1);
  if (x.shaper == static_cast<int>(designable_shaper_types().size())) {
    const int m = 1 + in.u8() % 4;
    for (int i = 0; i < m; ++i) {
      const double ti = num(0.0, 3.0);
      x.impulses.push_back({ti, num(-1.0, 2.0)});
    }
  }
  const std::uint8_t blocks = in.u8();
  if (blocks & 1) x.drive.inverse = num(0.0, 2.0);
  if (blocks & 2) x.drive.deadzone = num(0.0, 2.0);
  if (blocks & 4) x.drive.rate_limit = x.wild ? in.raw() : in.log_in(0.1, 20.0);
  return x;
}

void describe(const Input& x) {
  std::fprintf(stderr, "%s regime: wn %.17g zeta %.17g interp %s plant %s\n", x.wild ? "wild" : "moderate", x.wn,
               x.zeta, x.interp == Interp::hold ? "hold" : "linear",
               x.plant == PlantKind::oscillator ? "oscillator" : "crane");
  for (std::size_t k = 0; k < x.t.size(); ++k) std::fprintf(stderr, "  sample t %.17g u %.17g\n", x.t[k], x.u[k]);
  if (x.shaper < static_cast<int>(designable_shaper_types().size()))
    std::fprintf(stderr, "  shaper %s\n",
                 std::string(shaper_type_name(designable_shaper_types()[static_cast<std::size_t>(x.shaper)])).c_str());
  for (const Impulse& p : x.impulses) std::fprintf(stderr, "  impulse t %.17g a %.17g\n", p.t, p.a);
  if (x.drive.inverse) std::fprintf(stderr, "  inverse dead-zone %.17g\n", *x.drive.inverse);
  if (x.drive.deadzone) std::fprintf(stderr, "  dead-zone %.17g\n", *x.drive.deadzone);
  if (x.drive.rate_limit) std::fprintf(stderr, "  rate limit %.17g\n", *x.drive.rate_limit);
}

// The signal as eq. (9)'s delayed steps and ramps, and the scales S1, S2 of the header (at tf).
struct Laplace {
  LaplaceCommand command;
  double s1 = 0.0, s2 = 0.0;
};
Laplace to_laplace(const PiecewiseLinear& signal, const Mode& mode, double tf) {
  Laplace l;
  const auto& k = signal.knots();
  if (k.empty()) return l;
  const auto w = [&](double t) { return std::exp(mode.sigma() * (t - tf)); };
  const double lam = std::abs(mode.lambda());
  l.command.steps.push_back({k[0].t, k[0].y});
  l.s1 += std::abs(k[0].y) * w(k[0].t);
  double slope = 0.0;
  for (std::size_t i = 0; i + 1 < k.size(); ++i) {
    const double dy = k[i + 1].y - k[i].y;
    if (k[i + 1].t == k[i].t) {
      l.command.steps.push_back({k[i].t, dy});
      l.s1 += std::abs(dy) * w(k[i].t);
      continue;
    }
    const double s = dy / (k[i + 1].t - k[i].t);
    if (s != slope) {
      l.command.ramps.push_back({k[i].t, s - slope});
      l.s2 += std::abs(s - slope) * w(k[i].t) / lam;
    }
    l.s1 += std::abs(dy) * w(k[i + 1].t);
    slope = s;
  }
  if (slope != 0.0) {
    l.command.ramps.push_back({k.back().t, -slope});
    l.s2 += std::abs(slope) * w(k.back().t) / lam;
  }
  return l;
}

fuzz::Margin laplace_margin("eq. (9) vs r_value"), plant_margin("exact plant vs |R|");

void moderate_checks(const Input& x, const Mode& mode, const PiecewiseLinear& signal, const RValue& r) {
  const double tf = r.tf;
  Laplace l = to_laplace(signal, mode, tf);
  double peak = 0.0;
  for (const Knot& k : signal.knots()) peak = std::max(peak, std::abs(k.y));
  if (!l.command.steps.empty() || !l.command.ramps.empty()) {
    // r_value_laplace's t_f is the latest delay: the settle time, or later if the signal ends
    // with a zero jump or a knot tidy() kept. Compare at that t_f.
    const RValue lap = r_value_laplace(l.command, mode);
    FUZZ_CHECK(lap.tf >= tf, "r_value_laplace t_f %.17g before the settle time %.17g", lap.tf, tf);
    const RValue at = r_value(signal, mode, lap.tf);
    const Laplace scales = to_laplace(signal, mode, lap.tf);
    const double err = std::abs(at.R - lap.R);
    const double tol = 1e-6 * scales.s1 + 1e-9 * scales.s2;
    laplace_margin.record(err, tol);
    FUZZ_CHECK(err <= tol, "R = (%.17g, %.17g), eq. (9) gives (%.17g, %.17g): |diff| %.3g > %.3g (S1 %.3g, S2 %.3g)",
               at.R.real(), at.R.imag(), lap.R.real(), lap.R.imag(), err, tol, scales.s1, scales.s2);
  }
  const SecondOrderPlant plant = plant_for(x.plant, mode);
  const PlantState state = simulate(plant, signal, tf);
  const double simulated = plant.residual(state, signal.final_value()).amplitude / plant.p_unit();
  const double err = std::abs(simulated - r.magnitude());
  const double tol = 1e-6 * std::max({1.0, peak, l.s1});
  plant_margin.record(err, tol);
  FUZZ_CHECK(err <= tol, "|R| = %.17g, the exact plant gives %.17g: diff %.3g > %.3g", r.magnitude(), simulated, err,
             tol);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  const Input x = decode(in);
  if (fuzz::verbose()) describe(x);
  const Expected<Mode> mode = Mode::make(x.wn, x.zeta);
  if (!mode) {
    FUZZ_CHECK(x.wild, "Mode::make(%.17g, %.17g) refused a moderate mode", x.wn, x.zeta);
    return 0;
  }
  const auto types = designable_shaper_types();
  const Expected<Shaper> shaper = x.shaper < static_cast<int>(types.size())
                                      ? design_shaper(types[static_cast<std::size_t>(x.shaper)], *mode)
                                      : Shaper::make(x.impulses);
  const Expected<Chain> chain = make_drive_chain(x.drive);
  // The solved families refuse parts of the moderate range by design (rt/shaper_families.hpp:
  // the EI family above zeta 0.3 or past its fold, UM-ZV above 0.8, SI without a band).
  if (!shaper && x.shaper < static_cast<int>(types.size())) {
    const ShaperType t = types[static_cast<std::size_t>(x.shaper)];
    const Status st = shaper.status();
    if (find_shaper_family(t)->zeta_max < 1.0 &&  // a solved family
        (st == Status::zeta_out_of_range || st == Status::no_solution || st == Status::bad_band))
      return 0;
  }
  if (!shaper || !chain) {
    FUZZ_CHECK(x.wild, "a moderate shaper or drive was refused: %s",
               message(!shaper ? shaper.status() : chain.status()));
    return 0;
  }
  try {
    const PiecewiseLinear command = PiecewiseLinear::from_samples(x.t, x.u, x.interp);
    const PiecewiseLinear signal = exact_output(*chain, shape(command, *shaper));
    const RValue r = r_value(signal, *mode);
    FUZZ_CHECK(std::isfinite(r.magnitude()) && std::isfinite(r.tf),
               "r_value gave |R| = %.17g at t_f = %.17g without an Error", r.magnitude(), r.tf);
    if (!x.wild) moderate_checks(x, *mode, signal, r);
  } catch (const Error& e) { FUZZ_CHECK(x.wild, "posicast::Error in the moderate regime: %s", e.what()); }
  return 0;
}
