#include "posicast/analysis/sweep.hpp"

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "grid.hpp"
#include "posicast/analysis/check.hpp"
#include "posicast/analysis/closed_form.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/r_value.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/shaper.hpp"

namespace posicast {

namespace {
namespace cf = closed_form;

// |R| of a ZV-shaped (or unshaped) unit step through the drive, from the exact chain.
struct SweepCase {
  double zeta = 0.0;
  bool shaped = true;
  std::optional<double> d_m;
  double d = 0.0;
  std::optional<double> rate;  // units/s at wn = 1
};

double numeric_r(const SweepCase& v) {
  const Mode m(1.0, v.zeta);
  PiecewiseLinear x = PiecewiseLinear::step(1.0);
  if (v.shaped) x = shape(x, zv_shaper(m));
  return r_value(exact_output(drive_chain({.inverse = v.d_m, .deadzone = v.d, .rate_limit = v.rate}), x), m)
      .magnitude();
}

using detail::grid;

// Eq. (16) at wn = 1: the rate limit H K / T (eq. 19) with H = 1, T = 2 pi.
double numeric_ratio(double d, double K) {
  const double rate = rate_limit_for_K(K, 1.0, Mode(1.0).period()).value();
  const double unit = r_value(exact_output(RateLimiter(rate), PiecewiseLinear::step(1.0)), Mode(1.0)).magnitude();
  return numeric_r({0.0, true, std::nullopt, d, rate}) / unit;
}
}  // namespace

Table sweep_fig4(int points) {
  Table t{{"curve", "zeta", "d_over_H", "closed_form", "numeric"}, {}};
  for (double zeta : {0.0, 0.05, 0.1, 0.2, 0.4})
    for (double d : grid(0.0, 1.2, points))
      t.add({std::string("zv"), zeta, d, cf::zv_step_deadzone(1.0, d, zeta),
             numeric_r({zeta, true, std::nullopt, d, {}})});
  for (double d : grid(0.0, 1.2, points))
    t.add({std::string("unshaped"), 0.0, d, cf::step_deadzone(1.0, d), numeric_r({0.0, false, std::nullopt, d, {}})});
  return t;
}

Table sweep_fig9a(int k_points, int d_points) {
  Table t{{"K", "d_over_H", "closed_form", "numeric"}, {}};
  for (double K : grid(2.0, 10.0, k_points))
    for (double d : grid(0.0, 1.0, d_points)) t.add({K, d, cf::rate_limit_ratio(1.0, d, K), numeric_ratio(d, K)});
  return t;
}

Table sweep_fig9b(int points) {
  Table t{{"K", "d_over_H", "closed_form", "numeric"}, {}};
  for (double K : {2.0, 3.0, 4.0, 8.0})
    for (double d : grid(0.0, 1.0, points)) t.add({K, d, cf::rate_limit_ratio(1.0, d, K), numeric_ratio(d, K)});
  for (double d : grid(0.0, 1.0, points))  // K = inf: no rate limit, eq. (12)
    t.add({std::string("inf"), d, cf::zv_step_deadzone(1.0, d, 0.0), numeric_r({0.0, true, std::nullopt, d, {}})});
  return t;
}

Table sweep_fig9(int points) {
  Table t{{"panel", "K", "d_over_H", "closed_form", "numeric"}, {}};
  for (const auto& [panel, part] : {std::pair{"a", sweep_fig9a(81, points)}, std::pair{"b", sweep_fig9b(points)}})
    for (const auto& r : part.rows) {
      std::vector<Cell> row{std::string(panel)};
      row.insert(row.end(), r.begin(), r.end());
      t.add(std::move(row));
    }
  return t;
}

Table sweep_fig14(int points) {
  Table t{{"panel", "curve", "E", "d_over_H", "closed_form", "numeric"}, {}};
  const std::pair<const char*, std::vector<double>> panels[] = {{"a", {0.0, 0.1, 0.2, 0.3, 0.5}},
                                                                {"b", {0.0, -0.1, -0.2, -0.3, -0.5}}};
  for (const auto& [panel, Es] : panels) {
    for (double E : Es)
      for (double d : grid(0.0, 1.2, points))
        t.add({std::string(panel), std::string("mitigated"), E, d, cf::zv_step_inverse_deadzone(1.0, d, E, 0.0),
               numeric_r({0.0, true, d * (1.0 + E), d, {}})});
    for (double d : grid(0.0, 1.2, points))
      t.add({std::string(panel), std::string("unmitigated"), Cell(), d, cf::zv_step_deadzone(1.0, d, 0.0),
             numeric_r({0.0, true, std::nullopt, d, {}})});
  }
  return t;
}

Table sweep_fig15(int points) {
  Table t{{"zeta", "D_over_H", "closed_form", "numeric"}, {}};
  const double d = 1.5;  // any d >= 1.5 H keeps d_m = d + D >= 0 over the whole range
  for (double zeta : {0.0, 0.05, 0.1, 0.2})
    for (double D : grid(-1.5, 1.0, points))
      t.add({zeta, D, cf::zv_step_inverse_deadzone_abs(1.0, D, zeta), numeric_r({zeta, true, d + D, d, {}})});
  return t;
}

namespace {
constexpr Figure kFigures[] = {Figure::fig4,
                               Figure::fig9,
                               Figure::fig9a,
                               Figure::fig9b,
                               Figure::fig14,
                               Figure::fig15,
                               Figure::families_sensitivity,
                               Figure::families_deadzone,
                               Figure::error_map};
}  // namespace

std::span<const Figure> figures() noexcept { return kFigures; }

std::string_view figure_name(Figure figure) noexcept {
  switch (figure) {
    case Figure::fig4: return "fig4";
    case Figure::fig9: return "fig9";
    case Figure::fig9a: return "fig9a";
    case Figure::fig9b: return "fig9b";
    case Figure::fig14: return "fig14";
    case Figure::fig15: return "fig15";
    case Figure::families_sensitivity: return "families_sensitivity";
    case Figure::families_deadzone: return "families_deadzone";
    case Figure::error_map: return "error_map";
  }
  return "?";
}

std::optional<Figure> parse_figure(std::string_view name) noexcept {
  for (Figure f : kFigures)
    if (figure_name(f) == name) return f;
  return std::nullopt;
}

double sweep_rows(Figure figure, int points) {
  const double p = points, families = static_cast<double>(demo_families().size());
  switch (figure) {
    case Figure::fig4: return 6.0 * p;
    case Figure::fig9: return 86.0 * p;  // 81 values of K and 5 sections
    case Figure::fig9a: return p * p;
    case Figure::fig9b: return 5.0 * p;
    case Figure::fig14: return 12.0 * p;
    case Figure::fig15: return 4.0 * p;
    case Figure::families_sensitivity:
    case Figure::families_deadzone: return families * p;
    case Figure::error_map: return 3.0 * p * p;  // zv, zvd, ei
  }
  return 0.0;
}

Table sweep(Figure figure, std::optional<int> points, std::size_t max_points) {
  const auto n = [&](int fallback) { return points.value_or(fallback); };
  if (points)
    require_within("points", std::to_string(*points), sweep_rows(figure, *points),
                   fmt::format("rows for {}", figure_name(figure)), "max_points", max_points);
  switch (figure) {
    case Figure::fig4: return sweep_fig4(n(241));
    case Figure::fig9: return sweep_fig9(n(101));
    case Figure::fig9a: return sweep_fig9a(n(81), n(101));
    case Figure::fig9b: return sweep_fig9b(n(201));
    case Figure::fig14: return sweep_fig14(n(201));
    case Figure::fig15: return sweep_fig15(n(251));
    case Figure::families_sensitivity: return sweep_families_sensitivity(n(201));
    case Figure::families_deadzone: return sweep_families_deadzone(n(121));
    case Figure::error_map: return sweep_error_map(n(41));
  }
  throw Error("unknown figure");
}

}  // namespace posicast
