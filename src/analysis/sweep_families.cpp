// The "beyond the paper" sweeps: every shaper family through a dead-zone, with frequency error
// (analysis/sweep.hpp).
#include <algorithm>
#include <array>
#include <iterator>

#include "grid.hpp"
#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/analysis/sweep.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/shaper_families.hpp"

namespace posicast {

namespace {
// Every family of the registry but none, with its example parameters (si: the band [0.8, 1.2]).
constexpr auto kFamilies = [] {
  std::array<DemoFamily, shaper_families().size() - 1> out{};
  std::size_t n = 0;
  for (const ShaperFamily& f : shaper_families())
    if (f.type != ShaperType::none) out[n++] = {f.name.data(), f.type, f.example};  // names are literals
  return out;
}();

// |R|/H of a unit step shaped by s through a dead-zone d, on the plant mode.
double deadzone_r(const Shaper& s, double d, const Mode& plant) {
  return r_value(exact_output(drive_chain({.deadzone = d}), shape(PiecewiseLinear::step(1.0), s)), plant).magnitude();
}
}  // namespace

std::span<const DemoFamily> demo_families() noexcept { return kFamilies; }

Table sweep_families_sensitivity(int points) {
  // closed_form: the shaper's V (residual_vibration); numeric: the R-value of the shaped unit step.
  Table t{{"family", "ratio", "closed_form", "numeric"}, {}};
  const Mode design(1.0);
  for (const DemoFamily& f : kFamilies) {
    const Shaper s = designed_shaper(f.type, design, f.design);
    for (double r : detail::grid(0.5, 1.5, points))
      t.add({std::string(f.name), r, residual_vibration(s, Mode(r)), deadzone_r(s, 0.0, Mode(r))});
  }
  return t;
}

Table sweep_families_deadzone(int points) {
  Table t{{"family", "d_over_H", "closed_form", "numeric"}, {}};
  const Mode m(1.0);
  for (const DemoFamily& f : kFamilies) {
    const Shaper s = designed_shaper(f.type, m, f.design);
    for (double d : detail::grid(0.0, 1.2, points))
      t.add({std::string(f.name), d, closed_form::shaped_step_deadzone(s, m, 1.0, d).magnitude(), deadzone_r(s, d, m)});
  }
  return t;
}

Table sweep_error_map(int points) {
  Table t{{"family", "ratio", "d_over_H", "closed_form", "numeric"}, {}};
  const Mode design(1.0);
  for (const DemoFamily& f : kFamilies) {
    if (!find_shaper_family(f.type)->error_map) continue;  // the paper's ZV, ZVD and the first solved family
    const Shaper s = designed_shaper(f.type, design, f.design);
    for (double r : detail::grid(0.7, 1.3, points))
      for (double d : detail::grid(0.0, 1.0, points))
        t.add({std::string(f.name), r, d, closed_form::shaped_step_deadzone(s, Mode(r), 1.0, d).magnitude(),
               deadzone_r(s, d, Mode(r))});
  }
  return t;
}

}  // namespace posicast
