#pragma once
// A shaper's smoothing and the acceleration it allows, as Klipper defines them
// (klippy/extras/shaper_calibrate.py: _get_shaper_smoothing, find_shaper_max_accel), written here
// from those definitions, and its remaining vibration over a spectrum (_estimate_remaining_vibrations).
//
// Smoothing (mm, for accelerations in mm/s^2 and velocities in mm/s): with amplitudes A_i
// normalized by D = sum A_i, times T_i and the shaper's time shift ts = sum A_i T_i / D, a toolhead
// turning a 90-degree corner at square-corner velocity scv with acceleration `accel` is offset by
//   offset_90  = sqrt(2) / D * sum_{T_i >= ts} A_i (scv + accel/2 (T_i - ts)) (T_i - ts)
// and one reversing (180 degrees) by offset_180 = 1/D * sum_i A_i accel/2 (T_i - ts)^2;
// the smoothing is the larger. Klipper's defaults: accel 5000 mm/s^2, scv 5 mm/s.
// max_accel: the largest accel whose smoothing is at most target_smoothing (Klipper: 0.12 mm).
// Both offsets are affine in accel, so it is solved exactly (Klipper bisects to 1e-8 mm/s^2 for
// the same number); 0 when even accel -> 0 smooths more than the target (scv too large).
// Preconditions: at least one impulse, sum A_i != 0, finite values; scv >= 0, accel >= 0,
// target_smoothing > 0. Throws ArgumentError otherwise.
#include <span>

#include "posicast/rt/mode.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

inline constexpr double klipper_accel = 5000.0;           // mm/s^2, _get_shaper_smoothing's default
inline constexpr double klipper_scv = 5.0;                // mm/s, square_corner_velocity's default
inline constexpr double klipper_target_smoothing = 0.12;  // mm, find_shaper_max_accel's target

double shaper_smoothing(std::span<const Impulse> impulses, double accel = klipper_accel, double scv = klipper_scv);
double shaper_max_accel(std::span<const Impulse> impulses, double scv = klipper_scv,
                        double target_smoothing = klipper_target_smoothing);

// Klipper's attenuation of a vibration of frequency f and damping zeta by the shaper:
// |sum A_i e^{-zeta w (T_n - T_i)} e^{i w_d T_i}| / D, w = 2 pi f (its _estimate_shaper).
double shaper_attenuation(std::span<const Impulse> impulses, double f_hz, double zeta);

// Klipper's remaining vibrations of a spectrum psd at freqs (same size) after the shaper, for a
// vibration damping zeta: the part of psd above max(psd)/20 (a shaper reduces vibration at most
// 20 times) that the attenuation leaves, sum max(att psd - thr, 0) / sum max(psd - thr, 0);
// 0 for a spectrum of zeros.
double remaining_vibration(std::span<const Impulse> impulses, std::span<const double> freqs,
                           std::span<const double> psd, double zeta);
// The same from the attenuation already computed at each point (attenuation.size() == psd.size()).
double remaining_vibration(std::span<const double> attenuation, std::span<const double> psd);

}  // namespace posicast
