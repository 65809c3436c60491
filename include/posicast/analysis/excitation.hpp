#pragma once
// The test signals of a resonance test, as a printer's firmware runs them (Klipper's
// TEST_RESONANCES / SHAPER_CALIBRATE, resonance_tester.py's vibration pulses), and the
// spectrum of their acceleration that a resonance analysis (identify/resonance.hpp) divides out.
//
// Sweep: from f = lo, each half period 1/(2f) is two quarter-period segments of constant
// acceleration +-A(f), A(f) = accel_per_hz * f, the sign alternating between half periods
// (+A, -A, -A, +A, ...: a square wave of frequency f in acceleration, a triangle in velocity of
// amplitude accel_per_hz / 4, zero mean); after each half period f grows by rate / (2 f), so f
// rises at `rate` Hz/s, until f > hi. Klipper's current defaults: lo 5, hi 135 Hz, rate 1 Hz/s,
// accel_per_hz 60 (mm/s^2)/Hz. (Klipper's slow "sweeping" side motion, period 1.2 s, lies
// below the band and is not generated.)
// Pulse (a tap test): acceleration +A for width/2, then -A for width/2, then rest until
// `duration`: a move of A width^2 / 4 whose spectrum is broad up to about 1/width.
// Units: s, Hz, and the acceleration's unit (mm/s^2 for a printer; velocity and position in
// that unit times s and s^2). Contract: every function checks its arguments and throws
// ArgumentError naming the one at fault ("rate", "accel_per_hz", "dt", ...).
#include <cstddef>
#include <functional>
#include <string_view>
#include <vector>

namespace posicast {

struct SweepTest {
  double lo = 5.0;             // Hz, > 0
  double hi = 135.0;           // Hz, > lo
  double rate = 1.0;           // Hz/s, > 0
  double accel_per_hz = 60.0;  // acceleration per Hz of the sweep's frequency, > 0
};

struct PulseTest {
  double accel = 1000.0;  // the pulse's acceleration, > 0
  double width = 0.005;   // s, > 0
  double duration = 2.0;  // s of log, >= width
};

// One segment of constant acceleration, ending at t_end (the previous one's end is its start).
struct AccelSegment {
  double t_end = 0.0;
  double accel = 0.0;
  double freq = 0.0;  // the sweep's frequency in it (0 for a pulse's)
};

// Throws ArgumentError unless the parameters are as stated above.
void check_sweep(const SweepTest& sweep);
void check_pulse(const PulseTest& pulse);
std::vector<AccelSegment> sweep_segments(const SweepTest& sweep);
std::vector<AccelSegment> pulse_segments(const PulseTest& pulse);
double sweep_duration(const SweepTest& sweep);  // s: the last segment's end

enum class Profile : unsigned char { acceleration, velocity, position };
std::string_view profile_name(Profile p) noexcept;  // "acceleration", "velocity", "position"

// The profile sampled exactly (piecewise-constant acceleration integrated in closed form) at
// t = 0, dt, 2 dt, ... up to the last segment's end: at = acceleration, velocity or position.
// Calls out(t, a, v, x) per sample (so a long test is never held). dt > 0 and finite; throws
// ArgumentError("dt") if the test would take more than max_samples samples.
void sample_profile(const std::vector<AccelSegment>& segments, double dt,
                    const std::function<void(double t, double a, double v, double x)>& out,
                    std::size_t max_samples = 200'000'000);

// The one-sided power spectral density of the sweep's acceleration (unit^2/Hz) averaged over a
// log of `log_duration` s, at frequency f: its fundamental (amplitude 4 A(f) / pi) spends 1/rate
// s in each Hz, so 8 A(f)^2 / (pi^2 rate log_duration) for lo <= f <= hi, 0 outside (the odd
// harmonics, 1/k^5 of it at k f, are left out).
double sweep_psd(const SweepTest& sweep, double f, double log_duration) noexcept;

}  // namespace posicast
