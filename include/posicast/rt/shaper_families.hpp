#pragma once
// The design of each shaper family (docs/theory.md, "Shaper families", derives each one and
// says how it is solved), and each family's descriptor, ShaperFamily: the one place that says
// what a family is called, which parameters it takes with their ranges and defaults, and how it
// is designed. The registry shaper_families() lists them; the names, design_shaper() (rt/shaper.hpp),
// the C interface, range design, the sweeps, the CLI's options and the tests read it.
// The designs return a unity-gain Shaper of their ShaperType, impulses from t = 0, or a Status;
// none throws, none is for the sample loop (they allocate the impulses). The descriptors are
// constexpr data (no allocation); every family's Shaper runs in every stream (rt/*_stream.hpp).
#include <optional>
#include <span>
#include <string_view>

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
// at zeta = 0, T/6 and T/3 (T = 2 pi/wn). Newton continued in zeta from there (the EI family's
// solver with the amplitudes given, as for every unity-magnitude family below). The solution
// exists for zeta up to ~0.95, but t3 - t2 -> 0 (0.0057 T at 0.8, 7e-5 T at 0.94): the design is
// refused, Status::zeta_out_of_range, for zeta > 0.8.
Expected<Shaper> design_um_zv(const Mode& mode);

// The unity-magnitude (UM) families: amplitudes +1, -1, +1, ... (odd count, gain 1: what an
// on-off drive can realize, its command's levels for a step are 0 and H), the times solved from
// the same constraints as their positive counterparts, with the EI family's Newton and
// continuation (the amplitudes given instead of unknown); docs/theory.md, "Unity-magnitude and
// specified-negative-amplitude shapers". V(w) as above (the design damping held):
//  um_zvd: 5 impulses, V(w_m) = 0 and dV/dw(w_m) = 0. At zeta = 0: 0, 0.089513, 0.366234,
//    0.642955, 0.732468 T (Singhose's 0.08945, 0.36613, 0.64277, 0.73228 T to his 4 digits).
//  um_ei: 5 impulses, V(w_m) = Vtol with zero slope, a zero below and one above.
//  um_two_hump_ei ("um_2hump_ei"): 7 impulses, V(w_m) = 0, a hump of height Vtol each side, zeros
//    beyond; um_three_hump_ei ("um_3hump_ei"): 9 impulses, humps of height Vtol at w_m and each side.
// Started at zeta = 0 from Singhose's published solutions (Vtol = 0.05), continued there in Vtol
// to the one asked for, then in zeta. Every result is verified like the EI family's: every
// constraint to 1e-9, times increasing, V <= Vtol between the outer zeros. Each is shorter than its
// positive counterpart (zeta = 0, Vtol = 0.05: 0.7325 T against ZVD's 1 T, 0.7367 against EI's
// 1 T, 1.1865 against 2hump_ei's 1.5 T, 1.6621 against 3hump_ei's 2 T). Where they solve
// (measured, tests/rt/test_shaper_um.cpp): every Vtol in [1e-3, 0.3] for every zeta up to the
// family's zeta_max: 0.5 (um_zvd, um_ei), 0.4 (um_2hump_ei), 0.3 (um_3hump_ei). The solutions go on
// further, but the shortest interval between two impulses closes (um_zvd 0.0077 T at zeta 0.5,
// 0.0008 T at 0.7; um_2hump_ei 0.0082 T at 0.4, 0.0033 T at 0.5; um_3hump_ei 0.0092 T at 0.3,
// 0.0007 T at 0.5): Status::zeta_out_of_range past zeta_max, as for um_zv. Status::bad_vtol unless
// 0 < vtol < 1, no_solution below vtol 1e-3 (the zeros merge into UM-ZVD's double zero) or where
// the path folds (large Vtol at large zeta).
//
// Through a nonlinear drive (docs/theory.md, "Through a dead-zone: where UM holds"): for a step of
// H the UM staircase's levels are 0 and H only, so any static block f with f(0) = 0 (a dead-zone
// d < H, symmetric or not, an inverse dead-zone, a saturation below H, a drive that passes nothing
// negative, and chains of them) passes it as f(H)/H times itself: |R| = |f(H)| V(w_m), zero at the
// design mode for um_zv, um_zvd, um_2hump_ei (measured <= 1.1e-15 H; the others leave f(H) Vtol).
// It fails (measured |R|/H, zeta 0.05, d = 0.3, um_zv / um_zvd / um_2hump_ei) once the signal's
// levels are no longer 0 and f(H): a rate limit whose ramps (H - d)/rate are longer than the
// shortest interval between impulses (3x: 0.32 / 0.38 / 0.090; 0.5x: still ~1e-16), backlash
// b = 0.1 (0.090 / 0.079 / 0.069), a command that is not a step (a trapezoidal velocity move of 3
// periods through d = 0.3: 0.35 / 0.091 / 0.082 of the speed), a drive that cannot reverse under a
// move shorter than the shaper (its shaped velocity goes negative: 0.58 / 0.13 / 0.12), and a
// shaper that is not UM (sna_zvd, levels 1 and 1 - N: d = 0.1 leaves d e^{-sigma t_n} = 0.078).
Expected<Shaper> design_um_zvd(const Mode& mode);
Expected<Shaper> design_um_ei(const Mode& mode, double vtol = 0.05);
Expected<Shaper> design_um_two_hump_ei(const Mode& mode, double vtol = 0.05);
Expected<Shaper> design_um_three_hump_ei(const Mode& mode, double vtol = 0.05);

