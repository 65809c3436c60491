#pragma once
// The modes of a machine from a log of its response y to a logged input u (a crane's sway while
// the trolley moves, an axis answering its commanded motion): output-error identification. Each
// mode is a base-excited oscillator driven by the input's acceleration f,
//   q_k'' + 2 zeta_k wn_k q_k' + wn_k^2 q_k = f(t),
//   y(t) = offset + drift tau + sum_k [ gain_k q_k(t) + e^{-zeta_k wn_k tau} (a_k cos wd_k tau + b_k sin wd_k tau) ],
// tau = t - t_0, the last term the mode's free motion from whatever state the window starts in.
// f is u itself, u' or u'' as `input` names what was logged (acceleration, velocity, position),
// u taken linear between samples: q is the exact response to that (rt/plant.hpp's affine-input
// propagation, advance_companion), sampled at the log's times. A pendulum of length L whose
// pivot moves with velocity u answers theta'' + 2 zeta wn theta' + wn^2 theta = -u'/L: fitted
// with input velocity, gain = -1/L (theta in rad, u in m/s), so a crane's fit also measures its
// rope. Start: the peaks of the response's periodogram and of its ratio to the input's, refined
// on a grid of frequency and damping with the linear part solved exactly; Levenberg-Marquardt on
// all parameters with the bounds 0 < wd < Nyquist and zeta > -0.5; each further mode from the
// previous fit's residual; then the noise modelled as in fit_modes (src/identify/gls.hpp).
// Contract: t in s, strictly increasing, finite, as long as y and u; steps within 1e-9 of one
// another are propagated with one step's coefficients (the response's error from that is below
// the rounding of a log's decimal times). Pure; allocates its work; throws Error as stated.
#include <cstddef>
#include <span>
#include <string_view>

#include "posicast/identify/mode_fit.hpp"

namespace posicast {

// What the input column holds: the base's acceleration, velocity or position.
enum class InputKind : unsigned char { acceleration, velocity, position };
std::string_view input_kind_name(InputKind kind) noexcept;  // "acceleration", "velocity", "position"
std::span<const InputKind> input_kinds() noexcept;          // every kind, for the interfaces' choices

// Fits `modes` (1 to max_modes) modes; method FitMethod::forced, each mode's gain and gain_sigma
// set. Throws Error as fit_modes does and when the input does not move (its range below 1e-12 of
// its magnitude, or constant as `input` takes it: a constant velocity has no acceleration). A mode
// whose gain is within 3 sigma of 0 is not driven by the input: a warning says so (the fit is a
// free decay in effect) unless its free motion is not significant either, when it throws.
ModeFit fit_forced_modes(std::span<const double> t, std::span<const double> y, std::span<const double> u,
                         InputKind input, std::size_t modes = 1);

}  // namespace posicast
