#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "posicast/rt/status.hpp"
#include "posicast/analysis/sweep.hpp"

using namespace posicast;

TEST(Sweep, ClosedFormAndNumericColumnsAgree) {
  for (const Figure f : figures()) {
    const Table t = sweep(f);
    const std::string_view name = figure_name(f);
    ASSERT_GT(t.rows.size(), 200u) << name;
    const std::size_t cf = t.columns.size() - 2;
    ASSERT_EQ(t.columns[cf], "closed_form");
    ASSERT_EQ(t.columns[cf + 1], "numeric");
    for (const auto& r : t.rows) {
      const double a = std::get<double>(r[cf]);
      const double b = std::get<double>(r[cf + 1]);
      ASSERT_TRUE(std::isfinite(a) && a >= 0.0) << name;
      ASSERT_NEAR(a, b, 1e-9) << name;  // both exact: the chain's R-value is not sampled
    }
  }
}

TEST(Sweep, FiguresHaveThePapersCurves) {
  const Table f4 = sweep(Figure::fig4);
  double peak = 0.0;  // Fig. 4: the worst case is d = H/2 without damping, |R| = H/2
  for (const auto& r : f4.rows)
    if (std::get<std::string>(r[0]) == "zv" && std::get<double>(r[1]) == 0.0) peak = std::max(peak, std::get<double>(r[3]));
  EXPECT_DOUBLE_EQ(peak, 0.5);
  const Table f9b = sweep(Figure::fig9b);
  int inf_rows = 0;
  for (const auto& r : f9b.rows) inf_rows += std::holds_alternative<std::string>(r[0]);
  EXPECT_EQ(inf_rows, 201);
  EXPECT_FALSE(parse_figure("fig99").has_value());
  EXPECT_EQ(parse_figure("fig9a"), Figure::fig9a);
  EXPECT_THROW(sweep(Figure::fig4, 1), Error);
}

TEST(Sweep, EveryFamilyThroughADeadZoneTwoWays) {
  // The beyond-the-paper sweeps: closed form (the shaper's V, the generalized eq. 12) against the
  // exact chain's R-value on every row, and two anchors: ZV's V(r) = |cos(pi r / 2)| at zeta = 0,
  // and the dead-zone d = H/2 leaves |R| = H/2 behind ZV (Fig. 4's peak).
  for (const Figure f : {Figure::families_sensitivity, Figure::families_deadzone, Figure::error_map}) {
    const Table t = sweep(f, 11);
    ASSERT_FALSE(t.rows.empty());
    const std::size_t cf = t.columns.size() - 2;
    for (const auto& r : t.rows)
      ASSERT_NEAR(std::get<double>(r[cf]), std::get<double>(r[cf + 1]), 1e-12) << figure_name(f);
  }
  std::size_t families = 0;
  for (const auto& r : sweep(Figure::families_sensitivity, 11).rows) {
    if (std::get<std::string>(r[0]) != "zv") continue;
    ++families;
    EXPECT_NEAR(std::get<double>(r[2]), std::abs(std::cos(std::numbers::pi / 2 * std::get<double>(r[1]))), 1e-15);
  }
  EXPECT_EQ(families, 11u);
  for (const auto& r : sweep(Figure::families_deadzone, 13).rows)
    if (std::get<std::string>(r[0]) == "zv" && std::get<double>(r[1]) == 0.5) EXPECT_NEAR(std::get<double>(r[3]), 0.5, 1e-15);
  EXPECT_EQ(demo_families().size(), 9u);
}