// UM-SI: the shortest unity-magnitude shaper (amplitudes +1, -1, ..., +1, gain 1, at most 9
// impulses, each at least 0.005 T after the one before) with V <= vtol for every w/w_m in
// [band_low, band_high], the design damping held: a semi-infinite program in the impulse times,
// started from each of um_zv, um_zvd, um_ei, um_2hump_ei, um_3hump_ei placed to cover the band (its
// V <= vtol interval's low edge on band_low), brought into an optimum's basin by a few steps of
// trust-region sequential linear programming on a lattice of times, then solved at its KKT point
// (the active peaks at vtol, gaps at 0.005 T) by Newton to machine precision
// (src/rt/shaper_um_si.cpp, docs/theory.md "UM-SI"). The result is the shortest candidate,
// optimized or start, with V <= vtol (1 + 1e-9) on 4001 ratios of the band: never longer than the
// shortest covering family, and shorter between the families' natural widths (zeta 0, vtol 0.05:
// 0.95:1.05 0.5763 T against 0.6309 T; 0.8:1.2 0.8576 against 0.9646; zeta 0.05, 0.8:1.2: 0.7892
// against 0.9418), and than si (0.9:1.1: 0.6658 T against 0.8877 T). Deterministic in the inputs'
// last bits as measured: a 1-ulp change of a band edge, zeta or vtol gives the same impulses to
// 1e-9 on 24 seeded cases (tests/rt/test_shaper_um.cpp) and 40 more of another seed. A
// local optimum: a shorter UM sequence may exist. A band no family covers (wider than
// um_3hump_ei's at vtol, ratio ~2.1 at 0.05): Status::no_solution. Status::bad_vtol, bad_band (as
// si: valid_band), zeta_out_of_range past 0.5, no_solution below vtol 1e-3. A few milliseconds
// (docs/performance.md, "UM-SI design").
Expected<Shaper> design_um_si(const Mode& mode, double vtol, double band_low, double band_high);

// SNA-ZVD (specified negative amplitude): amplitudes 1, -N, N, -N, N with N given (gain 1; the
// step's levels 1, 1 - N, 1, 1 - N, 1 times H, so for N < 1 the command never reverses nor
// exceeds H), times solved for V(w_m) = 0 and dV/dw(w_m) = 0 as um_zvd, which it is at N = 1.
// This amplitude pattern is this project's reading of Singhose's SNA shapers (the negative
// impulses' amplitude specified, the command bounded by the step; the paper itself was not at
// hand): started from um_zvd at N = 1, continued in N at zeta = 0, then in zeta. Solved for N in
// [0.75, 2] (below ~0.73 the first two impulses merge) and every zeta up to 0.5 (the shortest
// interval 0.0039 T at N = 2, 0.0101 T at N = 0.75). Duration at zeta = 0: 0.8216 T (N = 0.75),
// 0.7325 T (1), 0.6933 T (1.5), 0.6789 T (2). Status::bad_impulse for N outside [0.75, 2],
// zeta_out_of_range past 0.5, no_solution where the path fails (not seen in those ranges). The
// registry's sna_zvd takes N as ShaperDesign::negative (sna_negative_min/max/default in
// rt/shaper.hpp): the CLI's --negative, Python's negative=, the C params' negative.
Expected<Shaper> design_sna_zvd(const Mode& mode, double negative = sna_negative_default);

