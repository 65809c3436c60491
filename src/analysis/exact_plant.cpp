#include "posicast/analysis/exact_plant.hpp"

#include <limits>

#include "posicast/analysis/check.hpp"

namespace posicast {

namespace {
struct Segment {
  double ta, tb, ua, m;
};

std::vector<Segment> segments(const PiecewiseLinear& u) {
  const auto& k = u.knots();
  std::vector<Segment> out;
  for (std::size_t i = 0; i + 1 < k.size(); ++i)
    if (k[i + 1].t > k[i].t) out.push_back({k[i].t, k[i + 1].t, k[i].y, (k[i + 1].y - k[i].y) / (k[i + 1].t - k[i].t)});
  if (!k.empty()) out.push_back({k.back().t, std::numeric_limits<double>::infinity(), k.back().y, 0.0});
  return out;
}

// Calls visit(state) for each time in `times` (non-decreasing), marching segment by segment.
template <class Visit>
void march(const SecondOrderPlant& g, const PiecewiseLinear& u, std::span<const double> times, Visit visit) {
  const auto segs = segments(u);
  PlantState x{};
  std::size_t s = 0;
  double tx = segs.empty() ? 0.0 : segs.front().ta;
  for (double T : times) {
    if (segs.empty() || T <= tx) {
      visit(x);  // before the input starts (or at the current time): nothing to advance
      continue;
    }
    while (T > segs[s].tb) {
      const Segment& sg = segs[s];
      x = g.advance(x, sg.tb - tx, sg.ua + sg.m * (tx - sg.ta), sg.m);
      tx = sg.tb;
      ++s;
    }
    const Segment& sg = segs[s];
    x = g.advance(x, T - tx, sg.ua + sg.m * (tx - sg.ta), sg.m);
    tx = T;
    visit(x);
  }
}
}  // namespace

PlantState simulate(const SecondOrderPlant& plant, const PiecewiseLinear& u, double t) {
  require(check::finite(t), "simulation time");
  PlantState out{};
  const double times[1] = {t};
  march(plant, u, times, [&](const PlantState& x) { out = x; });
  return out;
}

std::vector<double> response(const SecondOrderPlant& plant, const PiecewiseLinear& u, std::span<const double> times) {
  for (std::size_t i = 0; i < times.size(); ++i) {
    require(check::finite(times[i]), "response time");
    if (i > 0 && times[i] < times[i - 1]) throw Error("response times must not decrease");
  }
  std::vector<double> y;
  y.reserve(times.size());
  march(plant, u, times, [&](const PlantState& x) { y.push_back(plant.output(x)); });
  return y;
}

}  // namespace posicast
