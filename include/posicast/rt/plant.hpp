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

// The companion state's exact propagation over tau >= 0 with input u0 + m*s, s in [0, tau], for
// poles -sigma +- i wd given directly: wd > 0, sigma any sign (wn^2 = sigma^2 + wd^2). What
// SecondOrderPlant::advance runs; identification calls it while a fit still explores growth
// (sigma < 0), where no Mode exists.
PlantState advance_companion(const PlantState& x, double sigma, double wd, double tau, double u0, double m) noexcept;

// Residual oscillation about the steady state: y - y_ss = amplitude e^{-sigma tau}
// cos(wd tau + phase), tau measured from the time of the state it was computed from.
struct Residual {
  double amplitude = 0.0;
  double phase = 0.0;
};

class SecondOrderPlant {
 public:
  // bad_plant_numerator: b1 or b0 not finite, or both zero (a plant without output).
  static Expected<SecondOrderPlant> make(const Mode& mode, double b1, double b0) noexcept;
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
SecondOrderPlant plant_for(PlantKind kind, const Mode& mode) noexcept;

// Sample-by-sample plant at step dt for a held input (exact ZOH discretization:
// x_{k+1} = x_k + (Phi - I) x_k + Gamma u_k, y_k = c x_k, docs/theory.md). The stream does not
// run x: it runs the output and its increment, z1 = c~ x and z2 = c~ M x with M = Phi - I (c~ the
// output row scaled by a power of two, so the numbers stay in range for any numerator), for which
// the same plant is, exactly (Cayley-Hamilton for M),
//   z1 <- z1 + (z2 + g1 u),   z2 <- (z2 + tr M z2) + (g2 u - det M z1),   y = out z1,
// four multiplies and five adds where the textbook form takes eight and seven (the output comes
// free). Every coefficient is evaluated in extended precision without cancellation and stays in
// increment form (tr M and det M, never 1 + tr M), so an undamped plant neither gains nor loses
// amplitude: after 10^9 samples of an undamped 0.5 Hz mode at 1 kHz the output is within 6e-11 of
// exact over a whole period (the phase drift the coefficients' rounding leaves; tested to 2e-10 in
// Plant.StreamStaysExactOver1e9Samples). Rounding Phi itself to double: 2.7e-8. Sampled at
// fewer than 4 samples per damped period (cos(wd dt) < 0) the poles near -1 would make tr M and
// det M ill-conditioned, so there M = Phi + I and the state's own terms change sign (sign = -1:
// z1 <- -z1 + ..., z2 <- (-z2 + tr M z2) + ...), exact too.
class PlantStream {
 public:
  // The textbook discretization: what a hand-written loop would run (bench/ uses it so).
  struct Coefficients {
    double d[2][2];   // Phi - I
    double gamma[2];  // Gamma
    double c[2];      // output row
    // x <- x + ((Phi - I) x + Gamma u) over [t_k, t_k + dt), u held: each increment's own term
    // first. Finite wherever Phi is (also where Phi underflows and state() cannot invert T).
    POSICAST_SAMPLE_INLINE void advance(double& x1, double& x2, double u) const noexcept {
      const double n1 = (x1 + d[0][0] * x1) + (d[0][1] * x2 + gamma[0] * u);
      x2 = (x2 + d[1][1] * x2) + (d[1][0] * x1 + gamma[1] * u);
      x1 = n1;
    }
  };
  // The recurrence the stream runs, one lane of it per step(): shared by the multi-channel
  // plants (rt/multi_stream.hpp, rt/pipeline_multi.hpp), so every path has the same bits.
  struct Recurrence {
    double tr, det;     // tr M, det M (M = Phi - sign I)
    double g1, g2;      // c~ Gamma, c~ M Gamma
    double out;         // y = out z1: the power of two that scaled c to c~
    double sign;        // 1 (M = Phi - I), or -1 (M = Phi + I, where cos(wd dt) < 0): exact products
    double to_x[2][2];  // x = to_x z, the companion state from (z1, z2)
    // Returns y(t_k) and advances (z1, z2) over [t_k, t_k + dt) with u held. The increment's
    // own term first, then the rest, which is ready earlier; the small terms meet the state in
    // one rounding (adding the input in a rounding of its own drifts by 1e-8 over 10^9 samples).
    POSICAST_SAMPLE_INLINE double advance(double& z1, double& z2, double u) const noexcept {
      const double y = out * z1;
      const double n1 = sign * z1 + (z2 + g1 * u);
      z2 = (sign * z2 + tr * z2) + (g2 * u - det * z1);
      z1 = n1;
      return y;
    }
  };
  // Status::bad_dt.
  static Expected<Coefficients> coefficients(const SecondOrderPlant& plant, double dt) noexcept;
  static Expected<Recurrence> recurrence(const SecondOrderPlant& plant, double dt) noexcept;
  static Expected<PlantStream> make(const SecondOrderPlant& plant, double dt) noexcept;
#if defined(__cpp_exceptions)
  PlantStream(const SecondOrderPlant& plant, double dt) : PlantStream(recurrence(plant, dt).value()) {}
#endif

  // Returns y(t_k), then advances the state over [t_k, t_k + dt) with u held.
  POSICAST_SAMPLE_INLINE double step(double u) noexcept { return k_.advance(z1_, z2_, u); }  // once per sample
  void reset() noexcept { z1_ = z2_ = 0.0; }
  // The companion-form state x_k, recovered as to_x z: its rounding grows with the condition of
  // z = T x, about 1/(wd dt) when sampling fast, 1/(pi - wd dt) near 2 samples a period and
  // e^{sigma dt} when Phi is near 0; past sigma dt ~ 700 (Phi below the smallest double) it is
  // not representable and state() is not finite. The output, step()'s return, is out z1 itself
  // and carries none of this. A caller that needs x at any sampling propagates it beside the
  // stream with Coefficients::advance (as SampledSimulation does for posicast simulate).
  PlantState state() const noexcept {
    return {k_.to_x[0][0] * z1_ + k_.to_x[0][1] * z2_, k_.to_x[1][0] * z1_ + k_.to_x[1][1] * z2_};
  }

 private:
  // Copies rather than building in place, so no address of the stream reaches compiled code
  // (docs/performance.md). The recurrence comes from recurrence(), which checked dt.
  explicit PlantStream(const Recurrence& k) noexcept : k_(k) {}
  Recurrence k_;
  double z1_ = 0.0, z2_ = 0.0;
};

}  // namespace posicast
