#pragma once
// posicast resonance: a machine's modes and the shaper to use from a resonance test's
// accelerometer log (identify/resonance.hpp), read row by row (Welch, identify/welch.hpp: the
// log is never held). posicast excite: the test signal (analysis/excitation.hpp), and with
// --response a virtual axis's accelerometer log of it (sim/resonance_test.hpp) in Klipper's raw
// CSV form. Errors about the data name the file.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "commands/report.hpp"

namespace posicast::cli {

enum class Axis : unsigned char { x, y, z, all };
std::span<const Axis> axes() noexcept;
std::string_view axis_name(Axis a) noexcept;

struct ResonanceRequest {
  std::string in;                             // CSV: Klipper's #time,accel_x,accel_y,accel_z or any log
  CsvColumns columns{};                       // dialect, --time-column; with column, the one signal read
  std::optional<std::string> column;          // --column: fit this column instead of the accelerometer's axes
  std::optional<std::string> command_column;  // the logged commanded acceleration: E(f) from it, not the sweep's
  Axis axis = Axis::all;                      // the accelerometer's axis fitted (all: the sum of the three PSDs)
  ResonanceOptions options{};                 // sweep, modes, scv
  double segment_seconds = 1.0;               // Welch segment: the power of two of samples at least this long
  std::optional<std::string> psd_out;         // --psd-out FILE.csv
};
// JSON: method "resonance", signal, samples, fs, duration, welch {window, overlap, segment,
// segments, resolution}, sweep, modes [{freq, zeta, freq_sigma, zeta_sigma, amplitude, gain}],
// excitation ("sweep", or the command column's name), noise {model, psd}, residual_rms, inflation, warnings,
// recommended {type, freq, zeta, impulses, vibration, smoothing, max_accel}, candidates [same].
Report resonance_report(const ResonanceRequest& request);

struct ExciteRequest {
  SweepTest sweep{};
  std::optional<PulseTest> pulse;  // --pulse WIDTH: a tap test instead of the sweep
  double dt = 1.0 / 3200.0;
  Profile profile = Profile::acceleration;
  std::string out;                 // CSV ("-": stdout)
  std::vector<AxisMode> response;  // --response F:ZETA:GAIN: a virtual axis's accelerometer log
  bool log_command = false;        // --log-command: and a column "command", the commanded acceleration
  double noise = 0.0;              // its white noise (standard deviation)
  std::uint64_t seed = 1;
};
// The profile as rows t,<profile>; with --response, Klipper's #time,accel_x,accel_y,accel_z (the
// axis in x, noise alone in y and z). JSON: samples, duration, kind, profile, out.
Report excite_report(const ExciteRequest& request);

}  // namespace posicast::cli
