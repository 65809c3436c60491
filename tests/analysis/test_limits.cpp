// The work a request implies, refused past its limit before the work (analysis/limits.hpp), and
// the searches that end at any scale (issue 23): each limit asked one unit more than it allows,
// and the limit itself passing where that is cheap.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/move.hpp"
#include "posicast/analysis/range_design.hpp"
#include "posicast/analysis/sensitivity.hpp"
#include "posicast/analysis/sweep.hpp"
#include "posicast/rt/shaper.hpp"

using namespace posicast;
constexpr double pi = std::numbers::pi;

namespace {
// The LimitError f() throws (a failure if it throws none).
template <class F>
LimitError limit_error(F f) {
  try {
    f();
  } catch (const LimitError& e) { return e; }
  ADD_FAILURE() << "no LimitError";
  return LimitError("none", "", 0.0, "", "none", 0);
}
}  // namespace

TEST(Limits, TheMessageNamesTheArgumentTheSizeAndTheLimit) {
  const LimitError e("points", "10000", 1e8, "rows", "max_points", 1000000);
  EXPECT_STREQ(e.what(), "points 10000 needs 100000000 rows, more than max_points 1000000");
  EXPECT_EQ(e.argument(), "points");
  EXPECT_EQ(e.limit(), "max_points");
  EXPECT_EQ(e.phrased("--points", "--max-points"),
            "--points 10000 needs 100000000 rows, more than --max-points 1000000");
  EXPECT_EQ(LimitError("travel", "1e308 m", INFINITY, "samples", "max_samples", 5).phrased("--travel", "the limit"),
            "--travel 1e308 m needs over 1e308 samples, more than the limit 5");
  EXPECT_NO_THROW(require_within("points", "3", 3.0, "rows", "max_points", 3));
  EXPECT_THROW(require_within("points", "4", 4.0, "rows", "max_points", 3), LimitError);
  EXPECT_THROW(require_within("points", "nan", NAN, "rows", "max_points", 3), LimitError);
}

TEST(Limits, SweepsCountTheirRowsBeforeComputingAny) {
  EXPECT_EQ(sweep_rows(Figure::fig9a, 10000), 1e8);  // points^2: fig9a's grid is points x points
  EXPECT_EQ(sweep_rows(Figure::error_map, 600), 3.0 * 600 * 600);
  EXPECT_EQ(sweep_rows(Figure::fig9, 100000), 86.0 * 100000);
  const LimitError e = limit_error([] { sweep(Figure::fig9a, 10000); });
  EXPECT_EQ(e.argument(), "points");
  EXPECT_STREQ(e.what(), "points 10000 needs 100000000 rows for fig9a, more than max_points 1000000");
  EXPECT_THROW(sweep(Figure::fig9a, 11, 120), LimitError);     // 121 rows, one more than allowed
  EXPECT_EQ(sweep(Figure::fig9a, 11, 121).rows.size(), 121u);  // the limit itself passes
  EXPECT_THROW(sweep(Figure::error_map, 578), LimitError);     // 1002252 rows
  for (const Figure f : figures()) EXPECT_NO_THROW(sweep_rows(f, 2)) << figure_name(f);
}

TEST(Limits, ASensitivityCurveIsRefusedPastItsPointsBeforeAllocating) {
  const Mode m(2.0);
  const Shaper s = zv_shaper(m);
  const LimitError e = limit_error([&] { sensitivity_curve(s, m, 0.5, 1.5, 10'000'000); });
  EXPECT_STREQ(e.what(), "points 10000000 needs 10000000 ratios, more than max_points 1000000");
  EXPECT_THROW(sensitivity_curve(s, m, 0.5, 1.5, 12, 11), LimitError);
  const SensitivityCurve c = sensitivity_curve(s, m, 0.5, 1.5, 11, 11);
  ASSERT_EQ(c.ratio.size(), 11u);
  EXPECT_NEAR(c.vibration[5], 0.0, 1e-15);  // r = 1
  EXPECT_NEAR(c.vibration[0], std::abs(std::cos(pi / 4)), 1e-15);
}

TEST(Limits, ARangeDesignEstimatesItsSearchFirst) {
  const double hz = 2.0 * pi;
  const LimitError e = limit_error([&] { design_for_range(hz, 8300 * hz, 0.0, 0.05); });
  EXPECT_EQ(e.argument(), "freq_range");
  EXPECT_EQ(e.limit(), "max_evaluations");
  EXPECT_NE(std::string(e.what()).find("freq_range 1:8300 Hz needs 6091044000 impulse terms"), std::string::npos)
      << e.what();
  // A frequency out of Mode's range names the range, in Hz, not an internal wn.
  try {
    design_for_range(2e-9 * pi, 2e9 * pi, 0.0, 0.05);
    ADD_FAILURE() << "no refusal";
  } catch (const ArgumentError& a) {
    EXPECT_EQ(a.argument(), "freq_range");
    EXPECT_NE(std::string(a.what()).find("(1e-09:1e+09 Hz) reaches 1e+09 Hz"), std::string::npos) << a.what();
  }
}

