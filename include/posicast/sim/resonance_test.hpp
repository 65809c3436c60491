#pragma once
// A virtual resonance test: an axis of lightly damped modes driven by a test signal's
// acceleration (analysis/excitation.hpp), logged by a noisy accelerometer, as identify/resonance.hpp
// models it: y = sum_k g_k wn_k^2 x_k, x_k'' + 2 zeta_k wn_k x_k' + wn_k^2 x_k = a(t), each
// mode propagated exactly over every piece of constant acceleration (SecondOrderPlant::advance),
// plus white Gaussian noise of standard deviation `noise` on every sample (std::mt19937_64 seeded).
// Units: Hz, s, the acceleration's unit. Contract: dt > 0; modes with freq > 0, zeta in [0, 1);
// throws ArgumentError otherwise. Calls out(t, a, y) per sample: the log is never held.
#include <cstdint>
#include <functional>
#include <vector>

#include "posicast/analysis/excitation.hpp"

namespace posicast {

struct AxisMode {
  double freq = 0.0;  // Hz
  double zeta = 0.0;
  double gain = 1.0;  // g_k
};

void simulate_resonance_test(const std::vector<AccelSegment>& segments, double dt, const std::vector<AxisMode>& modes,
                             double noise, std::uint64_t seed,
                             const std::function<void(double t, double a, double y)>& out);

}  // namespace posicast
