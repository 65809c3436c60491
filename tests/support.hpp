#pragma once
// Shared test helpers: fixed-seed random commands and modes.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/exact_plant.hpp"
#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/rt/mode.hpp"
#include "posicast/rt/plant.hpp"

namespace posicast::test {

// Fixed seed, restarted for every test so a test draws the same numbers however it is run
// (alone, filtered, or in one process with the others).
inline std::mt19937_64& rng() {
  static std::mt19937_64 gen;
  static const void* owner = nullptr;
  const void* current = ::testing::UnitTest::GetInstance()->current_test_info();
  if (current != owner) {
    owner = current;
    gen.seed(20101005);  // the paper's publication date
  }
  return gen;
}
inline double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng()); }

inline Mode random_mode(double zeta_max = 0.9) { return Mode(uniform(0.5, 10.0), uniform(0.0, zeta_max)); }

// A random command of steps and ramps that starts at 0 and settles (eqs. 5-6).
inline PiecewiseLinear random_command(int pieces = 6) {
  std::vector<Knot> k;
  double t = uniform(0.0, 0.5);
  double y = 0.0;
  for (int i = 0; i < pieces; ++i) {
    const double target = uniform(-2.0, 2.0);
    if (uniform(0.0, 1.0) < 0.4) {  // a jump
      k.push_back({t, y});
      k.push_back({t, target});
    } else {  // a ramp
      k.push_back({t, y});
      t += uniform(0.01, 1.5);
      k.push_back({t, target});
    }
    y = target;
    t += uniform(0.0, 0.7);
  }
  return tidy(k);
}

// Samples t_k = k dt of a random staircase: a new level in [-amplitude, amplitude] every `hold`
// samples (from the shared fixed-seed generator).
struct Samples {
  std::vector<double> t, u;
};
inline Samples random_staircase(int n, int hold, double dt, double amplitude) {
  Samples s;
  double level = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k % hold == 0) level = uniform(-amplitude, amplitude);
    s.t.push_back(k * dt);
    s.u.push_back(level);
  }
  return s;
}

// The residual a command y leaves on eq. (15)'s plant of mode m, over P_unit, from the plant's
// time response at y's t_f (exact_plant's simulate): the time-domain side of a check against an
// R-value, which |R| / H equals (eq. 8).
inline double simulated_residual(const PiecewiseLinear& y, double tf, const Mode& m) {
  const auto g = SecondOrderPlant::crane_payload(m);
  return g.residual(simulate(g, y, tf), y.final_value()).amplitude / g.p_unit();
}

}  // namespace posicast::test
