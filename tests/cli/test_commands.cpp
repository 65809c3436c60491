// The subcommands' functions (cli/commands/), called without the binary: each report against
// numbers computed here from the paper's formulas. test_cli.cpp checks the binary end to end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "commands/predict.hpp"
#include "commands/shaper.hpp"
#include "commands/stream.hpp"
#include "commands/sweep.hpp"
#if POSICAST_HAS_SIM
#include "commands/crane.hpp"
#endif

namespace posicast::cli {
namespace {

namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("posicast-commands-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

// A unit step at t = 1 s sampled every 10 ms for 3 s.
fs::path step_csv() {
  const fs::path p = scratch("step.csv");
  std::ofstream f(p);
  f << "t,u\n";
  for (int k = 0; k <= 300; ++k) f << k / 100.0 << ',' << (k >= 100 ? 1 : 0) << '\n';
  return p;
}

TEST(Commands, ShaperReportIsEqs1To4) {
  const double zeta = 0.01;
  const Report r = shaper_report({Mode::from_hz(0.25, zeta), ShaperType::zv});
  const double x = pi * zeta / std::sqrt(1.0 - zeta * zeta);
  const double wd = 2.0 * pi * 0.25 * std::sqrt(1.0 - zeta * zeta);
  EXPECT_EQ(r.json.at("type"), "zv");
  ASSERT_EQ(r.json.at("impulses").size(), 2u);
  EXPECT_NEAR(r.json["impulses"][0]["a"].get<double>(), std::exp(x) / (1.0 + std::exp(x)), 1e-15);
  EXPECT_NEAR(r.json["impulses"][1]["t"].get<double>(), pi / wd, 1e-14);
  EXPECT_LT(r.json.at("residual").get<double>(), 1e-15);
  EXPECT_EQ(r.text.rfind("zv shaper for wn = 1.5708 rad/s (0.25 Hz), zeta = 0.01\n", 0), 0u) << r.text;
}

TEST(Commands, PredictReportGivesEq12ThreeWays) {
  PredictRequest req{Mode(2.0, 0.05), ShaperType::zv, StepCommand{1.0}, {}};
  req.drive.deadzone = 0.25;
  const Report r = predict_report(req);
  const double expected = 0.25 * std::exp(-pi * 0.05 / std::sqrt(1.0 - 0.05 * 0.05));  // eq. (12), d < A1 H
  EXPECT_NEAR(r.json.at("r_value").get<double>(), expected, 1e-12);
  EXPECT_NEAR(r.json.at("closed_form").get<double>(), expected, 1e-12);
  EXPECT_NEAR(r.json.at("simulated").get<double>(), expected, 1e-9);
  EXPECT_EQ(r.json.at("closed_form_equation"), "12");
  EXPECT_NE(r.text.find("(eq. 12)"), std::string::npos) << r.text;
}

TEST(Commands, PredictOfAMoveBackToRestHasNoRatioToH) {
  const fs::path p = scratch("back.csv");
  std::ofstream(p) << "t,u\n0,1\n2,0\n";
  PredictRequest req{Mode(2.0), ShaperType::zv, FileCommand{p.string(), Interp::hold}, {}};
  req.drive.rate_limit = 3.0;
  const Report r = predict_report(req);
  EXPECT_TRUE(r.json.at("r_over_H").is_null());
  EXPECT_TRUE(r.json.at("K").is_null());
  EXPECT_NE(r.text.find("|R|/H = n/a"), std::string::npos) << r.text;
  EXPECT_EQ(r.text.find("K ="), std::string::npos) << r.text;
}

TEST(Commands, ResolveDriveTurnsKIntoARateByEq19) {
  DriveRequest d;
  d.K = 8.0;
  d.deadzone = 0.1;
  const Drive drive = resolve_drive(d, -2.0, Mode(pi));  // T = 2 s: rate = |H| K / T = 8
  EXPECT_DOUBLE_EQ(*drive.rate_limit, 8.0);
  EXPECT_EQ(drive.deadzone, 0.1);
  EXPECT_FALSE(drive.inverse.has_value());
  EXPECT_THROW(resolve_drive(d, 0.0, Mode(pi)), Error);
}

TEST(Commands, ChoiceNamesRoundTrip) {
  for (Interp i : {Interp::hold, Interp::linear}) EXPECT_EQ(parse_interp(interp_name(i)), i);
  for (GridPlacement g : {GridPlacement::split, GridPlacement::nearest}) EXPECT_EQ(parse_placement(placement_name(g)), g);
  for (PlantKind k : {PlantKind::crane_payload, PlantKind::oscillator}) EXPECT_EQ(parse_plant(plant_name(k)), k);
  EXPECT_EQ(plant_name(PlantKind::crane_payload), "crane");
  EXPECT_FALSE(parse_interp("cubic").has_value());
}

TEST(Commands, ShapeReportStreamsTheZvStaircase) {
  // wn = 2 pi: t2 = 0.5 s, 50 samples, on the grid: the output is exactly the ZV staircase.
  const fs::path out = scratch("shaped.csv");
  const Report r = shape_report({Mode(2.0 * pi), ShaperType::zv, {step_csv().string(), out.string()}});
  EXPECT_EQ(r.json.at("rows").get<std::size_t>(), 301u + 50u);
  EXPECT_NEAR(r.json.at("dt").get<double>(), 0.01, 1e-15);
  const auto rows = lines_of(out);
  ASSERT_EQ(rows.size(), 1u + 301u + 50u);
  EXPECT_EQ(rows[0], "t,u");
  EXPECT_EQ(rows[1 + 99].substr(rows[100].find(',')), ",0");
  EXPECT_EQ(rows[1 + 100].substr(rows[101].find(',')), ",0.5");  // A1 = 1/2 at zeta = 0
  EXPECT_EQ(rows[1 + 150].substr(rows[151].find(',')), ",1");
  EXPECT_NE(r.text.find("residual vibration"), std::string::npos);
}

TEST(Commands, SimulateReportGivesEq12ThroughTheStreams) {
  // Undamped, impulses on the grid, a static drive: the streamed residual is eq. (12)'s d exactly.
  SimulateRequest req{Mode(2.0 * pi), ShaperType::zv, {}, {step_csv().string(), scratch("sim.csv").string()}, {}};
  req.drive.deadzone = 0.25;
  const Report r = simulate_report(req);
  EXPECT_NEAR(r.json.at("residual_over_p_unit").get<double>(), 0.25, 1e-9);
  const auto rows = lines_of(scratch("sim.csv"));
  EXPECT_EQ(rows[0], "t,command,shaped,deadzone,plant");
  EXPECT_EQ(rows.size() - 1, r.json.at("rows").get<std::size_t>());
  // t_end is the last row's time.
  const std::string& last = rows.back();
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), r.json.at("t_end").get<double>(), 1e-12);
}

TEST(Commands, SweepReportSaysHowWellTheColumnsAgree) {
  const fs::path out = scratch("fig4.csv");
  const Report r = sweep_report({Figure::fig4, out.string(), 5});
  EXPECT_EQ(r.json.at("rows").get<std::size_t>(), 6u * 5u);  // five zetas and the unshaped curve
  EXPECT_LT(r.json.at("max_closed_minus_numeric").get<double>(), 1e-12);
  EXPECT_EQ(lines_of(out).size(), 1u + 30u);
}

#if POSICAST_HAS_SIM
TEST(Commands, CraneExperimentNamesRoundTrip) {
  for (auto k : {CraneExperimentKind::deadzone, CraneExperimentKind::mitigation, CraneExperimentKind::trace})
    EXPECT_EQ(parse_crane_experiment(crane_experiment_name(k)), k);
  EXPECT_FALSE(parse_crane_experiment("fig11").has_value());
}

TEST(Commands, CraneTraceNeedsAnOutputFile) {
  CraneRequest req;
  req.experiment = CraneExperimentKind::trace;
  EXPECT_THROW(crane_report(req), Error);
  req.crane.zeta = 1.5;  // validated when the crane is built, before anything runs
  req.out = scratch("trace.csv").string();
  EXPECT_THROW(crane_report(req), Error);
  EXPECT_FALSE(fs::exists(*req.out));
}
#endif

TEST(Commands, RenderRefusesNonFiniteJson) {
  Report r{{{"x", std::nan("")}}, "text\n"};
  EXPECT_EQ(render(r, false), "text\n");
  EXPECT_THROW(render(r, true), Error);
}

}  // namespace
}  // namespace posicast::cli
