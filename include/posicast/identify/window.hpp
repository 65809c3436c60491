#pragma once
// Which samples of a log an identification uses: a time window given by the user, or the free
// decay found from the command column.
// Contract: t in s, strictly increasing, finite. Throws Error as stated.
#include <cstddef>
#include <optional>
#include <span>

#include "posicast/identify/forced_fit.hpp"
#include "posicast/identify/mode_fit.hpp"

namespace posicast {

struct SampleRange {
  std::size_t begin = 0, end = 0;  // [begin, end)
  std::size_t size() const noexcept { return end - begin; }
};

// The samples with from <= t <= to. Throws Error if from >= to ("--from ... is not below --to").
SampleRange samples_between(std::span<const double> t, double from, double to);

// The start of the free decay: `settle` s (>= 0) after the last change of the command (a sample
// differing from the one before by more than 1e-9 of the command's largest magnitude), the
// command held constant from there to the end; t[0] if the command never changes. Throws Error
// if that leaves no sample.
double free_decay_start(std::span<const double> t, std::span<const double> command, double settle);

// A log to identify modes from, and how: what the CLI's identify and Python's identify() take.
struct ModeLog {
  std::span<const double> t, y;          // times (s) and the response
  std::span<const double> command = {};  // optional: the free decay starts `settle` after its last change
  std::span<const double> input = {};    // optional: the logged input, for a forced fit (fit_forced_modes)
  InputKind input_kind = InputKind::velocity;
};
struct ModeRequest {
  std::optional<double> from, to;  // the window's ends, s (default: the log's, or after the command)
  double settle = 1.0;             // s after the command's last change
  std::size_t modes = 1;           // 1 to max_modes
};

// The window's samples fitted: forced when there is an input, else as a free decay. Throws Error
// as the fits and windows do, and when both a command and an input are given (a forced fit uses
// the whole window, moves included).
ModeFit identify_modes(const ModeLog& log, const ModeRequest& request);

}  // namespace posicast
