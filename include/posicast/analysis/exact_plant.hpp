#pragma once
// The exact response of a second-order plant (rt/plant.hpp) to a piecewise-linear input:
// segment by segment with SecondOrderPlant::advance, no time stepping.
// Contract: times in s, finite; O(knots + times). Throws Error on bad times.
#include <span>
#include <vector>

#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/rt/plant.hpp"

namespace posicast {

// State at time t from rest, exact for the piecewise-linear input u.
PlantState simulate(const SecondOrderPlant& plant, const PiecewiseLinear& u, double t);
// Outputs at the given non-decreasing times, one pass over the input.
std::vector<double> response(const SecondOrderPlant& plant, const PiecewiseLinear& u, std::span<const double> times);

}  // namespace posicast