// SI: the shortest shaper with positive amplitudes whose V(w) <= vtol for every w/w_m in
// [band_low, band_high] (0 < low < high <= 20 low, zeta in [0, 0.3]). A coarse grid LP (impulses
// on 10 times per half period of the band's highest frequency) finds where the impulses are;
// a refined LP (8 columns per coarse step around each of them, constraints exchanged on the
// continuous band) gives the optimum: the shortest T whose refined train keeps V <= vtol, to
// 1e-7 relative. Its O(step^2) grid error is 64 times the coarse one's: measured within
// 1.3e-5 (relative) of an independent LP (scipy's HiGHS on 200 times per period) on 16 bands
// from 0.8:1.2 to 1:3, vtol 0.05 and 0.01, zeta 0 and 0.05 (tests/rt/test_shaper_si.cpp, which
// asserts 0.05%; docs/theory.md derives the method). The impulses are the refined LP's as they
// are (neighbouring columns may both carry an impulse). Should the refined LP fail (not seen),
// the former path: a KKT polish of the coarse solution, then the certified coarse grid LP
// (0.05-0.3% longer). Every result is verified: V <= vtol (1 + 1e-9) on 4001 ratios and at the
// refined maxima. Every band up to max_band_ratio (20:1) is designed at vtol 0.05 and zeta in
// [0, 0.3] (tests/rt/test_shaper_si.cpp, DesignsBandsUpToTwentyToOne). Status::no_solution past
// 40 half periods of the band's highest damped frequency or 4 of its lowest, whichever is longer,
// past 64 impulses (20:1 at vtol 0.01 needs 71), or when it cannot be certified, and at once for vtol < 1e-10 (its
// search grows without bound there: SI takes vtol in [1e-10, 1)). Its cost grows with the band's
// width and 1/vtol (docs/performance.md, "SI design"). Status::bad_vtol, bad_band,
// zeta_out_of_range, no_solution.
Expected<Shaper> design_si(const Mode& mode, double vtol, double band_low, double band_high);

// ZV-D^n's order n: 1 .. max_design_order (0 is ZV itself; Status::bad_order past it).
inline constexpr unsigned max_design_order = 32;
// A band [low, high] of frequency ratios: 0 < low < high <= max_band_ratio * low (Status::bad_band).
inline constexpr double max_band_ratio = 20.0;
// The band at a mode of natural frequency wn: as above, and both edges' frequencies (low wn,
// high wn) valid ones (valid::natural_frequency), so that no design time overflows.
constexpr bool valid_band(double wn, double low, double high) noexcept {
  return low > 0.0 && high > low && high <= max_band_ratio * low && valid::natural_frequency(low * wn) &&
         valid::natural_frequency(high * wn);
}

// One family: its name, its design and what the design takes. A parameter it does not take is
// ignored in ShaperDesign.
struct ShaperFamily {
  ShaperType type = ShaperType::none;
  std::string_view name;  // shaper_type_name's, parse_shaper_type's and the CLI's --shaper
  std::string_view help;  // one line: what the family is
  // The family's shaper for the mode, from the parameters it takes (design_shaper() has put the
  // family's own order where ShaperDesign::order is 0).
  Expected<Shaper> (*design)(const Mode& mode, const ShaperDesign& design) = nullptr;
  // Solved for zeta in [0, zeta_max] (Status::zeta_out_of_range above); 1: for every Mode's zeta.
  double zeta_max = 1.0;
  unsigned order = 0;     // > 0: takes ShaperDesign::order, n in [1, max_design_order], this one by default
  bool vtol = false;      // takes ShaperDesign::vtol in (0, 1), ShaperDesign{}.vtol by default
  double vtol_min = 0.0;  // the smallest vtol it solves for (Status::no_solution below)
  bool band = false;      // takes the band (no default: it needs one), max_band_ratio wide at most
  // Takes ShaperDesign::negative, SNA's N in [sna_negative_min, sna_negative_max] (default
  // sna_negative_default); a design out of that range is Status::bad_impulse.
  bool negative_amplitude = false;
  // What a Status::no_solution asks to change.
  ShaperParameter unsolved = ShaperParameter::zeta;
  // Parameters it designs for at zeta = 0 and the damping it solves: its defaults and, where it
  // takes one, a band (the tests' batteries and the demo sweeps of every family use these).
  ShaperDesign example{};
  // It has negative impulses (unity-magnitude, SNA): a drive must reproduce the shaped command's
  // reversals for them to work (docs/theory.md, "Unity-magnitude and SNA shapers").
  bool negative = false;
  bool c_api = true;       // posicast.h names it (POSICAST_SHAPER_...) and posicast_design_shaper makes it
  bool error_map = false;  // one of the families of sweep_error_map (the report's frequency x dead-zone map)

