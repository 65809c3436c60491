#include "posicast/analysis/sampled_simulation.hpp"

#include <algorithm>
#include <cmath>

namespace posicast {

SampledSimulation::SampledSimulation(const Shaper& shaper, const Drive& drive, const SecondOrderPlant& plant,
                                     const Mode& mode, double dt, GridPlacement placement)
    : drive_(drive),
      mode_(mode),
      dt_(dt),
      duration_(shaper.duration()),
      plant_(plant),
      filter_(shaper, dt, placement),
      blocks_(drive_chain(drive), dt),
      g_(plant, dt) {
  columns_ = {"t", "command", "shaped"};
  const Chain chain = drive_chain(drive);
  for (const Block& b : chain.blocks()) columns_.emplace_back(block_name(b));
  columns_.emplace_back("plant");
}

void SampledSimulation::step(double t, double u, double* row) noexcept {
  row[0] = t;
  row[1] = u;
  row[2] = filter_.step(u);
  last_input_ = blocks_.step(row[2], row + 3);
  last_ = g_.state();
  row[width() - 1] = g_.step(last_input_);
  peak_ = std::max(peak_, std::abs(u));
}

double SampledSimulation::default_tail(double peak) const noexcept {
  double tail = duration_ + 3.0 * mode_.period();
  if (drive_.rate_limit) tail += 2.0 * (peak + drive_.inverse.value_or(0.0)) / *drive_.rate_limit;
  return tail;
}

double SampledSimulation::residual_over_p_unit() const noexcept {
  return plant_.residual(last_, last_input_).amplitude / plant_.p_unit();
}

}  // namespace posicast
