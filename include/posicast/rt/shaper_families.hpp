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
// Newton on amplitudes, times and the unknown hump/zero frequencies, continued in zeta from
// Singhose's closed forms at zeta = 0 (docs/theory.md, "The EI family and UM-ZV"). Each result is
// checked: every constraint to 1e-9, amplitudes > 0, times increasing, V <= Vtol between the
// outer zeros. Where it solves (measured, tests/rt/test_shaper_ei.cpp):
//  - every zeta in [0, 0.3]: vtol in [1e-3, 0.2] (ei), [1e-3, 0.09] (2hump_ei), [1e-3, 0.035]
//    (3hump_ei). So 3hump_ei at the default 0.05 reaches only zeta ~0.277.
//  - at zeta = 0 every vtol in [1e-3, 1); above, up to a vtol_max(zeta) where the family's branch
//    folds (an outer zero runs off and the system turns singular):
//      zeta        0.05  0.10  0.15  0.20   0.25   0.30
//      ei          0.77  0.60  0.46  0.35   0.27   0.21
//      2hump_ei    0.58  0.37  0.24  0.20   0.13   0.09
//      3hump_ei    0.42  0.26  0.16  0.099  0.064  0.038
//  - vtol < 1e-3: no_solution (the zeros and humps merge into ZV-D^k's multiple zero; use zvd).
// Status::bad_vtol unless 0 < vtol < 1, zeta_out_of_range past 0.3, no_solution beyond the above.
Expected<Shaper> design_ei(const Mode& mode, double vtol = 0.05);
Expected<Shaper> design_two_hump_ei(const Mode& mode, double vtol = 0.05);
Expected<Shaper> design_three_hump_ei(const Mode& mode, double vtol = 0.05);

// UM-ZV: amplitudes 1, -1, 1 (an on-off drive's pulses; gain 1), times t2 < t3 solved so that
// 1 - e^{lambda t2} + e^{lambda t3} = 0, lambda = wn (zeta + i sqrt(1 - zeta^2)), i.e. V(w_m) = 0;
// at zeta = 0, T/6 and T/3 (T = 2 pi/wn). Newton continued in zeta from there. The solution
// exists for zeta up to ~0.95, but t3 - t2 -> 0 (0.0057 T at 0.8, 7e-5 T at 0.94): the design is
// refused, Status::zeta_out_of_range, for zeta > 0.8.
Expected<Shaper> design_um_zv(const Mode& mode);

// SI: the shortest shaper with positive amplitudes whose V(w) <= vtol for every w/w_m in
// [band_low, band_high] (0 < low < high <= 20 low, zeta in [0, 0.3]). A grid LP, then a KKT
// polish (equiripple, continuous times). Where the polish does not certify (or lands on a far
// KKT point, > 1.2x the LP's duration), the fallback: the shortest grid-LP train (impulses as
// they are on a grid of 10 times per half period of the band's highest frequency) whose bound of
// V over the whole band (samples plus a curvature bound between them, 0.4% of vtol) is <= vtol.
// Its V stays slightly below vtol and it is slightly longer than the optimum: measured 0.05-0.2%
// against the polished design (the time grid, the 0.4% margin, the 1e-3 search on T), and
// within 1.02x of a finer reference grid LP. Every result is verified: V <= vtol (1 + 1e-9) on
// 4001 ratios and at the refined maxima. Status::no_solution past 40 half periods of the band's
// highest damped frequency, past 64 impulses, or when it cannot be certified (not seen within
// those limits), and at once for vtol < 1e-10 (its search grows without bound there: SI takes
// vtol in [1e-10, 1)). Design time (Release): a few ms for 0.7:1.3 at vtol 0.05; wide bands (0.3:3.0,
// 0.2:4.0) up to ~1-2 s. Status::bad_vtol, bad_band, zeta_out_of_range, no_solution.
Expected<Shaper> design_si(const Mode& mode, double vtol, double band_low, double band_high);

}  // namespace posicast
