#include "posicast/sim/resonance_test.hpp"

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "posicast/rt/plant.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

void simulate_resonance_test(const std::vector<AccelSegment>& segments, double dt, const std::vector<AxisMode>& modes,
                             double noise, std::uint64_t seed, const std::function<void(double, double, double)>& out) {
  if (!(std::isfinite(noise) && noise >= 0.0))
    throw ArgumentError("noise", fmt::format(" must be >= 0, got {}", noise));
  std::vector<SecondOrderPlant> plants;
  for (const AxisMode& m : modes) {
    const Mode mode = Mode::make_hz(m.freq, m.zeta).value();
    plants.push_back(SecondOrderPlant::make(mode, 0.0, m.gain * mode.wn() * mode.wn()).value());
  }
  std::vector<PlantState> x(plants.size());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::size_t seg = 0;
  double t_prev = 0.0;
  sample_profile(segments, dt, [&](double t, double a, double, double) {
    // advance every mode from t_prev to t across the segment ends in between
    double s = t_prev;
    while (s < t) {
      while (seg + 1 < segments.size() && s >= segments[seg].t_end) ++seg;
      const double e = seg + 1 < segments.size() ? std::min(t, segments[seg].t_end) : t;
      for (std::size_t k = 0; k < plants.size(); ++k) x[k] = plants[k].advance(x[k], e - s, segments[seg].accel, 0.0);
      s = e;
    }
    t_prev = t;
    double y = 0.0;
    for (std::size_t k = 0; k < plants.size(); ++k) y += plants[k].output(x[k]);
    out(t, a, y + (noise > 0.0 ? noise * gauss(rng) : 0.0));
  });
}

}  // namespace posicast