  constexpr bool takes(ShaperParameter p) const noexcept {
    switch (p) {
      case ShaperParameter::zeta: return true;
      case ShaperParameter::order: return order > 0;
      case ShaperParameter::vtol: return vtol;
      case ShaperParameter::band: return band;
      case ShaperParameter::negative: return negative_amplitude;
    }
    return false;
  }
};

namespace detail {
// Each family's design on the common signature.
inline Expected<Shaper> identity(const Mode&, const ShaperDesign&) { return Shaper(); }
inline Expected<Shaper> zv(const Mode& m, const ShaperDesign&) { return design_zv(m); }
inline Expected<Shaper> zvd(const Mode& m, const ShaperDesign& d) { return design_zvd(m, d.order); }
inline Expected<Shaper> mzv(const Mode& m, const ShaperDesign&) { return design_mzv(m); }
inline Expected<Shaper> ei(const Mode& m, const ShaperDesign& d) { return design_ei(m, d.vtol); }
inline Expected<Shaper> two_hump_ei(const Mode& m, const ShaperDesign& d) { return design_two_hump_ei(m, d.vtol); }
inline Expected<Shaper> three_hump_ei(const Mode& m, const ShaperDesign& d) { return design_three_hump_ei(m, d.vtol); }
inline Expected<Shaper> um_zv(const Mode& m, const ShaperDesign&) { return design_um_zv(m); }
inline Expected<Shaper> si(const Mode& m, const ShaperDesign& d) {
  return design_si(m, d.vtol, d.band_low, d.band_high);
}
inline Expected<Shaper> um_zvd(const Mode& m, const ShaperDesign&) { return design_um_zvd(m); }
inline Expected<Shaper> um_ei(const Mode& m, const ShaperDesign& d) { return design_um_ei(m, d.vtol); }
inline Expected<Shaper> um_two_hump_ei(const Mode& m, const ShaperDesign& d) {
  return design_um_two_hump_ei(m, d.vtol);
}
inline Expected<Shaper> um_three_hump_ei(const Mode& m, const ShaperDesign& d) {
  return design_um_three_hump_ei(m, d.vtol);
}
inline Expected<Shaper> um_si(const Mode& m, const ShaperDesign& d) {
  return design_um_si(m, d.vtol, d.band_low, d.band_high);
}
inline Expected<Shaper> sna_zvd(const Mode& m, const ShaperDesign& d) { return design_sna_zvd(m, d.negative); }
}  // namespace detail

