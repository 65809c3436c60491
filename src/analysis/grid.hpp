#pragma once
// Evenly spaced grids for the sweeps (a private header of the analysis layer).
#include <vector>

#include <fmt/format.h>

#include "posicast/rt/status.hpp"

namespace posicast::detail {

// n points from lo to hi, both included; Error unless n >= 2.
inline std::vector<double> grid(double lo, double hi, int n) {
  if (n < 2) throw Error(fmt::format("a sweep needs at least 2 points, got {}", n));
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / (n - 1);
  return v;
}

}  // namespace posicast::detail
