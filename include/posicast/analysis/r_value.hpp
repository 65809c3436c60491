#pragma once
// The R-value of a command (Sorensen & Singhose 2008; eqs. (7)-(10) of the paper):
//   R = exp(-sigma t_f) * integral_0^{t_f} y'(t) exp(lambda t) dt,   lambda = sigma + i wd.
// |R| = P_ynp / P_unit (eq. 8): residual amplitude at t_f relative to a unit step's at t = 0.
// Contract: R in command units; times in s. O(segments) (r_value_uniform: O(samples), a few
// multiplications each). Throws Error on non-finite input, and when a finite command has no finite
// R (a change or wd t past DBL_MAX): never returns NaN or inf. PhasorSequence::next() is noexcept.
#include <complex>
#include <cstdint>
#include <span>
#include <vector>

#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/rt/mode.hpp"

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
RValue r_value(std::span<const double> t, std::span<const double> u, Interp interp, const Mode& mode);

// Uniformly sampled command u_k at t0 + k dt, without building a PiecewiseLinear: the weights
// e^{lambda t_k - sigma t_f} come from four interleaved recurrences (step e^{4 lambda dt}),
// re-anchored to PhasorSequence::at every 1024 samples, so the cost is a few multiplications per
// sample; blocks with at most 8 changes weigh just those. Same conventions and result as the
// span overload above (RValue.UniformSamplesMatchThePiecewiseLinearPath).
RValue r_value_uniform(double t0, double dt, std::span<const double> u, Interp interp, const Mode& mode);

// e^{lambda t_k - sigma t_f} for t_k = t0 + k dt, k = 0, 1, 2, ..., by the recurrence
// w_{k+1} = w_k e^{lambda dt}, re-anchored to the direct exponential every `anchor` samples so
// that rounding never accumulates: after 10^9 samples the error stays below 1e-12
// (PhasorSequence.ReanchoredRecurrenceStaysExactOver1e9Samples).
class PhasorSequence {
 public:
  PhasorSequence(const Mode& mode, double t0, double dt, double tf, unsigned anchor = 1024);
  std::complex<double> next() noexcept {  // w_k, then advances k
    const std::complex<double> w = w_;
    ++k_;
    if (--until_anchor_ == 0) {
      until_anchor_ = anchor_;
      w_ = at(k_);
    } else {  // written out: std::complex's operator* checks for NaN/inf on every call
      w_ = {w.real() * step_.real() - w.imag() * step_.imag(), w.real() * step_.imag() + w.imag() * step_.real()};
    }
    return w;
  }
  // Direct, in extended precision: e^{sigma (t_k - tf)} e^{i wd t_k}. (In double, wd t_k alone
  // would carry ~1e-16 |wd t_k| of rounding: 3e-10 at t_k = 1e6 s.)
  std::complex<double> at(std::uint64_t k) const noexcept;

 private:
  double sigma_, wd_, t0_, dt_, tf_;
  std::complex<double> step_;
  std::complex<double> w_;
  std::uint64_t k_ = 0;
  unsigned anchor_;
  unsigned until_anchor_;
};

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
