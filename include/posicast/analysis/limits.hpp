#pragma once
// The work a request implies, bounded before it is done (docs/reliability.md, "Limits, checked
// before the work they bound"). A function that can be asked for work without bound (rows of a
// table, samples of a simulation, rows of a log) estimates its size first and throws LimitError
// past its limit, before it allocates. The default limits keep every command within
// kMemoryBudget; a caller may pass a larger one (the CLI's --max-points, --max-samples,
// --max-rows), and the memory it then takes grows in proportion.
#include <cstddef>
#include <string>
#include <string_view>

#include "posicast/rt/status.hpp"

namespace posicast {

// What the default limits keep a command's peak memory under.
inline constexpr std::size_t kMemoryBudget = std::size_t{1} << 30;  // 1 GiB

namespace limits {
// Rows of a sweep's or a sensitivity curve's table (~450 bytes a row as a table and its JSON).
inline constexpr std::size_t points = 1'000'000;
// Rows times command knots of a sweep of the user's move (each row an exact R-value and a
// simulation of the whole command).
inline constexpr std::size_t knot_evaluations = 100'000'000;
// Samples of one simulated crane run (camera frames, trace steps, controller samples, ODE
// breakpoints: ~80 bytes each, ~330 with a trace's table; measured sizes: docs/reliability.md).
inline constexpr std::size_t samples = 2'500'000;
// Impulse terms of the residual vibration V a range design evaluates (its times: docs/reliability.md).
inline constexpr std::size_t range_evaluations = 1'000'000'000;
// A command shaped exactly (analysis/exact_chain.hpp's shape): its knots (~40 bytes each), and
// the evaluations of its copies, impulses^2 x knots (16 ZV modes on a step are past it).
inline constexpr std::size_t shaped_knots = 10'000'000;
inline constexpr std::size_t shape_evaluations = 2'000'000'000;
// Rows of a log read whole (identify: ~250 bytes a row, the fit's matrices included).
inline constexpr std::size_t log_rows = 2'000'000;
}  // namespace limits

// A request past a limit: "<argument> <value> needs <size> <what>, more than <limit> <max>",
// e.g. "points 10000 needs 1e+08 rows, more than max_points 1000000". The CLI names both as its
// options (cli::naming_options: "--points 10000 ... more than --max-points 1000000").
class LimitError : public ArgumentError {
 public:
  LimitError(std::string argument, std::string_view value, double size, std::string_view what, std::string limit,
             std::size_t max);
  const std::string& limit() const noexcept { return limit_; }
  // The message with the argument and the limit named by `argument_name` and `limit_name`.
  std::string phrased(const std::string& argument_name, const std::string& limit_name) const;
  // The same refusal told of `argument`, `value` its text: the caller's own argument of which the
  // refused one was computed (a design's length range, of the frequency range it gives).
  LimitError blamed_on(std::string argument, std::string_view value) const;

 private:
  std::string value_, what_, limit_;
  double size_;
  std::size_t max_;
};

// Throws LimitError(argument, value, size, what, limit, max) if size > max (or is not a number).
void require_within(std::string argument, std::string_view value, double size, std::string_view what, std::string limit,
                    std::size_t max);

}  // namespace posicast
