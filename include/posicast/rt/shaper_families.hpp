#pragma once
// The design of each shaper family (docs/theory.md, "Shaper families", derives each one and
// says how it is solved). All return a unity-gain Shaper of their ShaperType, impulses from
// t = 0, or a Status; none throws, none is for the sample loop (they allocate the impulses).
// design_shaper() (rt/shaper.hpp) dispatches to them.
#include "posicast/rt/mode.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

// ZV-D^n (Singhose's ZVD family): the ZV shaper convolved n times with itself in closed form,
// A_j = C(n+1, j) K^j / (1 + K)^(n+1) at t_j = j pi/wd, K = e^{-zeta pi/sqrt(1 - zeta^2)}; n = 0 is
// ZV. Its V and first n derivatives in w vanish at the design mode. Status::bad_order past 32.
Expected<Shaper> design_zvd(const Mode& mode, unsigned n = 1);

// MZV: impulses at 0, 3/8 and 3/4 of the damped period, amplitudes proportional to 1 - 1/sqrt(2),
// (sqrt(2) - 1) K, (1 - 1/sqrt(2)) K^2 with K = e^{-(3/4) pi zeta/sqrt(1 - zeta^2)}.
Expected<Shaper> design_mzv(const Mode& mode);

// The EI family, solved from its defining constraints (to 1e-9) for zeta in [0, 0.3]:
// V(w) = residual_vibration at Mode(w, zeta) (the design damping held), Vtol in (0, 1).
//  ei: 3 impulses, V(w_m) = Vtol with dV/dw = 0 there, V = 0 at one w below and one above.
//  two_hump_ei: 4 impulses, V(w_m) = 0, a hump of height Vtol with zero slope each side, zeros beyond.
//  three_hump_ei: 5 impulses, humps of height Vtol at w_m and each side, zeros between and beyond.
// Status::bad_vtol, zeta_out_of_range, no_solution.
Expected<Shaper> design_ei(const Mode& mode, double vtol = 0.05);
Expected<Shaper> design_two_hump_ei(const Mode& mode, double vtol = 0.05);
Expected<Shaper> design_three_hump_ei(const Mode& mode, double vtol = 0.05);

// UM-ZV: amplitudes 1, -1, 1 (an on-off drive's pulses), times solved so that V(w_m) = 0; at
// zeta = 0, T/6 and T/3 (T = 2 pi/wn). Status::zeta_out_of_range where it has no solution.
Expected<Shaper> design_um_zv(const Mode& mode);

// SI: the shortest shaper with positive amplitudes whose V(w) <= vtol for every w/w_m in
// [band_low, band_high]. Status::bad_vtol, bad_band, zeta_out_of_range, no_solution.
Expected<Shaper> design_si(const Mode& mode, double vtol, double band_low, double band_high);

}  // namespace posicast
