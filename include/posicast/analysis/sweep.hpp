#pragma once
// The data of the paper's theory figures, every curve computed twice: from the closed form and
// from the exact R-value of the actual command chain (shaper -> inverse -> dead-zone -> rate
// limit). All values are normalized by H; the undamped cases use wn = 1 (they depend only on
// d/H and K).
// Contract: pure functions of their grid sizes (>= 2, else Error); O(points x command knots).
#include <optional>
#include <span>
#include <string_view>

#include "posicast/analysis/table.hpp"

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

// The figures, and their names "fig4", "fig9" (a and b), "fig9a", "fig9b", "fig14", "fig15".
enum class Figure : unsigned char { fig4, fig9, fig9a, fig9b, fig14, fig15 };
std::span<const Figure> figures() noexcept;
std::string_view figure_name(Figure figure) noexcept;
std::optional<Figure> parse_figure(std::string_view name) noexcept;

// The figure's table with `points` along d/H (or D/H; at least 2), or the figure's default.
Table sweep(Figure figure, std::optional<int> points = std::nullopt);

}  // namespace posicast
