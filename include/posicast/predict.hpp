#pragma once
// One prediction of the residual vibration a move leaves through a drive:
// command -> shaper -> inverse dead-zone (d_m) -> dead-zone (d) -> rate limiter -> plant G.
// Three independent numbers: the exact R-value of the signal reaching G, the exact time-domain
// simulation of G, and the paper's closed form where the paper solves the configuration.
#include <optional>
#include <string>

#include "posicast/actuator.hpp"
#include "posicast/mode.hpp"
#include "posicast/piecewise_linear.hpp"
#include "posicast/plant.hpp"
#include "posicast/r_value.hpp"
#include "posicast/shaper.hpp"

namespace posicast {

enum class PlantKind { crane_payload, oscillator };

struct Move {
  Mode mode{1.0};
  std::string shaper = "zv";            // a make_shaper() type
  PiecewiseLinear command;
  double deadzone = 0.0;                // d
  std::optional<double> inverse;        // d_m of the inverse dead-zone, if used
  std::optional<double> rate_limit;     // units/s, if the drive is rate limited
  PlantKind plant = PlantKind::crane_payload;
};

struct Prediction {
  RValue r;                             // of the signal reaching G
  double simulated = 0.0;               // residual amplitude of G at t_f / P_unit
  double p_unit = 0.0;
  double H = 0.0;                       // final value of the command
  std::optional<double> K;              // eq. (19) K = T rate / H, when rate limited
  std::optional<double> closed_form;    // the paper's |R|, when it solves this configuration
  std::string closed_form_equation;     // e.g. "12", empty when none applies
  std::optional<double> ratio;          // eq. (16) numerically: |R^_ynp| / |R^_unit|
  std::optional<double> closed_form_ratio;  // eq. (16) from the closed forms
  PiecewiseLinear signal;               // y_np: what reaches G
};

Chain drive_chain(const Move& move);    // the blocks between shaper and plant
SecondOrderPlant make_plant(PlantKind kind, const Mode& mode);
Prediction predict(const Move& move);

}  // namespace posicast
