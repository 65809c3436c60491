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

ModeFit identify_modes(const ModeLog& log, const ModeRequest& r) {
  const bool forced = !log.input.empty();
  if (forced && !log.command.empty())
    throw Error("--input-column and --command-column: a forced fit takes the whole window, moves included; give one");
  if (log.t.empty()) throw Error("the log has no samples");
  if (log.y.size() != log.t.size()) throw Error(fmt::format("{} times but {} values", log.t.size(), log.y.size()));
  const double start = r.from                 ? *r.from
                       : !log.command.empty() ? free_decay_start(log.t, log.command, r.settle)
                                              : log.t.front();
  const SampleRange range = samples_between(log.t, start, r.to.value_or(log.t.back()));
  const auto part = [&](std::span<const double> x) { return x.subspan(range.begin, range.size()); };
  if (forced) {
    if (log.input.size() != log.t.size())
      throw Error(fmt::format("{} times but {} input values", log.t.size(), log.input.size()));
    return fit_forced_modes(part(log.t), part(log.y), part(log.input), log.input_kind, r.modes);
  }
  return fit_modes(part(log.t), part(log.y), r.modes);
}

}  // namespace posicast
