#pragma once
// The data of the paper's theory figures, every curve computed twice: from the closed form and
// from the exact R-value of the actual command chain (shaper -> inverse -> dead-zone -> rate
// limit). All values are normalized by H; the undamped cases use wn = 1 (they depend only on
// d/H and K).
// Contract: pure functions of their grid sizes (>= 2, else Error); O(points x command knots).
#include <optional>
#include <span>
#include <string_view>

#include "posicast/analysis/box_design.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/predict.hpp"
#include "posicast/analysis/table.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

// Fig. 4: |R|/H against d/H; curve "zv" for each zeta, curve "unshaped" (eq. 14).
Table sweep_fig4(int points = 241);
// Fig. 9a: eq. (16) over K in [2, 10] x d/H in [0, 1].
Table sweep_fig9a(int k_points = 81, int d_points = 101);
// Fig. 9b: eq. (16) sections at K = 2, 3, 4, 8 and inf (no rate limit: eq. 12).
Table sweep_fig9b(int points = 201);
// Fig. 9, both panels in one table with a "panel" column (a or b).
Table sweep_fig9(int d_points = 101);
// Fig. 14: eq. (26), panel a (E >= 0) and b (E <= 0), with the unmitigated eq. (12) line.
Table sweep_fig14(int points = 201);
// Fig. 15: eq. (28) against D/H in [-1.5, 1] for several zeta.
Table sweep_fig15(int points = 251);

// Beyond the paper, every shaper family of demo_families() (wn = 1, zeta = 0): closed_form from
// the shaper's V or the generalized eq. (12) (closed_form::shaped_step_deadzone), numeric from the
// exact R-value of the actual chain.
// V(r) against r = w/w_design in [0.5, 1.5]: columns family, ratio, closed_form, numeric.
Table sweep_families_sensitivity(int points = 201);
// Fig. 4 for every family: |R|/H of a shaped step through a dead-zone against d/H in [0, 1.2].
Table sweep_families_deadzone(int points = 121);
// |R|/H of a step through a dead-zone over r = w_plant/w_design in [0.7, 1.3] x d/H in [0, 1]
// (points x points), for zv, zvd and ei: frequency error and dead-zone together.
Table sweep_error_map(int points = 41);

// The shaper families of the figures above, with their names (si: the band [0.8, 1.2]).
struct DemoFamily {
  const char* name;
  ShaperType type;
  ShaperDesign design;
};
std::span<const DemoFamily> demo_families() noexcept;

// Beyond the figures, the user's own move (any shaper, drive, plant and command: predict()) with
// one parameter swept over [from, to] (`points` >= 2 values, both ends included):
// - deadzone: the dead-zone width d, 0 <= from <= to <= 1e150 (default 0 to 1.2 |H|, H the
//   command's final value; a command that ends at 0 needs `to`); the sweep sets the dead-zone, so
//   the move's drive has none (symmetric or not); the inverse, rate limit, saturation and
//   backlash stay;
// - frequency: the plant's natural frequency w = r w_design, 0 < from <= to (default 0.7 to 1.3),
//   the plant's damping held; the shaper stays designed for its spec's modes (the move's mode if it
//   names none), and w_design is the first of them. What a frequency error does through the drive.
// Columns: the swept value ("d" or "ratio"), then "d_over_H" or "freq" (Hz), then the residual
// three ways, each divided by |H| (by 1 for a move that ends at rest): "closed_form" (empty where
// predict has none) with its "equation", "numeric" (the exact R-value), "simulated" (time domain).
// With `over` (the move's other uncertain parameters as a box, analysis/box_design.hpp), each row
// also the worst |R|/H over that box with the swept value held (worst_over_box, certified): columns
// "worst_over_box" and "worst_bound". The box's shaper and inverse are the move's; its interval of
// the swept axis must be a known value (it is replaced by the row's: the dead-zone, or wn).
// Throws ArgumentError ("from", "to", "points", "deadzone") for a bad range, point count or a
// dead-zone the sweep would replace ("deadzone_range", "deadzone_negative_range" when only that
// side is ranged, "freq_range": a box that ranges the swept axis), LimitError naming points past limits::points rows,
// or past limits::knot_evaluations points x the command's knots (naming the fixed limit as
// max_knot_evaluations; with `over`: x the box's evaluations, against max_evaluations), or Error
// where predict() does.
enum class SweepAxis : unsigned char { deadzone, frequency };
struct MoveSweep {
  Move move;
  SweepAxis axis = SweepAxis::deadzone;
  std::optional<double> from = std::nullopt, to = std::nullopt;  // the axis's defaults above
  int points = 101;
  std::size_t max_points = limits::points;  // rows
  std::optional<UncertainBox> over = std::nullopt;
  std::size_t max_evaluations = 1'000'000'000;  // knot terms of R over all rows' boxes
  unsigned threads = 1;  // the rows computed on this many threads (0: every hardware thread); the same table for any
};
Table sweep_move(const MoveSweep& sweep);

// What a sweep_move table says: how well the closed form (on the rows that have one) and the
// simulation agree with the numeric R-value, and the worst residual with the swept value it is at;
// with a box, also the worst over it (and its verified bound) and the swept value it is at.
struct MoveSweepSummary {
  std::size_t rows = 0, closed_form_rows = 0;
  std::optional<double> max_closed_minus_numeric;  // none without a closed-form row
  double max_simulated_minus_numeric = 0.0;
  double worst = 0.0, worst_at = 0.0;
  std::optional<double> worst_over_box, worst_over_box_bound, worst_over_box_at;
};
MoveSweepSummary summarize_move_sweep(const Table& move_sweep);

// "deadzone", "frequency".
std::span<const SweepAxis> sweep_axes() noexcept;
std::string_view sweep_axis_name(SweepAxis axis) noexcept;

// The figures, and their names "fig4", "fig9" (a and b), "fig9a", "fig9b", "fig14", "fig15",
// "families_sensitivity", "families_deadzone", "error_map".
enum class Figure : unsigned char {
  fig4,
  fig9,
  fig9a,
  fig9b,
  fig14,
  fig15,
  families_sensitivity,
  families_deadzone,
  error_map
};
std::span<const Figure> figures() noexcept;
std::string_view figure_name(Figure figure) noexcept;
std::optional<Figure> parse_figure(std::string_view name) noexcept;

// The rows of the figure's table with `points` along d/H: points^2 for fig9a (K and d/H alike),
// 3 points^2 for error_map, a multiple of points for the others.
double sweep_rows(Figure figure, int points);
// The figure's table with `points` along d/H (or D/H; at least 2), or the figure's default.
// Throws LimitError naming points when its rows (sweep_rows) exceed max_points, before any work.
Table sweep(Figure figure, std::optional<int> points = std::nullopt, std::size_t max_points = limits::points);
// The largest |closed form - numeric| of a figure's table (its last two columns): the two
// computations' agreement.
double max_closed_minus_numeric(const Table& figure);

}  // namespace posicast