// The registry, in the order the CLI lists the families; a family added here is designed, named,
// offered by the CLI and run through the tests' batteries.
inline constexpr ShaperFamily shaper_family_table[] = {
    {.type = ShaperType::none,
     .name = "none",
     .help = "no shaping: one unit impulse at t = 0",
     .design = detail::identity},
    {.type = ShaperType::zv,
     .name = "zv",
     .help = "zero vibration: 2 impulses, half a damped period",
     .design = detail::zv,
     .error_map = true},
    {.type = ShaperType::zvd,
     .name = "zvd",
     .help = "ZV-D^n: V and its first n derivatives zero at the mode",
     .design = detail::zvd,
     .order = 1,
     .error_map = true},
    {.type = ShaperType::zvdd,
     .name = "zvdd",
     .help = "ZV-D^2: 4 impulses, one damped period and a half",
     .design = detail::zvd,
     .order = 2},
    {.type = ShaperType::mzv,
     .name = "mzv",
     .help = "modified ZV: 3 impulses over 3/4 of a damped period",
     .design = detail::mzv},
    {.type = ShaperType::ei,
     .name = "ei",
     .help = "extra-insensitive: one hump of height vtol at the mode",
     .design = detail::ei,
     .zeta_max = 0.3,
     .vtol = true,
     .vtol_min = 1e-3,
     .unsolved = ShaperParameter::vtol,
     .error_map = true},
    {.type = ShaperType::two_hump_ei,
     .name = "2hump_ei",
     .help = "EI with V = 0 at the mode between two humps",
     .design = detail::two_hump_ei,
     .zeta_max = 0.3,
     .vtol = true,
     .vtol_min = 1e-3,
     .unsolved = ShaperParameter::vtol},
    {.type = ShaperType::three_hump_ei,
     .name = "3hump_ei",
     .help = "EI with three humps, the middle one at the mode",
     .design = detail::three_hump_ei,
     .zeta_max = 0.3,
     .vtol = true,
     .vtol_min = 1e-3,
     .unsolved = ShaperParameter::vtol},
    {.type = ShaperType::um_zv,
     .name = "um_zv",
     .help = "unity-magnitude ZV: amplitudes 1, -1, 1 (on-off drives)",
     .design = detail::um_zv,
     .zeta_max = 0.8,
     .negative = true},
    {.type = ShaperType::si,
     .name = "si",
     .help = "specified insensitivity: the shortest with V <= vtol over a band",
     .design = detail::si,
     .zeta_max = 0.3,
     .vtol = true,
     .vtol_min = 1e-10,
     .band = true,
     .unsolved = ShaperParameter::band,
     .example = {.band_low = 0.8, .band_high = 1.2}},
    {.type = ShaperType::um_zvd,
     .name = "um_zvd",
     .help = "unity-magnitude ZVD: 1, -1, 1, -1, 1 with V and dV/dw zero at the mode",
     .design = detail::um_zvd,
     .zeta_max = 0.5,
     .negative = true},
    {.type = ShaperType::um_ei,
     .name = "um_ei",
     .help = "unity-magnitude EI: 5 impulses +-1, one hump of height vtol at the mode",
     .design = detail::um_ei,
     .zeta_max = 0.5,
     .vtol = true,
     .vtol_min = 1e-3,
     .unsolved = ShaperParameter::vtol,
     .negative = true},
    {.type = ShaperType::um_two_hump_ei,
     .name = "um_2hump_ei",
     .help = "unity-magnitude 2-hump EI: 7 impulses +-1, V = 0 at the mode",
     .design = detail::um_two_hump_ei,
     .zeta_max = 0.4,
     .vtol = true,
     .vtol_min = 1e-3,
     .unsolved = ShaperParameter::vtol,
     .negative = true},
    {.type = ShaperType::um_three_hump_ei,
     .name = "um_3hump_ei",
     .help = "unity-magnitude 3-hump EI: 9 impulses +-1, the middle hump at the mode",
     .design = detail::um_three_hump_ei,
     .zeta_max = 0.3,
     .vtol = true,
     .vtol_min = 1e-3,
     .unsolved = ShaperParameter::vtol,
     .negative = true},
    {.type = ShaperType::um_si,
     .name = "um_si",
     .help = "unity magnitude with V <= vtol over a band: the shortest +-1 train found (<= 9)",
     .design = detail::um_si,
     .zeta_max = 0.5,
     .vtol = true,
     .vtol_min = 1e-3,
     .band = true,
     .unsolved = ShaperParameter::band,
     .example = {.band_low = 0.9, .band_high = 1.1},
     .negative = true},
    {.type = ShaperType::sna_zvd,
     .name = "sna_zvd",
     .help = "specified-negative-amplitude ZVD: 1, -N, N, -N, N (N: negative, default 0.8)",
     .design = detail::sna_zvd,
     .zeta_max = 0.5,
     .negative_amplitude = true,
     .negative = true},
};

constexpr std::span<const ShaperFamily> shaper_families() noexcept { return shaper_family_table; }

// The family's descriptor; nullptr for a type without one (custom).
constexpr const ShaperFamily* find_shaper_family(ShaperType type) noexcept {
  for (const ShaperFamily& f : shaper_family_table)
    if (f.type == type) return &f;
  return nullptr;
}

// The parameter a refusal of the family's design blames; nullopt for a Status no parameter
// explains (bad_wn, ...).
constexpr std::optional<ShaperParameter> refused_parameter(const ShaperFamily& family, Status status) noexcept {
  switch (status) {
    case Status::bad_zeta:
    case Status::zeta_out_of_range:
    case Status::zeta_too_close_to_one: return ShaperParameter::zeta;
    case Status::bad_order: return ShaperParameter::order;
    case Status::bad_vtol: return ShaperParameter::vtol;
    case Status::bad_band: return ShaperParameter::band;
    case Status::no_solution: return family.unsolved;
    case Status::bad_impulse:
      return family.negative_amplitude ? std::optional(ShaperParameter::negative) : std::nullopt;
    default: return std::nullopt;
  }
}
// The same for a refusal of `design`: a no_solution below the family's vtol_min blames vtol
// (um_si's and si's others blame the band).
constexpr std::optional<ShaperParameter> refused_parameter(const ShaperFamily& family, Status status,
                                                           const ShaperDesign& design) noexcept {
  if (status == Status::no_solution && family.vtol && design.vtol < family.vtol_min) return ShaperParameter::vtol;
  return refused_parameter(family, status);
}

}  // namespace posicast
