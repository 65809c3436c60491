#include "posicast/analysis/predict.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"
#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"

namespace posicast {

namespace {
// x(t - by): the same command, later by `by` seconds (by = -x's first time: exact or nearly, as
// the times near the start keep their spacing).
PiecewiseLinear shifted(const PiecewiseLinear& x, double by) {
  if (by == 0.0) return x;
  std::vector<Knot> k = x.knots();
  for (Knot& p : k) p.t += by;
  return PiecewiseLinear(std::move(k));
}

// The paper's closed form for this move, if it has one, else its generalization to the move's
// shaper (eqs. (12)/(28) generalized, docs/theory.md). Dead-zone, inverse and rate limiter are
// odd maps and shaping is linear, so a step of -H has the |R| of a step of +H.
void closed_forms(const Move& m, const Shaper& shaper, Prediction& p) {
  // Closed forms are for a single step; |R| does not depend on when the step starts.
  if (m.command.knots().size() != 1 || p.H == 0.0) return;
  const double H = std::abs(p.H);
  const Drive& drive = m.drive;
  // Beyond the paper (saturation, an asymmetric dead-zone, backlash) no printed form applies.
  const bool paper_drive = !drive_has(drive, BlockKind::saturation) && !drive_has(drive, BlockKind::backlash) &&
                           !drive_has(drive, BlockKind::asymmetric_deadzone);
  const double d = drive.deadzone.value_or(drive.deadzone_negative.value_or(0.0));  // none: width 0
  const double zeta = m.mode.zeta();
  // The paper's forms are for a ZV designed for the plant's own mode (or no shaper at all).
  const bool for_plant =
      m.shaper.modes.empty() || (m.shaper.modes.size() == 1 && m.shaper.modes[0].wn() == m.mode.wn() &&
                                 m.shaper.modes[0].zeta() == m.mode.zeta());
  const bool zv = paper_drive && m.shaper.type == ShaperType::zv && for_plant;
  const bool none = paper_drive && m.shaper.type == ShaperType::none;
  if (!drive.rate_limit) {
    if (zv && !drive.inverse) {
      p.closed_form = ClosedForm{closed_form::zv_step_deadzone(H, d, zeta), 12};
    } else if (none && !drive.inverse) {
      p.closed_form = ClosedForm{closed_form::step_deadzone(H, d), 14};
    } else if (zv && drive.inverse) {
      const double d_m = *drive.inverse;
      p.closed_form = d > 0.0 ? ClosedForm{closed_form::zv_step_inverse_deadzone(H, d, (d_m - d) / d, zeta), 26}
                              : ClosedForm{closed_form::zv_step_inverse_deadzone_abs(H, d_m - d, zeta), 28};
    } else {  // any other shaper or drive: the staircase through the blocks level by level, for the
              // signed step (an asymmetric dead-zone is not odd)
      p.closed_form = ClosedForm{closed_form::shaped_step_drive(shaper, m.mode, p.H, drive).magnitude(),
                                 drive.inverse ? 28 : 12, true, !paper_drive};
    }
    return;
  }
  if (zeta != 0.0 || drive.inverse || !p.K) return;  // eqs. (18)-(23): undamped, K known
  const double K = *p.K;
  const double unit = closed_form::rate_limited_step(H, K);
  if (none) {  // eq. (18) for the step of H - d that leaves the dead-zone, at the same rate (its own K)
    if (d >= H) p.closed_form = ClosedForm{0.0, 18};
    else if (const Expected<double> K_left = K_for_rate_limit(*drive.rate_limit, H - d, m.mode.period()))
      p.closed_form = ClosedForm{closed_form::rate_limited_step(H - d, *K_left), 18};
  } else if (zv && closed_form::rate_limited_zv_step_deadzone_applies(H, d, K)) {
    p.closed_form = ClosedForm{closed_form::rate_limited_zv_step_deadzone(H, d, K), 20};
  }
  if (p.closed_form && unit > 1e-12 * H) p.closed_form_ratio = p.closed_form->value / unit;
}
}  // namespace

Shaper designed_shaper(const Move& move) {
  return move.designed ? *move.designed : designed_shaper(move.shaper, move.mode);
}

Drive drive_for(const DriveRequest& request, double H, const Mode& mode) {
  const Expected<Drive> d = resolve_drive(request, H, mode.period());  // eq. (19)
  if (d) return *d;
  if (d.status() == Status::K_with_rate_limit) throw ArgumentError("K", ": give rate_limit or K, not both");
  if (d.status() == Status::bad_height && d.got() == 0.0)
    throw ArgumentError("K", " needs a command whose final value H is not 0 (rate = H K / T)");
  throw ArgumentError(
      "K", fmt::format(" {} with H = {} and T = {} s gives the rate limit |H| K / T = {} (eq. 19), but the {}",
                       *request.K, H, mode.period(), std::abs(H) * *request.K / mode.period(), message(d.status())));
}

std::string describe(const Drive& drive, std::optional<double> K) {
  std::string out;
  for (BlockKind kind : chain_order) {
    if (!drive_has(drive, kind)) continue;
    const DriveBlock& b = drive_block(kind);
    out += fmt::format("{}{}", out.empty() ? "" : ", ", b.label);
    for (std::size_t i = 0; i < b.arity; ++i) {
      const BlockParameter& p = b.parameters[i];
      // An absent positive side is 0; a dead-zone of deadzone_negative alone is a symmetric one.
      const double absent = kind == BlockKind::deadzone ? drive.deadzone_negative.value_or(0.0) : 0.0;
      const double v = (drive.*p.member).value_or(absent);
      out += p.quantity == "width" ? fmt::format("{} {} = {:.6g}", i ? "," : "", p.symbol, v)
                                   : fmt::format(" {:.6g} {}", v, p.unit);
    }
    if (kind == BlockKind::rate_limit && K) out += fmt::format(" (K = {:.4g})", *K);
  }
  return out.empty() ? "a linear drive" : out;
}

Prediction predict(const Move& move) {
  Prediction p;
  p.H = move.command.final_value();
  const Shaper shaper = designed_shaper(move);
  // |R| does not depend on when the move starts: compute from the command's first time, so that
  // a log with epoch timestamps (t ~ 1e9 s) keeps full precision; t_f is reported in the
  // command's time, the signal from its first time on (shifting it back would merge knots).
  const double t0 = move.command.empty() ? 0.0 : move.command.knots().front().t;
  p.signal = exact_output(drive_chain(move.drive), shape(shifted(move.command, -t0), shaper));
  p.r = r_value(p.signal, move.mode);  // t_f: when the signal reaching G settles (eq. 6)
  const auto zero = [](const PiecewiseLinear& f) {
    return std::all_of(f.knots().begin(), f.knots().end(), [](const Knot& k) { return k.y == 0.0; });
  };
  p.passes_nothing = zero(p.signal) && !zero(move.command);

  const SecondOrderPlant plant = plant_for(move.plant, move.mode);
  p.p_unit = plant.p_unit();
  const PlantState x = simulate(plant, p.signal, p.r.tf);
  p.simulated = plant.residual(x, p.signal.final_value()).amplitude / p.p_unit;

  const std::optional<double>& rate = move.drive.rate_limit;
  if (rate && p.H != 0.0) {  // K and eq. (16) are relative to the move's height H
    // eq. (19); none when it over- or underflows (a rate limit of 1e308/s is no rate limit)
    if (const Expected<double> K = K_for_rate_limit(*rate, p.H, move.mode.period())) p.K = *K;
    const double unit = r_value(exact_output(RateLimiter(*rate), PiecewiseLinear::step(p.H)), move.mode).magnitude();
    if (unit > 1e-12 * std::abs(p.H)) p.ratio = p.r.magnitude() / unit;
  }
  closed_forms(move, shaper, p);
  p.r.tf += t0;
  if (!std::isfinite(p.r.magnitude()) || !std::isfinite(p.simulated) || !std::isfinite(p.r.tf))
    throw Error(
        "the prediction overflows double precision for these values (frequency, times or "
        "amplitudes too extreme)");
  return p;
}

}  // namespace posicast
