#pragma once
// Point-to-point moves from rest to rest: the velocity command (accelerate, cruise, stop), what
// the drive makes of it, where the trolley ends, and the residual sway of the whole move with
// the start's and the stop's parts (docs/theory.md, "Moves from rest to rest").
// Contract: SI-like units of the caller's choice (distance in m, speed in m/s, accel in m/s^2;
// the command is a velocity). Pure; throws Error on bad parameters or where predict() does.
#include <optional>

#include "posicast/analysis/predict.hpp"

namespace posicast {

struct PointToPoint {
  double distance = 1.0;        // signed: a negative distance moves backwards
  double speed = 1.0;           // > 0: the cruise speed |v|
  std::optional<double> accel;  // > 0: the ramps' |dv/dt|; none: the speed is stepped
};

// The velocity command from t = 0: ramps at accel to the speed, holds it, ramps to 0, covering
// `distance` exactly; a triangle (peak sqrt(|distance| accel) < speed) when the distance is too
// short to reach the speed. Throws ArgumentError ("distance", "speed", "accel") unless
// distance != 0, speed > 0, accel > 0 (all finite).
PiecewiseLinear point_to_point_command(const PointToPoint& move);

struct MoveOutcome {
  Prediction whole;             // of the whole move: R-value, simulation, the signal reaching G
  RValue start, stop;           // R of the start's and the stop's parts at the same t_f (whole = start + stop)
  double peak_speed = 0.0;      // of the command: the speed, or less for a triangle
  double commanded = 0.0;       // the command's distance (= the requested one)
  double travelled = 0.0;       // the integral of the drive's output: where the trolley stops
  double position_error = 0.0;  // travelled - commanded
  bool triangular = false;      // the peak speed stays below the speed asked for (too short to reach it)
  double duration = 0.0;        // of the command
  // The residual sway amplitude |R| / w_d (position units) for G of eq. (15): the payload's
  // swing relative to the trolley when the drive's output is the trolley velocity. None for
  // the plain oscillator, whose output is not a sway.
  std::optional<double> sway_amplitude;
};

// The exact integral of a velocity from rest up to time t: the distance covered by then.
double distance_at(const PiecewiseLinear& velocity, double t) noexcept;

// Throws ArgumentError("speed", ...) when a command at `speed` meets a dead-zone of the drive
// (the larger side) at least as wide and no inverse: the drive would pass nothing.
void require_outside_deadzone(double speed, const Drive& drive);

// `move.command` is replaced by point_to_point_command(p2p). The start's part is the drive's
// answer to the command's first ramp held at the peak speed; the stop's part the rest. Throws
// ArgumentError("speed", ...) when the speed is inside the drive's dead-zone (larger side)
// without an inverse (the drive passes nothing), or when the command changes faster than the
// shaped move's times resolve (1024 ulps of its end: a move of 1e-308 s beside a 1 s shaper);
// ArgumentError("distance", ...) when the move is so long that its times cannot resolve the
// shaper's impulses (3.3 ns apart at t = 1e10 s would merge; "accel" when its ramps make it so
// long); ArgumentError("speed", ...) when a number of the outcome overflows (a speed near the
// largest double); Error when the drive's output does not return to 0 (the trolley would not stop).
MoveOutcome rest_to_rest(Move move, const PointToPoint& p2p);

}  // namespace posicast
