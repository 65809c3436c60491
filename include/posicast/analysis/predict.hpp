#pragma once
// One prediction of the residual vibration a move leaves through a drive:
// command -> shaper -> inverse dead-zone (d_m) -> dead-zone (d) -> rate limiter -> plant G, and
// beyond the paper a saturation (before the limiter), an asymmetric dead-zone, a backlash (last):
// the order of make_drive_chain.
// Three independent numbers: the exact R-value of the signal reaching G, the exact time-domain
// simulation of G, and the paper's closed form where the paper solves the configuration.
// Contract: throws Error when a value overflows double precision; O(knots x impulses).
#include <cmath>
#include <optional>
#include <string>

#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/mode.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

struct Move {
  Mode mode{1.0};
  ShaperSpec shaper{ShaperType::zv};  // designed for `mode` unless its modes say otherwise
  PiecewiseLinear command;
  Drive drive;  // inverse d_m, dead-zone d, rate limit, ...: each if present
  PlantKind plant = PlantKind::crane_payload;
  // `shaper` designed for `mode` (design_shaper(shaper, mode)) when the caller has designed it:
  // predict, rest_to_rest and the sweeps then use it as it is (an SI design takes up to seconds).
  std::optional<Shaper> designed = std::nullopt;
};

// move.designed, or else move.shaper designed for move.mode (throws Error on a refusal).
Shaper designed_shaper(const Move& move);

// The drive of a request for a command of final value H through `mode` (resolve_drive, eq. 19):
// throws ArgumentError("K", ...) when K gives no rate limit (H = 0, a rate that over- or
// underflows) or comes with a rate limit too. The blocks' own parameters are checked later, by the
// chain (make_drive_chain).
Drive drive_for(const DriveRequest& request, double H, const Mode& mode);
// The drive in words, its blocks in chain order from rt's table: "inverse dead-zone d_m = 0.1,
// dead-zone d = 0.2, rate limit 2 command units/s (K = 8)"; "a linear drive" without blocks. K
// (eq. 19), when given, follows the rate limit.
std::string describe(const Drive& drive, std::optional<double> K = std::nullopt);

// One of the paper's closed forms and the equation it comes from (12, 14, 18, 20, 26 or 28), or
// (generalized) eq. 12 or 28 extended to any shaper's staircase (closed_form::shaped_step_*):
// for a single step without rate limit through a shaper the paper does not solve, or through a
// drive with saturation, an asymmetric dead-zone or backlash (closed_form::shaped_step_drive).
struct ClosedForm {
  double value = 0.0;
  int equation = 0;
  bool generalized = false;         // "12g" / "28g": the generalization of docs/theory.md, not the printed form
  bool beyond_paper_drive = false;  // generalized to a drive the paper has not (saturation, backlash, ...)
};

struct Prediction {
  RValue r;                // of the signal reaching G (tf in the command's time)
  double simulated = 0.0;  // residual amplitude of G at t_f / P_unit
  double p_unit = 0.0;
  double H = 0.0;                           // final value of the command
  std::optional<double> K;                  // eq. (19) K = T rate / H, when rate limited
  std::optional<ClosedForm> closed_form;    // the paper's |R| (or its generalization), when it applies
  std::optional<double> ratio;              // eq. (16) numerically: |R^_ynp| / |R^_unit|
  std::optional<double> closed_form_ratio;  // eq. (16) from the closed forms
  PiecewiseLinear signal;                   // y_np: what reaches G, in time from the command's first knot
  // The command moves but nothing reaches G (y_np = 0 throughout): a dead-zone at least as wide as
  // the shaped command, not cleared by the inverse. |R| is then 0 because the plant never moves.
  bool passes_nothing = false;
  // |R|/H, for a move that does not end at rest (H != 0).
  std::optional<double> r_over_H() const noexcept {
    return H != 0.0 ? std::optional<double>(r.magnitude() / std::abs(H)) : std::nullopt;
  }
};

Prediction predict(const Move& move);

}  // namespace posicast