TEST(Limits, GoldenSectionEndsAtEveryScaleWithTheSameDesign) {
  // The window's ratios run to 8300 (one ulp 1.8e-12, above the old absolute 1e-12 that never
  // ended): the search ends and, as V depends on ratios only, designs the same at any scale.
  const ShaperType zv[] = {ShaperType::zv};
  const RangeDesign wide = design_for_range(1.0, 8300.0, 0.0, 0.05, zv, 1'000'000'000);
  ASSERT_EQ(wide.candidates.size(), 1u);
  EXPECT_NEAR(wide.candidates[0].worst, 1.0, 1e-6);  // no ZV covers 1:8300
  for (const double lo : {1e-9, 1.0, 1e8}) {
    const RangeDesign d = design_for_range(lo, 1.5 * lo, 0.0, 0.05, zv);
    ASSERT_EQ(d.candidates.size(), 1u) << lo;
    EXPECT_NEAR(d.candidates[0].design.wn() / lo, 1.25, 1e-6) << lo;  // the midpoint (V rises alike both sides)
    EXPECT_NEAR(d.candidates[0].worst, std::sin(pi / 2 * 0.5 / 2.5), 1e-9) << lo;
  }
}

TEST(Limits, AMoveWhoseTimesCannotResolveItsShapedPulseIsRefused) {
  Move slow;
  slow.mode = Mode::from_hz(0.5);
  try {  // 1 at 1e308/s lasts 1e-308 s beside a 1 s shaper: half the pulse would be lost
    rest_to_rest(slow, {1.0, 1e308, std::nullopt});
    ADD_FAILURE() << "no refusal";
  } catch (const ArgumentError& e) { EXPECT_EQ(e.argument(), "speed") << e.what(); }
  Move fast;
  fast.mode = Mode::from_hz(1.5e8);
  try {  // 1e10 s long, its ZV impulses 3.3 ns apart would merge (|R| = 1)
    rest_to_rest(fast, {1e10, 1.0, std::nullopt});
    ADD_FAILURE() << "no refusal";
  } catch (const ArgumentError& e) { EXPECT_EQ(e.argument(), "distance") << e.what(); }
  const MoveOutcome ok = rest_to_rest(fast, {1e-3, 1.0, std::nullopt});  // 1 ms: resolved
  // Rounding each impulse's time to half an ulp of t_f = 1e-3 s moves its phase by wd ulp(t_f) / 2:
  // |R| <= sum |a_i| wd ulp(t_f) / 2 = 9.4e8 x 1.1e-19 = 1e-10 (measured 2.6e-12).
  EXPECT_NEAR(ok.whole.r.magnitude(), 0.0, 1e-10);
  EXPECT_NEAR(ok.position_error, 0.0, 1e-12);
}

TEST(Limits, AShaperHasAtMost65536ImpulsesAndAProductIsRefusedBeforeAllocating) {
  std::vector<Impulse> many;
  for (std::size_t i = 0; i <= Shaper::max_impulses; ++i) many.push_back({static_cast<double>(i), 1.0});
  EXPECT_EQ(Shaper::make(many).status(), Status::too_many_impulses);
  many.pop_back();
  EXPECT_EQ(Shaper::make(many)->impulses().size(), Shaper::max_impulses);
  // 16 distinct ZV modes: 2^16 impulses, the limit; a 17th doubles it.
  ShaperSpec spec(ShaperType::zv);
  for (int i = 0; i < 16; ++i) spec.modes.push_back(Mode(1.0 + std::sqrt(2.0 + i)));
  const Expected<Shaper> at = design_shaper(spec, spec.modes[0]);
  ASSERT_TRUE(at) << message(at.status());
  EXPECT_EQ(at->impulses().size(), Shaper::max_impulses);
  spec.modes.push_back(Mode(100.0));
  const Expected<Shaper> past = design_shaper(spec, spec.modes[0]);
  EXPECT_EQ(past.status(), Status::too_many_impulses);
  EXPECT_EQ(past.got(), 131072.0);
}

TEST(Limits, ASweepOfTheUsersMoveCountsRowsAndCommandKnots) {
  MoveSweep s;
  s.move.command = PiecewiseLinear::step(1.0);
  s.points = 1'000'001;  // one row more than allowed
  EXPECT_EQ(limit_error([&] { sweep_move(s); }).argument(), "points");
  std::vector<Knot> k;
  for (int i = 0; i <= 100; ++i) k.push_back({0.1 * i, static_cast<double>(i % 2)});
  s.move.command = PiecewiseLinear(std::move(k));
  s.to = 1.0;                                 // the command ends at 0: no default width
  s.points = 1'000'000;                       // the rows pass, 10^6 x 101 knots do not
  s.max_evaluations = 1'000'000'000'000'000;  // the box's limit, which does not bound this
  const LimitError e = limit_error([&] { sweep_move(s); });
  EXPECT_EQ(e.limit(), "max_knot_evaluations");  // limits::knot_evaluations, fixed (it named max_evaluations)
  EXPECT_NE(std::string(e.what()).find("more than max_knot_evaluations 100000000"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("needs 101000000 evaluations of a command of 101 knots"), std::string::npos)
      << e.what();
  s.points = 3;
  EXPECT_EQ(sweep_move(s).rows.size(), 3u);
}
