#include "posicast/predict.hpp"

#include <algorithm>
#include <cmath>

#include "posicast/closed_form.hpp"
#include "posicast/error.hpp"

namespace posicast {

Chain drive_chain(const Move& move) {
  Chain chain;
  if (move.inverse) chain.then(InverseDeadZone(*move.inverse));
  if (move.deadzone > 0.0) chain.then(DeadZone(move.deadzone));
  if (move.rate_limit) chain.then(RateLimiter(*move.rate_limit));
  return chain;
}

SecondOrderPlant make_plant(PlantKind kind, const Mode& mode) {
  return kind == PlantKind::oscillator ? SecondOrderPlant::oscillator(mode)
                                       : SecondOrderPlant::crane_payload(mode);
}

namespace {
// The paper's closed form for this move, if it has one. Dead-zone, inverse and rate limiter are
// odd maps and shaping is linear, so a step of -H has the |R| of a step of +H.
void closed_forms(const Move& m, Prediction& p) {
  // Closed forms are for a single step; |R| does not depend on when the step starts.
  if (m.command.knots().size() != 1 || p.H == 0.0) return;
  const double H = std::abs(p.H);
  const double d = m.deadzone;
  const double zeta = m.mode.zeta();
  const bool zv = m.shaper == "zv";
  const bool none = m.shaper == "none";
  if (!m.rate_limit) {
    if (zv && !m.inverse) {
      p.closed_form = closed_form::zv_step_deadzone(H, d, zeta);
      p.closed_form_equation = "12";
    } else if (none && !m.inverse) {
      p.closed_form = closed_form::step_deadzone(H, d);
      p.closed_form_equation = "14";
    } else if (zv && m.inverse) {
      if (d > 0.0) {
        p.closed_form = closed_form::zv_step_inverse_deadzone(H, d, (*m.inverse - d) / d, zeta);
        p.closed_form_equation = "26";
      } else {
        p.closed_form = closed_form::zv_step_inverse_deadzone_abs(H, *m.inverse - d, zeta);
        p.closed_form_equation = "28";
      }
    }
    return;
  }
  if (zeta != 0.0 || m.inverse) return;  // eqs. (18)-(23) are for the undamped case
  const double K = *p.K;
  const double unit = closed_form::rate_limited_step(H, K);
  if (none) {  // eq. (18) for the step of H - d that leaves the dead-zone, at the same rate
    p.closed_form = d < H ? closed_form::rate_limited_step(H - d, K * H / (H - d)) : 0.0;
    p.closed_form_equation = "18";
  } else if (zv && closed_form::rate_limited_zv_step_deadzone_applies(H, d, K)) {
    p.closed_form = closed_form::rate_limited_zv_step_deadzone(H, d, K);
    p.closed_form_equation = "20";
  }
  if (p.closed_form && unit > 1e-12 * H) p.closed_form_ratio = *p.closed_form / unit;
}
}  // namespace

Prediction predict(const Move& move) {
  Prediction p;
  p.H = move.command.final_value();
  const Shaper shaper = make_shaper(move.shaper, move.mode);
  const Chain chain = drive_chain(move);
  p.signal = chain.apply(shape(move.command, shaper));
  p.r = r_value(p.signal, move.mode);  // t_f: when the signal reaching G settles (eq. 6)

  const SecondOrderPlant plant = make_plant(move.plant, move.mode);
  p.p_unit = plant.p_unit();
  const PlantState x = plant.simulate(p.signal, p.r.tf);
  p.simulated = plant.residual(x, p.signal.final_value()).amplitude / p.p_unit;

  if (move.rate_limit && p.H != 0.0) {  // K and eq. (16) are relative to the move's height H
    p.K = move.mode.period() * *move.rate_limit / std::abs(p.H);  // eq. (19): K = T/t_r
    const double unit = r_value(RateLimiter(*move.rate_limit).apply(PiecewiseLinear::step(p.H)),
                                move.mode).magnitude();
    if (unit > 1e-12 * std::abs(p.H)) p.ratio = p.r.magnitude() / unit;
  }
  closed_forms(move, p);
  if (!std::isfinite(p.r.magnitude()) || !std::isfinite(p.simulated) || !std::isfinite(p.r.tf))
    throw Error("the prediction overflows double precision for these values (frequency, times or "
                "amplitudes too extreme)");
  return p;
}

}  // namespace posicast
