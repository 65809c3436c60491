#pragma once
// The paper's experimental procedures on the virtual crane, measured as the paper measured:
// residual swing amplitudes fitted to camera samples only, never read from the simulator.
//  - Sec. 3.2 steps (1)-(4): a step of H with d = 0 gives H P^_unit; ZV-shaped steps for a set of
//    dead-zone widths give P^_ynp; their ratios are compared with eq. (12) (Fig. 11).
//  - Sec. 4.2: ZV-shaped steps through an inverse dead-zone d_m = d (1 + E) (Fig. 16).
// Contract: deterministic for a seed; H = max_speed (m/s), d in m/s; each trial one integration
// of the crane (its cost: docs/performance.md). Throws Error on bad grids or an unmeasurable reference move.
#include <cstdint>
#include <optional>
#include <vector>

#include "posicast/analysis/table.hpp"
#include "posicast/identify/sinusoid_fit.hpp"
#include "posicast/sim/crane.hpp"

namespace posicast {

struct CraneTrial {
  double d_over_H = 0.0;
  std::optional<double> E;     // relative error of the inverse dead-zone (eq. 27), if used
  double measured = 0.0;       // P^_ynp / (H P^_unit) from the camera fits
  double uncertainty = 0.0;    // half-width of its 95% interval (1.96 sigma)
  double theory = 0.0;         // the paper's prediction: eq. (12), or eq. (26) with an inverse
  double theory_linear = 0.0;  // eq. (16) for the real drive: exact R-values of the linear model
  SinusoidFit fit;             // of this trial's camera samples
};

struct CraneExperiment {
  CraneParams crane;
  std::uint64_t seed = 0;
  SinusoidFit unit;  // step (1): the unshaped step of H with d = 0, all 5 parameters
  std::vector<CraneTrial> trials;
};

// Fig. 11: ZV-shaped steps for d/H at `points` values evenly spaced in [0, 1] (points >= 2).
CraneExperiment deadzone_experiment(const VirtualCrane& crane, std::uint64_t seed, int points = 11);

// The trials of Fig. 16 (Sec. 4.2): every d/H with every relative error E of the inverse.
struct MitigationGrid {
  std::vector<double> d_over_H{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};  // each > 0
  std::vector<double> E{0.1, 0.2, 0.3, 0.5, -0.1, -0.2, -0.3, -0.5};               // each >= -1
};

// Fig. 16: ZV-shaped steps through inverse dead-zones d_m = d (1 + E) (eq. 27).
CraneExperiment mitigation_experiment(const VirtualCrane& crane, std::uint64_t seed, const MitigationGrid& grid = {});

// Fig. 10 (one ZV-shaped move, traced) is trace_move in sim/experiment_machine.hpp.

Table trials_table(const CraneExperiment& experiment);  // d_over_H, E, measured, ...

// The measurement every procedure shares (docs/crane.md, "Measurement").
struct CameraWindow {
  std::vector<double> t, y;
};
CameraWindow residual_window(const CraneRun& run);  // the camera frames from run.window_start on
// Step (1): all five parameters of the reference move's residual, referred to t_ref. Throws Error
// ("the reference move's swing cannot be measured...") below 20 sigma of amplitude, for a
// negative damping or a frequency more than 10% from `expected`'s.
SinusoidFit identify_reference(const CraneRun& run, double t_ref, const Mode& expected);
// A trial's amplitude over the reference's, and the half-width of its 95% interval: 1.96 sigma
// where the amplitude is >= 3 sigma, else the radius of the 95% region of (a, b), combined with
// the reference's own 1.96 sigma.
struct AmplitudeRatio {
  double value = 0.0;
  double uncertainty = 0.0;
};
AmplitudeRatio amplitude_ratio(const SinusoidFit& trial, const SinusoidFit& reference);

}  // namespace posicast
