#pragma once
// Which samples of a log an identification uses: a time window given by the user, or the free
// decay found from the command column.
// Contract: t in s, strictly increasing, finite. Throws Error as stated.
#include <cstddef>
#include <span>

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

}  // namespace posicast
