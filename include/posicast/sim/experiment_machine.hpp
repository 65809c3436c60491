#pragma once
// "Your machine" on the virtual crane: what a user records and runs on a real one (docs/crane.md,
// "Your machine"). A log of an ordinary working session, from which posicast identify and
// identify-drive recover the sway mode and the drive; and one move with any shaper and inverse
// dead-zone, traced, with its residual swing measured from the camera.
// Contract: SI units; seeds make every run reproducible; throws Error on bad parameters.
#include <cstdint>
#include <optional>

#include "posicast/analysis/table.hpp"
#include "posicast/identify/sinusoid_fit.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/sim/crane.hpp"

namespace posicast {

// The log of a working session at the camera's rate: `holds` velocity commands of random level
// in [-H, H] (H = max_speed; some fall inside the dead-zone), each held 2 to 5 s, then a last
// step to H held while the payload swings freely for window_periods; through the dead-zone
// d_over_H * H (d_over_H in [0, 100], else ArgumentError "d_over_H") and the drive. Columns t, command, velocity (the
// drive's output with Gaussian encoder noise velocity_noise * H), sway (the camera: noise as params().noise).
Table machine_log(const VirtualCrane& crane, std::uint64_t seed, double d_over_H, int holds = 12,
                  double velocity_noise = 0.005);

// One velocity step of H through `shaper` (none: the ZV of the crane's mode), an inverse
// dead-zone d_m if given, and the dead-zone d_over_H * H: the trace every trace_dt (t, command,
// trolley_velocity, swing, swing_measured; the camera frame nearest to the row, empty on rows
// without one), and the residual swing measured as the experiments measure it (the camera's
// window fitted with the crane's mode: fit_amplitude).
struct CraneTrace {
  Table table;
  SinusoidFit residual;
};
CraneTrace trace_move(const VirtualCrane& crane, std::uint64_t seed, double d_over_H,
                      const std::optional<Shaper>& shaper = std::nullopt, std::optional<double> inverse = std::nullopt,
                      double trace_dt = 0.01);

}  // namespace posicast
