#include "posicast/identify/window.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "posicast/rt/status.hpp"

namespace posicast {

SampleRange samples_between(std::span<const double> t, double from, double to) {
  if (!(from < to)) throw Error(fmt::format("--from {} is not below --to {}", from, to));
  const auto b = std::lower_bound(t.begin(), t.end(), from);
  const auto e = std::upper_bound(b, t.end(), to);
  return {static_cast<std::size_t>(b - t.begin()), static_cast<std::size_t>(e - t.begin())};
}

double free_decay_start(std::span<const double> t, std::span<const double> command, double settle) {
  if (t.empty() || t.size() != command.size()) throw Error("free decay: needs as many commands as times, at least one");
  double largest = 0.0;
  for (double u : command) largest = std::max(largest, std::abs(u));
  const double tolerance = 1e-9 * largest;
  std::size_t last = 0;
  for (std::size_t i = 1; i < command.size(); ++i)
    if (std::abs(command[i] - command[i - 1]) > tolerance) last = i;
  const double start = last == 0 ? t.front() : t[last] + settle;
  if (start > t.back())
    throw Error(
        fmt::format("the command changes last at t = {} s; with {} s to settle, no free decay is left (the log "
                    "ends at {} s)",
                    t[last], settle, t.back()));
  return start;
}

}  // namespace posicast
