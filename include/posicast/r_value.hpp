#pragma once
// The R-value of a command (Sorensen & Singhose 2008; eqs. (7)-(10) of the paper):
//   R = exp(-sigma t_f) * integral_0^{t_f} y'(t) exp(lambda t) dt,   lambda = sigma + i wd.
// |R| = P_ynp / P_unit (eq. 8): residual amplitude at t_f relative to a unit step's at t = 0.
#include <complex>
#include <span>
#include <vector>

#include "posicast/mode.hpp"
#include "posicast/piecewise_linear.hpp"

namespace posicast {

struct RValue {
  std::complex<double> R;
  double tf = 0.0;  // the t_f the value refers to
  double magnitude() const noexcept { return std::abs(R); }
  double phase() const noexcept { return std::arg(R); }
};

// Exact, segment by segment (jumps and ramps), with t_f = command.settle_time() (eq. 7).
RValue r_value(const PiecewiseLinear& command, const Mode& mode);
// Same at a later t_f (>= settle_time); |R| then decays by exp(-sigma (t_f - settle_time)).
RValue r_value(const PiecewiseLinear& command, const Mode& mode, double tf);
// Sampled command, held or joined linearly between samples (same convention as from_samples).
RValue r_value(std::span<const double> t, std::span<const double> u, Interp interp,
               const Mode& mode);

// A command written as a sum of delayed steps h*1(t - t0) and delayed ramps m*(t - t0)*1(t - t0).
struct DelayedStep {
  double t0 = 0.0;
  double h = 0.0;
};
struct DelayedRamp {
  double t0 = 0.0;
  double slope = 0.0;
};
struct LaplaceCommand {
  std::vector<DelayedStep> steps;
  std::vector<DelayedRamp> ramps;  // slopes must sum to 0 so the command settles (eq. 6)
  PiecewiseLinear to_piecewise_linear() const;
};
// Eq. (9): R = exp(-sigma t_f) [s Y(s)] at s = -sigma - i wd, with
// s Y(s) = sum h e^{-s t0} + sum m e^{-s t0} / s. Throws Error if the ramps do not settle.
RValue r_value_laplace(const LaplaceCommand& command, const Mode& mode);

}  // namespace posicast
