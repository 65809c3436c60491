#pragma once
// The virtual bridge crane of Secs. 3.2-3.4 and 4.2: a velocity-commanded trolley driven through
// the drive block NP of Fig. 6 (dead-zone d, then the drive's acceleration limit, then an optional
// first-order lag), carrying a payload on a cable of length L as a nonlinear pendulum
//   theta'' = -(g/L) sin(theta) - 2 zeta wn theta' - (a_trolley/L) cos(theta),  wn = sqrt(g/L),
// whose linearization is eq. (15). Optionally the cable is hoisted during the move, L = L(t)
// (the pendulum (P1) of sim/pendulum.hpp), and the payload hangs on rigging below a hook (the
// double pendulum (P3)). A camera samples the payload's horizontal offset from the trolley,
// L sin(theta) (l1 sin(theta1) + l2 sin(theta2) with a hook), at a fixed rate with Gaussian noise.
// Contract: SI units (m, s, m/s); a VirtualCrane validates its CraneParams on construction
// (Error naming the first bad one); run() is const and may run in several threads, each with its
// own rng.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/analysis/range_design.hpp"
#include "posicast/rt/mode.hpp"
#include "posicast/sim/ode.hpp"
#include "posicast/sim/pendulum.hpp"

namespace posicast {

// How the hoist runs from its start to its end, s in [0, 1] of the hoist's time tau in [0, 1]:
// linear s = tau (the cable speed jumps at both ends), smooth s = tau - sin(2 pi tau)/(2 pi)
// (cycloidal: speed and acceleration 0 at both ends, the peak speed twice the mean).
enum class HoistProfile : unsigned char { linear, smooth };

// Cable length from CraneParams::cable_length at `start` to `to_length` at start + duration.
struct Hoist {
  double to_length = 12.0;  // m, in [0.05, 500]
  double start = 0.0;       // s, >= 0
  double duration = 36.0;   // s, > 0
  HoistProfile profile = HoistProfile::smooth;
};
// The duration of a hoist from L1 to L2 whose peak cable speed is `speed` (m/s, > 0).
double hoist_duration(double L1, double L2, double speed, HoistProfile profile);

struct CraneParams {
  double cable_length = 5.0;          // m: hook 5 m below the trolley, a 4.5 s sway period (at t = 0)
  std::optional<Hoist> hoist;         // the cable hoisted during the run, if any
  std::optional<Rigging> rigging;     // a double pendulum: the payload on rigging below the hook
  double gravity = standard_gravity;  // m/s^2 (9.80665, as the design's length ranges take it)
  double zeta = 0.01;                 // the paper's crane (Sec. 3.2)
  double max_speed = 0.3;             // H, m/s, in (0, 1000] (ArgumentError "max_speed")
  double K = 8.0;                     // T/t_r of eq. (19): the paper's crane, a ~0.53 m/s^2 drive
  std::optional<double> drive_lag;    // s, first-order lag of the drive after its rate limit, if any
  double camera_hz = 30.0;            // machine-vision frame rate
  double noise = 0.003;               // m, 1-sigma noise of each hook-position measurement
  double settle_margin = 0.5;         // s after the drive settles (plus 10 lags) before the window opens
  double window_periods = 8.0;        // length of the residual window, in sway periods
  OdeOptions ode{1e-10, 1e-12, 1e-3, 0.02, 10'000'000};
  // A run's camera frames, trace steps and drive knots (and the hoist experiment's controller
  // samples) at most: past it run() throws LimitError before allocating (analysis/limits.hpp).
  std::size_t max_samples = limits::samples;
};

struct CraneRun {
  PiecewiseLinear command;  // velocity command into the drive (after shaper and inverse)
  PiecewiseLinear drive;    // after dead-zone and rate limit: the trolley velocity if no lag
  double tf = 0.0;          // when `drive` settles: the reference time of the residual
  double settled = 0.0;     // when drive and hoist have both settled: max(tf, hoist end)
  double window_start = 0.0;
  std::vector<double> camera_t;      // every camera frame from t = 0 to the window's end
  std::vector<double> camera_swing;  // measured hook offset (m), noise included
  // Dense trace at the requested step (empty without trace_dt): true state, no noise.
  std::vector<double> trace_t, trace_trolley_velocity, trace_swing, trace_payload_velocity;
};

// A crane whose parameters were checked: a VirtualCrane that exists can run.
class VirtualCrane {
 public:
  // Throws Error naming the first bad parameter (cable lengths, the hoist's and the rigging's, in
  // [0.05, 500] m, camera rate at most 1000 Hz, drive lag in [0.001, 100] s, a rigging only with a
  // smooth hoist, the others positive or non-negative).
  explicit VirtualCrane(CraneParams params);
  const CraneParams& params() const noexcept { return p_; }
  // The linearized sway at t = 0: wn = sqrt(g/L), zeta (with a rigging, the lower mode of (P4)).
  const Mode& mode() const noexcept { return mode_; }
  Mode mode_at(double L) const;                // the same at cable length L
  CableLength cable(double t) const noexcept;  // L(t), L'(t), L''(t)
  double final_length() const noexcept { return p_.hoist ? p_.hoist->to_length : p_.cable_length; }
  double hoist_end() const noexcept { return p_.hoist ? p_.hoist->start + p_.hoist->duration : 0.0; }
  double rate_limit() const noexcept { return rate_; }  // H K / T (m/s^2), eq. (19)

  // One move: velocity command -> inverse dead-zone (d_m, if given) -> dead-zone d -> rate limit
  // -> lag -> pendulum, integrated with DormandPrince at params().ode tolerances; with trace_dt
  // the true state is also recorded every trace_dt seconds. The residual window opens
  // settle_margin (+ 10 lags) after `settled` and lasts window_periods of mode_at(final_length()).
  CraneRun run(const PiecewiseLinear& command, double d, std::optional<double> d_m, std::mt19937_64& rng,
               std::optional<double> trace_dt = std::nullopt) const;

 private:
  // i step for i = 0 .. floor(t_end / step): the camera frames, the trace times.
  static std::vector<double> sample_times(double t_end, double step);
  // Throws LimitError (naming hoist_start when the hoist ends last) when the run to t_end needs
  // more than max_samples camera frames, trace steps and drive knots.
  void require_samples(const CraneRun& out, double t_end, std::optional<double> trace_dt) const;
  // The integration's breakpoints on [0, t_end]: every kink of the drive signal and of the hoist,
  // every camera frame and trace time of `out`, sorted, once each.
  std::vector<double> breakpoints(const CraneRun& out, double t_end) const;
  // The payload's offset from the trolley and its speed, from the state y (run()'s) at time t.
  struct Payload {
    double swing, speed;
  };
  Payload payload(double t, const double* y) const noexcept;
  // Integrates trolley and pendulum from rest over `times` (breakpoints()), recording the camera
  // frames (noise drawn from rng) and the trace into `out`.
  void simulate(CraneRun& out, const std::vector<double>& times, std::mt19937_64& rng) const;

  CraneParams p_;
  Mode mode_;
  double rate_;
};

}  // namespace posicast
