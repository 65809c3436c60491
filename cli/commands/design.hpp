#pragma once
// posicast design: each shaper family's shortest design whose worst residual over a box of what is
// uncertain (frequencies or cable lengths, damping, dead-zone widths) through the drive (rate limit,
// saturation, backlash) meets vtol, with the inverse dead-zone chosen jointly (--compensate), and the
// best of them (analysis/box_design.hpp).
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "commands/report.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/move.hpp"

namespace posicast::cli {

using Range = std::optional<std::pair<double, double>>;

// The ranges predict, move and advise take around their nominal move: each one given replaces the
// nominal value (the plant's mode, the drive's dead-zone) by a range.
struct RangeBox {
  Range freqs, lengths;  // Hz; m
  double gravity = 9.80665;
  Range zetas, deadzones, deadzones_negative;
  // Refuse a box costing more knot terms (box_evaluation_cost); none given: evaluation_limit()'s default.
  std::optional<std::size_t> max_evaluations;
  unsigned threads = 0;  // for the box's independent cases (0: every hardware thread): the same result for any
  bool any() const noexcept { return freqs || lengths || zetas || deadzones || deadzones_negative; }
  std::size_t evaluation_limit() const noexcept { return max_evaluations.value_or(1'000'000'000); }
};
// Throws ArgumentError naming threads (given: not 0) or max_evaluations (given) when no box uses
// them (`box` false), so that neither is accepted and ignored; with `rows` (a sweep's, which the
// threads split too) only max_evaluations. `box_from`: what would make a box.
void require_box_for_limits(const RangeBox& ranges, bool box, bool rows = false,
                            std::string_view box_from = "a range (of the frequency, length, damping or dead-zone)");
// The box as design's options give it: one of each pair.
struct BoxRequest {
  RangeBox ranges;
  std::optional<double> zeta;      // without --zeta-range (none: 0, or Klipper's 0.075:0.15 with a printer)
  std::optional<double> deadzone;  // a known width (with deadzone_negative: asymmetric)
  std::optional<double> deadzone_negative;
  std::optional<double> rate_limit, K, saturation, backlash;
  std::optional<double> step;        // the step H
  std::optional<PointToPoint> move;  // or a move
};

// The box of `ranges` around `move` (its mode, its drive's dead-zone and fixed blocks, its command).
UncertainBox box_around(const Move& move, const RangeBox& ranges);
// Throws LimitError naming the frequency (or length) range and max_evaluations when `rows`
// evaluations of worst_over_box(filter, ., box) would cost more than ranges.max_evaluations.
void require_box_within(const Shaper& filter, const UncertainBox& box, const RangeBox& ranges, double rows = 1.0);
// The box's ranges as JSON: freq_range, zeta_range, deadzone_range (Hz; m/s), deadzone_negative_range
// and length_range when they are given.
nlohmann::json box_ranges_json(const UncertainBox& box, const RangeBox& ranges);
// worst_over_box of `filter` (the move's shaper, or a move's whole filter) and the move's inverse over
// box_around(move, ranges), as JSON "over_box" and a text line (predict, move, sweep; and Python's).
void add_worst_over_box(Report& out, const Shaper& filter, const Move& move, const RangeBox& ranges);
// The same for a worst already found (advise_over_box's).
void add_worst_over_box(Report& out, const BoxWorst& worst, const UncertainBox& box, const RangeBox& ranges);

struct DesignRequest {
  BoxRequest box;
  BoxOptions options;
};

// Klipper's damping ratios (shaper_calibrate.py's TEST_DAMPING_RATIOS span), the zeta range of a
// printer's design when none is given.
inline constexpr std::pair<double, double> klipper_zeta_range{0.075, 0.15};

// The box of a request: --K as a rate limit at the box's geometric-mean period (rate = |H| K / T),
// a length range as sqrt(g/L). Throws Error naming the option.
UncertainBox box_of(const BoxRequest& request);
// The box's fields in JSON: freq_range, zeta_range, deadzone_range, ... as given.
nlohmann::json box_json(const BoxRequest& request, const UncertainBox& box);

// The JSON of posicast design --json for a design of box_of(request): the chosen candidate's
// fields, the box, "feasible", "candidates" (each family's fields) and "skipped". Throws Error when
// no family designs.
nlohmann::json design_json(const DesignRequest& request, const UncertainBox& box, const BoxDesign& design);
// design_for_box of the request's box (box_of(request.box)), a refusal of its cost told of the
// range the caller gave (a length range, not the frequencies it makes).
BoxDesign box_design_of(const DesignRequest& request, const UncertainBox& box);
Report design_report(const DesignRequest& request);

}  // namespace posicast::cli
