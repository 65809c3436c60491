#pragma once
// Second-order plants G(s) = (b1 s + b0) / (s^2 + 2 zeta wn s + wn^2): the exact propagation of
// their state over an affine input (matrix exponential and the exact affine-input solution) and
// the sample-by-sample stream (exact zero-order-hold discretization). The exact response to a
// whole piecewise-linear command is analysis/exact_plant.hpp.
// Contract: times in s; the state is the companion form below. Everything but construction is
// noexcept and allocation-free; nothing allocates at all. One stream per thread.
#include "posicast/rt/mode.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

struct PlantState {
  double x1 = 0.0;  // companion-form state: x1' = x2, x2' = -wn^2 x1 - 2 zeta wn x2 + u
  double x2 = 0.0;
};

// Residual oscillation about the steady state: y - y_ss = amplitude e^{-sigma tau}
// cos(wd tau + phase), tau measured from the time of the state it was computed from.
struct Residual {
  double amplitude = 0.0;
  double phase = 0.0;
};

class SecondOrderPlant {
 public:
  static Expected<SecondOrderPlant> make(const Mode& mode, double b1, double b0) noexcept;  // bad_plant_numerator
#if defined(__cpp_exceptions)
  SecondOrderPlant(const Mode& mode, double b1, double b0) : SecondOrderPlant(make(mode, b1, b0).value()) {}
#endif
  // Eq. (15): trolley velocity -> payload velocity, (2 zeta wn s + wn^2)/(s^2 + ...).
  static SecondOrderPlant crane_payload(const Mode& mode) noexcept;
  // The plain oscillator wn^2/(s^2 + 2 zeta wn s + wn^2).
  static SecondOrderPlant oscillator(const Mode& mode) noexcept;

  const Mode& mode() const noexcept { return mode_; }
  double output(const PlantState& x) const noexcept { return b0_ * x.x1 + b1_ * x.x2; }

  // Residual about the steady state for a constant input u_final from state x on.
  Residual residual(const PlantState& x, double u_final) const noexcept;
  // P_unit of eq. (8): residual amplitude at t = 0 of the unit-step response (wn/wd here).
  double p_unit() const noexcept;

  // Exact propagation over tau >= 0 with input u0 + m*s, s in [0, tau].
  PlantState advance(const PlantState& x, double tau, double u0, double m) const noexcept;

 private:
  Mode mode_;
  struct Valid {};
  SecondOrderPlant(Valid, const Mode& mode, double b1, double b0) noexcept : mode_(mode), b1_(b1), b0_(b0) {}
  double b1_;
  double b0_;
};

// The plants of the CLI's --plant: eq. (15)'s crane, or the plain oscillator.
enum class PlantKind : unsigned char { crane_payload, oscillator };
SecondOrderPlant make_plant(PlantKind kind, const Mode& mode) noexcept;

// Sample-by-sample plant at step dt for a held input (exact ZOH discretization). The recurrence
// is written in increments, x += (Phi - I) x + Gamma u, with Phi - I evaluated in extended
// precision: it is small, so its rounding is tiny, and an undamped plant neither gains nor loses
// amplitude. After 10^9 samples the output is within 1e-9 of exact (measured 2.5e-13;
// Plant.StreamStaysExactOver1e9Samples). Written as x = Phi x + Gamma u with Phi rounded to
// double, the same run drifts by 5e-8.
class PlantStream {
 public:
  struct Coefficients {
    double d[2][2];   // Phi - I
    double gamma[2];  // Gamma
    double c[2];      // output row
  };
  // Status::bad_dt.
  static Expected<Coefficients> coefficients(const SecondOrderPlant& plant, double dt) noexcept;
  static Expected<PlantStream> make(const SecondOrderPlant& plant, double dt) noexcept;
#if defined(__cpp_exceptions)
  PlantStream(const SecondOrderPlant& plant, double dt) : PlantStream(coefficients(plant, dt).value()) {}
#endif

  // Returns y(t_k), then advances the state over [t_k, t_k + dt) with u held.
  POSICAST_SAMPLE_INLINE double step(double u) noexcept {  // it runs once per sample
    const double y = k_.c[0] * x_.x1 + k_.c[1] * x_.x2;
    // Each component's own increment first, then the cross term and input, which are ready
    // earlier: the loop-carried chain is one multiply and two adds long. The small terms meet
    // the state in one rounding (adding the input in a rounding of its own drifts by 1e-8 over
    // 10^9 samples).
    const double x1 = (x_.x1 + k_.d[0][0] * x_.x1) + (k_.d[0][1] * x_.x2 + k_.gamma[0] * u);
    const double x2 = (x_.x2 + k_.d[1][1] * x_.x2) + (k_.d[1][0] * x_.x1 + k_.gamma[1] * u);
    x_ = {x1, x2};
    return y;
  }
  void reset() noexcept { x_ = {}; }
  const PlantState& state() const noexcept { return x_; }

 private:
  // Copies rather than building in place, so no address of the stream reaches compiled code
  // (docs/performance.md). The coefficients come from coefficients(), which checked dt.
  explicit PlantStream(const Coefficients& k) noexcept : k_(k) {}
  Coefficients k_;
  PlantState x_{};
};

}  // namespace posicast
