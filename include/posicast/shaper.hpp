#pragma once
// Input shapers as impulse sequences, eq. (1): IS(t) = sum_i a_i delta(t - t_i).
// Every family is a Shaper value, so callers never change when a family is added:
// make_shaper("zv", mode) today; "zvd", "ei", ... drop into the same registry later.
#include <complex>
#include <string>
#include <string_view>
#include <vector>

#include "posicast/mode.hpp"
#include "posicast/piecewise_linear.hpp"

namespace posicast {

struct Impulse {
  double t = 0.0;  // s, >= 0
  double a = 0.0;  // amplitude
};

// How an impulse whose time is off the sample grid is realized by a sampled filter.
enum class GridPlacement {
  nearest,  // round to the nearest sample: residual O(wn*dt)
  split,    // share a between the two neighbouring samples, weights by distance (keeps the mean
            // delay, a linear fractional delay): residual O((wn*dt)^2)
};

class Shaper {
 public:
  Shaper();  // the identity: one unit impulse at t = 0 (type "none")
  // Sorts by time and merges equal times. Throws Error on non-finite values, t < 0, or no impulse.
  explicit Shaper(std::vector<Impulse> impulses, std::string type = "custom");

  const std::vector<Impulse>& impulses() const noexcept { return impulses_; }
  const std::string& type() const noexcept { return type_; }
  double duration() const noexcept { return impulses_.back().t; }
  double gain() const noexcept;  // sum of amplitudes (1 for a unity-gain shaper)

  // The impulses a sampled filter at step dt actually applies (all times multiples of dt).
  Shaper on_grid(double dt, GridPlacement placement) const;

 private:
  std::vector<Impulse> impulses_;
  std::string type_;
};

// ZV shaper of eqs. (1)-(4): A1 = e^{pi zeta/sqrt(1-zeta^2)}/(1 + e^{...}), A2 = 1 - A1, t2 = pi/wd.
Shaper zv_shaper(const Mode& mode);

// Convolution of two shapers (e.g. ZV * ZV for a two-mode or more robust shaper).
Shaper convolve(const Shaper& a, const Shaper& b);

// Residual vibration vector of a shaper at a mode: exp(-sigma*t_n) * sum a_i exp(lambda t_i),
// divided by the gain. It is the R-value (eq. 7) of the shaped unit step; 0 means no vibration.
std::complex<double> residual_vector(const Shaper& shaper, const Mode& mode);
double residual_vibration(const Shaper& shaper, const Mode& mode);

// Registry of shaper families by name: "none", "zv". Throws Error for unknown names.
Shaper make_shaper(std::string_view type, const Mode& mode);
const std::vector<std::string>& shaper_types();

// Exact shaping of a piecewise-linear command: sum_i a_i * x(t - t_i), no sampling.
PiecewiseLinear shape(const PiecewiseLinear& command, const Shaper& shaper);

}  // namespace posicast
