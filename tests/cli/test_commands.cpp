// The subcommands' functions (cli/commands/), called without the binary: each report against
// numbers computed here from the paper's formulas. test_cli.cpp checks the binary end to end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "commands/advise.hpp"
#include "commands/design.hpp"
#include "commands/export.hpp"
#include "commands/move.hpp"
#include "commands/predict.hpp"
#include "commands/sensitivity.hpp"
#include "commands/shaper.hpp"
#include "commands/stream.hpp"
#include "commands/sweep.hpp"
#include "posicast/analysis/box_design.hpp"
#include "posicast/io/export_tracking.hpp"
#if POSICAST_HAS_SIM
#include "commands/crane.hpp"
#include "commands/identify.hpp"
#endif

namespace posicast::cli {
namespace {

namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

fs::path scratch_dir() { return fs::temp_directory_path() / ("posicast-commands-" + std::to_string(::getpid())); }

fs::path scratch(const std::string& name) {
  fs::create_directories(scratch_dir());
  return scratch_dir() / name;
}

// Removes the scratch files when the tests end.
struct Scratch : ::testing::Environment {
  void TearDown() override { fs::remove_all(scratch_dir()); }
};
const auto* const scratch_cleanup = ::testing::AddGlobalTestEnvironment(new Scratch);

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
  const Report r = shaper_report({{Mode::from_hz(0.25, zeta)}, ShaperType::zv});
  const double x = pi * zeta / std::sqrt(1.0 - zeta * zeta);
  const double wd = 2.0 * pi * 0.25 * std::sqrt(1.0 - zeta * zeta);
  EXPECT_EQ(r.json.at("type"), "zv");
  ASSERT_EQ(r.json.at("impulses").size(), 2u);
  EXPECT_NEAR(r.json["impulses"][0]["a"].get<double>(), std::exp(x) / (1.0 + std::exp(x)), 1e-15);
  EXPECT_NEAR(r.json["impulses"][1]["t"].get<double>(), pi / wd, 1e-14);
  EXPECT_LT(r.json.at("residual").get<double>(), 1e-15);
  EXPECT_EQ(r.text.rfind("zv shaper for wn = 1.5708 rad/s (0.25 Hz), zeta = 0.01\n", 0), 0u) << r.text;
}

TEST(Commands, ShaperReportPrintsTheSampledTapsAndDesignsOnePerMode) {
  // ZV at 0.25 Hz: its second impulse at 2 s is 6.67 samples of 0.3 s; split placement shares it
  // between delays 6 and 7 so that the weights sum to 1 and the mean delay is kept.
  ShaperRequest req{{Mode::from_hz(0.25)}, ShaperType::zv, 0.3, GridPlacement::split};
  const Report r = shaper_report(req);
  const auto& taps = r.json.at("taps");
  ASSERT_EQ(taps.size(), 3u);
  double sum = 0.0, mean = 0.0;
  for (const auto& tap : taps) {
    sum += tap.at("weight").get<double>();
    mean += tap.at("weight").get<double>() * tap.at("delay").get<double>() * 0.3;
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(mean, 0.5 * 2.0, 1e-14);  // the ZV's mean delay: a2 t2 = 1 s
  EXPECT_EQ(taps[1].at("delay"), 6);
  EXPECT_NEAR(taps[1].at("weight").get<double>(), 0.5 * (7.0 - 2.0 / 0.3), 1e-14);
  // Two modes (hook and payload): a ZVD for each, convolved; no residual at either.
  ShaperRequest two{{Mode::from_hz(0.3, 0.02), Mode::from_hz(0.8, 0.05)}, ShaperType::zvd};
  const Report t = shaper_report(two);
  EXPECT_EQ(t.json.at("impulses").size(), 9u);
  EXPECT_EQ(t.json.at("modes").size(), 2u);
  EXPECT_LT(t.json.at("residual").get<double>(), 1e-14);
}

TEST(Commands, ExportJsonIsValidJsonWithTheShapersImpulsesAndTaps) {
  // the same shaper and taps as `posicast shaper --dt`, for two modes convolved
  const std::vector<Mode> modes{Mode::from_hz(0.3, 0.02), Mode::from_hz(0.8, 0.05)};
  ExportCommand req;
  req.format = ExportFormat::json;
  req.modes = modes;
  req.spec = ShaperType::zvd;
  req.dt = 0.02;
  const Report r = export_report(req);
  const nlohmann::json j = nlohmann::json::parse(r.text);  // the export itself is one JSON object
  EXPECT_EQ(r.json.at("text"), r.text);
  const Report shaper = shaper_report({modes, ShaperType::zvd, 0.02, GridPlacement::split});
  EXPECT_EQ(j.at("impulses"), shaper.json.at("impulses"));
  const auto& taps = shaper.json.at("taps");  // lead first (delay 0), then the delayed taps
  ASSERT_EQ(taps.size(), j.at("taps").at("delay").size() + 1);
  EXPECT_EQ(taps[0].at("weight"), j.at("taps").at("lead"));
  for (std::size_t i = 1; i < taps.size(); ++i) {
    EXPECT_EQ(taps[i].at("delay"), j.at("taps").at("delay")[i - 1]);
    EXPECT_EQ(taps[i].at("weight"), j.at("taps").at("gain")[i - 1]);
  }
  // --out: the file holds the text, the report says where
  const std::string path = (std::filesystem::temp_directory_path() / ("export-" + std::to_string(::getpid()))).string();
  req.out = path;
  const Report written = export_report(req);
  std::ifstream in(path);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  EXPECT_EQ(file, r.text);
  EXPECT_EQ(written.json.at("out"), path);
}

TEST(Commands, ExportOfAFrequencyRangeIsTheTrackingHeaderOfTheUnitDesign) {
  // --freq-range: the family designed at wn = 1 rad/s (its times the mode's phases) through
  // tracking_c_header, which tests/io/test_export_tracking.cpp compiles against the stream.
  ExportCommand req;
  req.format = ExportFormat::c_header;
  req.modes = {Mode::from_hz(5.0, 0.02)};  // its frequency is ignored: only the range and zeta count
  req.spec = ShaperType::ei;
  req.dt = 0.005;
  req.name = "z_axis";
  req.freq_range = std::pair{1.0, 3.0};
  req.amplitudes = TrackingAmplitudes::position_command;
  const std::string expected = tracking_c_header({designed_shaper(ShaperType::ei, Mode(1.0, 0.02)), "ei, zeta 0.02",
                                                  0.005, 1.0, 3.0, TrackingAmplitudes::position_command, "z_axis"});
  EXPECT_EQ(export_report(req).text, expected);
}

TEST(Commands, PredictReportGivesEq12ThreeWays) {
  PredictRequest req{Mode(2.0, 0.05), ShaperType::zv, StepCommand{1.0}, {}};
  req.drive.deadzone = 0.25;
  const Report r = predict_report(req);
  const double expected = 0.25 * std::exp(-pi * 0.05 / std::sqrt(1.0 - 0.05 * 0.05));  // eq. (12), d < A1 H
  EXPECT_NEAR(r.json.at("r_value").get<double>(), expected, 1e-12);
  EXPECT_NEAR(r.json.at("closed_form").get<double>(), expected, 1e-12);
  EXPECT_NEAR(r.json.at("simulated").get<double>(), expected, 1e-13);  // measured 1.4e-16
  EXPECT_EQ(r.json.at("closed_form_equation"), "12");
  EXPECT_NE(r.text.find("(eq. 12)"), std::string::npos) << r.text;
}

TEST(Commands, DesignForACableRangePicksTheShortestShaperThatMeetsVtol) {
  DesignRequest req;
  req.box.ranges.lengths = std::pair{3.0, 12.0};
  req.box.deadzone = 0.2;
  req.box.step = 1.0;
  req.options.compensate = true;
  req.options.families = {ShaperType::zvd, ShaperType::ei, ShaperType::two_hump_ei, ShaperType::si};
  const Report r = design_report(req);
  ASSERT_TRUE(r.json.at("feasible").get<bool>()) << r.text;
  EXPECT_LE(r.json.at("worst_vibration").get<double>(), 0.05 * (1 + 1e-6));
  EXPECT_LE(r.json.at("worst_residual").get<double>(), 0.05 * (1 + 1e-6));
  const double duration = r.json.at("duration").get<double>();
  for (const auto& c : r.json.at("candidates")) {
    if (c.at("feasible").get<bool>()) { EXPECT_GE(c.at("duration").get<double>(), duration); }
    // A banded family's design band (ratios of design_freq, around the range's); the design vtol
    // of every family that takes one (si's and the EI families').
    const bool si = c.at("type") == "si";
    ASSERT_EQ(c.contains("band"), si);
    ASSERT_EQ(c.contains("design_vtol"), si || c.at("type").get<std::string>().find("ei") != std::string::npos);
    if (!si) continue;
    const double f = c.at("design_freq").get<double>(), hz = std::sqrt(9.80665) / (2 * pi);
    EXPECT_LE(c["band"][0].get<double>() * f, hz / std::sqrt(12.0) * (1 + 1e-12));
    EXPECT_GE(c["band"][1].get<double>() * f, hz / std::sqrt(3.0) * (1 - 1e-12));
    EXPECT_LE(c.at("design_vtol").get<double>(), 0.05);
  }
  EXPECT_NEAR(r.json["freq_range"][1].get<double>(), std::sqrt(9.80665 / 3.0) / (2 * pi), 1e-15);
  // A known width: the inverse d_m = d restores the linear chain (Sec. 4.1), so the residual through
  // the drive is the shaper's own V. d = 0.2 is a point of the 13-width scan (1.5 d x 8/12), which
  // golden section does not beat: measured 3e-17 from d, and the worsts 4e-17 apart.
  EXPECT_NEAR(r.json.at("d_m").get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(r.json.at("worst_residual").get<double>(), r.json.at("worst_vibration").get<double>(), 1e-12);
  // The worst at a cable of the range, reported in metres beside |R|/H.
  const double L = r.json.at("worst_at").at("length").get<double>();
  EXPECT_GE(L, 3.0 - 1e-9);
  EXPECT_LE(L, 12.0 + 1e-9);
  EXPECT_GT(r.json.at("worst_sway").get<double>(), 0.0);
  // With every family, a unity-magnitude one wins: its staircase has levels 0 and H only, so the
  // dead-zone scales it by (H - d) / H and no inverse is needed (docs/theory.md).
  req.options.families.clear();
  const Report um = design_report(req);
  EXPECT_EQ(um.json.at("type").get<std::string>().rfind("um_", 0), 0u) << um.text;
  EXPECT_EQ(um.json.at("d_m").get<double>(), 0.0);
  EXPECT_NEAR(um.json.at("worst_residual").get<double>(), 0.8 * um.json.at("worst_vibration").get<double>(), 1e-9);
  EXPECT_LT(um.json.at("duration").get<double>(), duration);
  // A range no family covers: the lowest worst, flagged, not an error.
  DesignRequest none;
  none.box.ranges.freqs = std::pair{0.1, 3.0};
  const Report n = design_report(none);
  EXPECT_FALSE(n.json.at("feasible").get<bool>());
  for (const auto& c : n.json.at("candidates"))
    EXPECT_GE(std::max(c.at("worst_vibration").get<double>(), c.at("worst_residual").get<double>()),
              n.json.at("worst_residual").get<double>() - 1e-12);
}

TEST(Commands, DesignSaysWhetherItIsCertifiedAndWhatItExceeds) {
  // 1-1.2 Hz at vtol 0.9 (BoxDesign.CertifiedIsFeasibleByTheVerifiedBoundsNotTheWorstFound): zv
  // and um_si (the chosen) only feasible, at vtol; the JSON's flag is its bounds' against vtol.
  // Near Mode's frequency limit zv's design is held there and certified.
  DesignRequest req;
  req.box.ranges.freqs = std::pair{1.0, 1.2};
  req.options.vtol = 0.9;
  req.options.families = {ShaperType::zv, ShaperType::um_si};
  const Report r = design_report(req);
  EXPECT_TRUE(r.json.at("feasible").get<bool>());
  EXPECT_FALSE(r.json.at("certified").get<bool>());
  ASSERT_EQ(r.json.at("candidates").size(), 2u);
  for (const auto& c : r.json.at("candidates")) {
    const double bound =
        std::max(c.at("worst_vibration_bound").get<double>(), c.at("worst_residual_bound").get<double>());
    EXPECT_EQ(c.at("certified").get<bool>(), c.at("feasible").get<bool>() && bound <= 0.9) << c.dump();
    EXPECT_FALSE(c.at("certified").get<bool>()) << c.dump();
  }
  EXPECT_NE(r.text.find("not certified: a bound exceeds vtol"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("V 0.9      |R|/H 0.9      meets (its bound does not)\n"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("at vtol 0.9 meets (its bound does not)\n"), std::string::npos) << r.text;
  req.box.ranges.freqs = std::pair{1.2e8, 1.5e8};
  req.options.families = {ShaperType::zv};
  const Report held = design_report(req);
  EXPECT_TRUE(held.json.at("certified").get<bool>()) << held.text;
  EXPECT_NE(held.text.find("meets, certified\n"), std::string::npos) << held.text;
  EXPECT_NE(held.text.find("certified: no point of the box exceeds vtol"), std::string::npos) << held.text;
  req.box.ranges.freqs = std::pair{1.0, 1.2};
  // 3-6 m, no shaper of 1 s or less: EI meets vtol 0.05 in 3.9 s, and the text said it "exceeds"
  // (read: vtol) and that a bound, not the duration, kept the chosen one from being certified.
  req.box.ranges = {};
  req.box.ranges.lengths = std::pair{3.0, 6.0};
  req.options.vtol = 0.05, req.options.max_duration = 1.0;
  req.options.families = {ShaperType::zv, ShaperType::ei};
  const Report t = design_report(req);
  EXPECT_FALSE(t.json.at("feasible").get<bool>());
  const nlohmann::json& ei = t.json.at("candidates").at(1);
  ASSERT_EQ(ei.at("type"), "ei");
  EXPECT_LE(ei.at("worst_residual").get<double>(), 0.05 * (1 + 1e-6));  // vtol met: only the duration fails
  EXPECT_GT(ei.at("duration").get<double>(), 1.0);
  EXPECT_NE(t.text.find("NO FAMILY MEETS VTOL WITHIN --max-duration; the lowest worst: ei"), std::string::npos)
      << t.text;
  EXPECT_NE(t.text.find("; not certified: longer than --max-duration\n"), std::string::npos) << t.text;
  EXPECT_EQ(t.text.find("exceeds vtol"), std::string::npos) << t.text;
  EXPECT_NE(t.text.find(" exceeds --max-duration\n"), std::string::npos) << t.text;
}

TEST(Commands, PredictWithAFrequencyErrorUsesTheDesignMode) {
  // A ZV designed for 2.2 rad/s on a 2 rad/s plant, no drive: |R| = |cos(pi/2 w/w_design)| (zeta = 0).
  PredictRequest req{Mode(2.0), ShaperType::zv, StepCommand{1.0}, {}};
  req.shaper.modes = {Mode(2.2)};
  const Report r = predict_report(req);
  const double expected = std::abs(std::cos(pi / 2 * 2.0 / 2.2));
  EXPECT_NEAR(r.json.at("r_value").get<double>(), expected, 1e-14);
  EXPECT_NEAR(r.json.at("simulated").get<double>(), expected, 1e-13);
  EXPECT_NEAR(r.json["shaper"]["impulses"][1]["t"].get<double>(), pi / 2.2, 1e-15);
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

TEST(Commands, DriveOfTurnsKIntoARateByEq19AndNamesKWhenItCannot) {
  DriveRequest d;
  d.K = 8.0;
  d.deadzone = 0.1;
  const Drive drive = drive_of(d, -2.0, Mode(pi));  // T = 2 s: rate = |H| K / T = 8
  ASSERT_TRUE(drive.rate_limit.has_value());
  EXPECT_DOUBLE_EQ(*drive.rate_limit, 8.0);
  EXPECT_EQ(drive.deadzone, 0.1);
  EXPECT_FALSE(drive.inverse.has_value());
  const auto error_of = [&d](double H, const Mode& m) {
    try {
      drive_of(d, H, m);
    } catch (const Error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(0.0, Mode(pi)), "--K needs a command whose final value H is not 0 (rate = H K / T)");
  d.K = 1e300;  // |H| K / T overflows
  EXPECT_EQ(error_of(1e300, Mode(pi)),
            "--K 1e+300 with H = 1e+300 and T = 2 s gives the rate limit |H| K / T = inf (eq. 19), but the rate limit "
            "must be a finite number > 0");
}

TEST(Commands, PredictThroughTheDriveBeyondThePaper) {
  // An asymmetric dead-zone: a step of -1 meets only the negative side, so eq. (12) with d_neg.
  PredictRequest req{Mode(2.0, 0.05), ShaperType::zv, StepCommand{-1.0}, {}};
  req.drive.deadzone = 0.3;
  req.drive.deadzone_negative = 0.1;
  Report r = predict_report(req);
  const double K = std::exp(-pi * 0.05 / std::sqrt(1.0 - 0.05 * 0.05));
  EXPECT_NEAR(r.json.at("r_value").get<double>(), 0.1 * K, 1e-12);
  EXPECT_NEAR(r.json.at("simulated").get<double>(), 0.1 * K, 1e-12);
  EXPECT_NEAR(r.json.at("closed_form").get<double>(), 0.1 * K, 1e-12);
  EXPECT_EQ(r.json.at("closed_form_equation"), "12g");
  EXPECT_EQ(r.json.at("deadzone_negative").get<double>(), 0.1);
  EXPECT_TRUE(r.json.at("saturation").is_null());
  EXPECT_NE(r.text.find("H = -1, dead-zone d_pos = 0.3, d_neg = 0.1\n"), std::string::npos) << r.text;
  req.command = StepCommand{1.0};  // the positive side
  EXPECT_NEAR(predict_report(req).json.at("r_value").get<double>(), 0.3 * K, 1e-12);
  // Saturation and backlash, rate limited: no closed form; the R-value is the simulation's.
  req.drive.saturation = 0.6;
  req.drive.backlash = 0.05;
  req.drive.K = 4.0;
  r = predict_report(req);
  EXPECT_TRUE(r.json.at("closed_form").is_null());
  EXPECT_NEAR(r.json.at("r_value").get<double>(), r.json.at("simulated").get<double>(), 1e-9);
  EXPECT_EQ(r.json.at("saturation").get<double>(), 0.6);
  EXPECT_EQ(r.json.at("backlash").get<double>(), 0.05);
  // The drive in words, in chain order (describe(), from rt's drive_blocks): rate 4 = |H| K / T.
  EXPECT_NE(r.text.find("dead-zone d_pos = 0.3, d_neg = 0.1, speed limit 0.6 command units, rate limit "),
            std::string::npos)
      << r.text;
  EXPECT_NE(r.text.find(" command units/s (K = 4), backlash b = 0.05\n"), std::string::npos) << r.text;
  const Drive d = drive_of(req.drive, 1.0, req.mode);
  EXPECT_EQ(d.saturation, 0.6);
  EXPECT_EQ(d.deadzone_negative, 0.1);
  EXPECT_EQ(d.backlash, 0.05);
}

TEST(Commands, SimulateThroughTheDriveBeyondThePaper) {
  // Undamped, impulses on the grid: the ZV levels 0.5 and 1 through the dead-zone (0.25 up,
  // 0.1 down), an idle speed limit of 2 and a backlash of 0.05 give 0.2 and 0.7: jumps 0.2 and
  // 0.5 half a period apart, |R| = 0.3, as a dead-zone of 0.3 would (eq. 12, zeta = 0).
  SimulateRequest req{Mode(2.0 * pi), ShaperType::zv, {}, {step_csv().string(), scratch("beyond.csv").string()}, {}};
  req.drive.deadzone = 0.25;
  req.drive.deadzone_negative = 0.1;
  req.drive.saturation = 2.0;
  req.drive.backlash = 0.05;
  const Report r = simulate_report(req);
  EXPECT_NEAR(r.json.at("residual_over_p_unit").get<double>(), 0.3, 1e-13);
  const auto rows = lines_of(scratch("beyond.csv"));
  EXPECT_EQ(rows[0], "t,command,shaped,asymmetric_deadzone,saturation,backlash,plant");
}

// Every choice has its own name, and the tables list every value of the enum.
template <class E>
std::vector<std::string_view> names(std::span<const E> values, std::string_view (*name)(E) noexcept) {
  std::vector<std::string_view> out;
  for (E v : values) out.push_back(name(v));
  return out;
}

TEST(Commands, ChoicesHaveTheirNames) {
  EXPECT_EQ(names(interps(), interp_name), (std::vector<std::string_view>{"hold", "linear"}));
  EXPECT_EQ(names(placements(), placement_name), (std::vector<std::string_view>{"split", "nearest", "ramp"}));
  EXPECT_EQ(names(plant_kinds(), plant_name), (std::vector<std::string_view>{"crane", "oscillator"}));
#if POSICAST_HAS_SIM
  EXPECT_EQ(names(crane_experiments(), crane_experiment_name),
            (std::vector<std::string_view>{"deadzone", "mitigation", "trace", "hoist", "log"}));
  EXPECT_EQ(names(hoist_profiles(), hoist_profile_name), (std::vector<std::string_view>{"smooth", "linear"}));
#endif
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
  EXPECT_NEAR(r.json.at("residual_over_p_unit").get<double>(), 0.25, 1e-13);  // measured 1.5e-15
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
TEST(Commands, CraneDeadzoneReportMeasuresEq12) {
  // Two moves, d = 0 and d = H: eq. (12) says neither leaves sway; the camera fits agree with the
  // linear model of the real drive (its rate limit leaves a little at d = 0) within their 95%
  // intervals (fixed seed).
  CraneRequest req;
  req.points = 2;
  const Report r = crane_report(req);
  ASSERT_EQ(r.json.at("trials").size(), 2u);
  for (const auto& t : r.json["trials"]) {
    EXPECT_EQ(t.at("theory").get<double>(), 0.0);
    EXPECT_LE(std::abs(t.at("measured").get<double>() - t.at("theory_linear").get<double>()),
              t.at("uncertainty").get<double>());
  }
  EXPECT_TRUE(r.json.at("crane").at("drive_lag_s").is_null());
  EXPECT_NE(r.text.find("deadzone experiment, seed 1"), std::string::npos) << r.text;
}

TEST(Commands, CraneHoistReportRanksTheShapers) {
  // 3 -> 12 m during a 9 m move: the ZV designed at 3 m leaves ~half the unshaped sway, the
  // tracking ZV and the robust shaper a few percent at most (sim/test_hoist.cpp asserts the numbers).
  CraneRequest req;
  req.experiment = CraneExperimentKind::hoist;
  req.out = scratch("hoist.csv").string();
  const Report r = crane_report(req);
  ASSERT_EQ(r.json.at("trials").size(), 5u);
  const auto measured = [&](std::size_t i) { return r.json["trials"][i].at("measured").get<double>(); };
  EXPECT_EQ(r.json["trials"][1].at("shaping"), "fixed_zv");
  EXPECT_GT(measured(1), 0.3);
  EXPECT_LT(measured(2), 0.03);
  EXPECT_LT(measured(3), 0.05);
  EXPECT_EQ(r.json["trials"][4].at("shaping"), "tracking_zv_design");  // (T1) alone, beside (T2)
  EXPECT_LT(measured(2), measured(4));
  EXPECT_EQ(r.json.at("robust").at("type"), r.json["trials"][3].at("shaper"));
  EXPECT_EQ(r.json.at("crane").at("final_cable_length_m").get<double>(), 12.0);
  EXPECT_EQ(lines_of(*req.out).size(), 1u + 5u);
  EXPECT_NE(r.text.find("hoist experiment, seed 1"), std::string::npos) << r.text;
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

TEST(Commands, SensitivityReportIsAbsCosAndItsBand) {
  SensitivityRequest req{Mode::from_hz(0.25), ShaperType::zv};
  const Report r = sensitivity_report(req);
  const auto& ratio = r.json.at("ratio");
  const auto& v = r.json.at("vibration");
  ASSERT_EQ(ratio.size(), 201u);
  ASSERT_EQ(v.size(), 201u);
  EXPECT_EQ(ratio.front().get<double>(), 0.5);
  EXPECT_EQ(ratio.back().get<double>(), 1.5);
  for (std::size_t i = 0; i < ratio.size(); ++i)
    EXPECT_NEAR(v[i].get<double>(), std::abs(std::cos(pi / 2 * ratio[i].get<double>())), 1e-14);
  const auto& band = r.json.at("insensitivity");
  const double low = 2 / pi * std::acos(0.05);
  EXPECT_EQ(band.at("vtol").get<double>(), 0.05);
  EXPECT_NEAR(band.at("low").get<double>(), low, 1e-10);
  EXPECT_NEAR(band.at("high").get<double>(), 2 - low, 1e-10);
  EXPECT_NEAR(band.at("width").get<double>(), 2 - 2 * low, 2e-10);
  EXPECT_EQ(r.json.at("type"), "zv");
  EXPECT_EQ(r.json.at("impulses").size(), 2u);
  EXPECT_NEAR(r.json.at("duration").get<double>(), 2.0, 1e-15);
  EXPECT_EQ(std::count(r.text.begin(), r.text.end(), '\n'), 3) << r.text;  // a summary, not 201 rows
  EXPECT_NE(r.text.find("r in [0.968155733527, 1.03184426647]"), std::string::npos) << r.text;
  req.table = true;
  const std::string table = sensitivity_report(req).text;
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 3 + 1 + 201);
  // A ZVD on a coarse grid; a ZV designed for another mode: no band.
  SensitivityRequest zvd{Mode(2.0), ShaperType::zvd, 0.1, 0.2, 1.8, 5};
  const Report d = sensitivity_report(zvd);
  for (std::size_t i = 0; i < 5; ++i) {
    const double c = std::cos(pi / 2 * (0.2 + 0.4 * static_cast<double>(i)));
    EXPECT_NEAR(d.json["vibration"][i].get<double>(), c * c, 1e-14);
  }
  EXPECT_NEAR(d.json["insensitivity"]["low"].get<double>(), 2 / pi * std::acos(std::sqrt(0.1)), 1e-10);
  SensitivityRequest off{Mode(2.0), ShaperType::zv};
  off.spec.modes = {Mode(2.4)};
  const Report o = sensitivity_report(off);
  EXPECT_TRUE(o.json["insensitivity"]["low"].is_null());
  EXPECT_TRUE(o.json["insensitivity"]["high"].is_null());
  EXPECT_EQ(o.json["insensitivity"]["width"].get<double>(), 0.0);
  EXPECT_NE(o.text.find("none"), std::string::npos) << o.text;
  // bad ranges name their options
  for (auto [from, to, points, option] :
       {std::tuple{1.5, 0.5, std::size_t{201}, "--from"}, std::tuple{1.0, 1.0, std::size_t{201}, "--from"},
        std::tuple{0.5, 1.5, std::size_t{1}, "--points"}, std::tuple{0.5, 1e10, std::size_t{9}, "--to"}}) {
    SensitivityRequest bad{Mode(1.0), ShaperType::zv, 0.05, from, to, points};
    try {
      sensitivity_report(bad);
      ADD_FAILURE() << option;
    } catch (const Error& e) { EXPECT_EQ(std::string(e.what()).rfind(option, 0), 0u) << e.what(); }
  }
  EXPECT_TRUE(shaper_takes_vtol(ShaperType::ei) && shaper_takes_vtol(ShaperType::si));
  EXPECT_FALSE(shaper_takes_vtol(ShaperType::zv) || shaper_takes_vtol(ShaperType::mzv));
}

TEST(Commands, AdviseReportIsTheMidpointForZv) {
  // ZV, zeta = 0.05, d in [0.1, 0.3] H: eq. (28) is kappa |D| near D = 0 (kappa = e^{-pi zeta/sqrt(1-zeta^2)}),
  // so d_m = 0.2 H leaves kappa 0.1 H at both ends; without an inverse eq. (12) gives kappa 0.3 H at d = 0.3 H.
  const double zeta = 0.05, kappa = std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta));
  const Report r = advise_report({Mode(2.0, zeta), ShaperType::zv, 2.0, 0.2, 0.6});
  EXPECT_NEAR(r.json.at("d_m").get<double>(), 0.4, 1e-12);
  // The worsts are |R|/H, as design's worst_residual (H = 2), and |R| under r_value.
  EXPECT_NEAR(r.json.at("worst_mitigated").get<double>(), kappa * 0.1, 1e-13);
  EXPECT_NEAR(r.json.at("worst_unmitigated").get<double>(), kappa * 0.3, 1e-13);
  EXPECT_NEAR(r.json.at("worst_mitigated_r_value").get<double>(), kappa * 0.2, 1e-13);
  EXPECT_NEAR(r.json.at("worst_unmitigated_r_value").get<double>(), kappa * 0.6, 1e-13);
  EXPECT_EQ(r.json.at("worst_unmitigated_d").get<double>(), 0.6);
  EXPECT_TRUE(r.json.at("mitigate").get<bool>());
  EXPECT_NE(r.text.find("advice: use the inverse dead-zone with d_m = 0.4"), std::string::npos) << r.text;
  // Near d = H with a wide range no inverse is better (Sec. 4.1): d in [0.7, 1.5] H, undamped.
  const Report n = advise_report({Mode(2.0), ShaperType::zv, -1.0, 0.7, 1.5});
  EXPECT_FALSE(n.json.at("mitigate").get<bool>());
  EXPECT_EQ(n.json.at("d_m").get<double>(), 0.0);
  EXPECT_NEAR(n.json.at("worst_unmitigated").get<double>(), 0.3, 1e-15);
  EXPECT_NE(n.text.find("advice: no inverse"), std::string::npos) << n.text;
  EXPECT_THROW(advise_report({Mode(2.0), ShaperType::zv, 1.0, 0.5, 0.2}), Error);
  EXPECT_THROW(advise_report({Mode(2.0), ShaperType::zv, 0.0, 0.1, 0.2}), Error);
}

#if POSICAST_HAS_SIM
TEST(Commands, IdentifyReportFitsTheSignalColumnAndNamesTheFile) {
  // 0.5 e^{-0.02 wn t} cos(wd t) at 50 Hz, f = 1.5 Hz, no noise: exact.
  const fs::path p = scratch("identify.csv");
  {
    std::ofstream f(p);
    f << "t,u,y\n";
    const double wn = 2 * pi * 1.5, wd = wn * std::sqrt(1 - 0.02 * 0.02);
    for (int k = 0; k < 1000; ++k)
      f << k / 50.0 << "," << (k < 100 ? 1 : 0) << ","
        << 0.5 * std::exp(-0.02 * wn * k / 50.0) * std::cos(wd * k / 50.0) << "\n";
  }
  IdentifyRequest r{p.string(), CsvColumns{std::nullopt, {std::string("y")}}, std::string("u"), {}, {}, 0.5, 1};
  const Report out = identify_report(r);
  EXPECT_NEAR(out.json.at("freq").get<double>(), 1.5, 1e-5);  // the CSV's 6 digits
  EXPECT_NEAR(out.json.at("zeta").get<double>(), 0.02, 1e-5);
  EXPECT_DOUBLE_EQ(out.json.at("from").get<double>(), 2.5);  // the command's last change at 2 s, + 0.5
  r.from = LogTime{19.9};                                    // 5 samples
  try {
    identify_report(r);
    ADD_FAILURE() << "a window of 5 samples";
  } catch (const Error& e) { EXPECT_EQ(std::string(e.what()).rfind(p.string() + ": ", 0), 0u) << e.what(); }
}
#endif

TEST(Commands, RenderRefusesNonFiniteJson) {
  Report r{{{"x", std::nan("")}}, "text\n"};
  EXPECT_EQ(render(r, false), "text\n");
  EXPECT_THROW(render(r, true), Error);
}

TEST(Commands, PredictAndMoveReportTheWorstOverTheirRangesAndTheSwayInMetres) {
  // The paper's crane: a ZVD designed at 6 m, a 0.5 m/s step through d = 0.07 and a 0.4 m/s^2
  // limit, over ropes of 4-8 m and widths of 0.05-0.1 m/s.
  PredictRequest req{Mode(pendulum_wn(6.0)), ShaperType::zvd, StepCommand{0.5}, {}};
  req.drive.deadzone = 0.07;
  req.drive.rate_limit = 0.4;
  req.drive.inverse = 0.085;
  req.ranges.lengths = std::pair{4.0, 8.0};
  req.ranges.deadzones = std::pair{0.05, 0.1};
  const Report r = predict_report(req);
  // The nominal move's sway: |R| / w_d in m (the command a velocity in m/s).
  EXPECT_NEAR(r.json.at("sway").get<double>(), r.json.at("r_value").get<double>() / pendulum_wn(6.0), 1e-15);
  const nlohmann::json& box = r.json.at("over_box");
  const double worst = box.at("worst_residual").get<double>();
  EXPECT_GE(worst, r.json.at("r_over_H").get<double>());  // the nominal move is in the box
  EXPECT_LE(worst, box.at("worst_residual_bound").get<double>());
  // The worst is predict()'s at the point it names (an independent evaluation).
  PredictRequest at = req;
  const double L = box.at("worst_at").at("length").get<double>();
  at.mode = Mode(pendulum_wn(L));
  at.shaper.modes = {Mode(pendulum_wn(6.0))};
  at.drive.deadzone = box.at("worst_at").at("deadzone").get<double>();
  at.ranges = {};
  EXPECT_NEAR(predict_report(at).json.at("r_over_H").get<double>(), worst, 1e-12);
  EXPECT_GE(L, 4.0 - 1e-12);
  EXPECT_LE(L, 8.0 + 1e-12);
  // A move over the same ranges: its worst is at least its nominal residual.
  MoveRequest m;
  m.mode = Mode(pendulum_wn(6.0));
  m.shaper = ShaperType::zvd;
  m.p2p = PointToPoint{2.0, 0.5, 0.4};
  m.drive.deadzone = 0.07;
  m.ranges = req.ranges;
  const Report mr = move_report(m);
  EXPECT_GE(mr.json.at("over_box").at("worst_residual").get<double>(), mr.json.at("r_value").get<double>() / 0.5);
}

TEST(Commands, ABoxWhoseDeadZoneSwallowsTheStepSaysWhereInTheBoxAndNamesTheNegativeSide) {
  // A 0.5 m/s step through widths of 0.6-0.7: the drive never moves, |R| = 0 everywhere. Its worst
  // was placed at 0 Hz (outside the box): a cable of g/0 = inf m, so --json failed as non-finite.
  PredictRequest req{Mode(pendulum_wn(6.0)), ShaperType::zvd, StepCommand{0.5}, {}};
  req.drive.deadzone = 0.65;
  req.ranges.lengths = std::pair{4.0, 8.0};
  req.ranges.deadzones = std::pair{0.6, 0.7};
  const Report r = predict_report(req);
  EXPECT_NO_THROW(render(r, true));
  const nlohmann::json& box = r.json.at("over_box");
  EXPECT_EQ(box.at("worst_residual").get<double>(), 0.0);
  const double L = box.at("worst_at").at("length").get<double>();
  EXPECT_GE(L, 4.0 - 1e-12);
  EXPECT_LE(L, 8.0 + 1e-12);
  EXPECT_EQ(r.text.find(" at 0 Hz"), std::string::npos) << r.text;
  // An asymmetric dead-zone's negative side is in the box's text as in its JSON.
  PredictRequest neg{Mode(2 * pi * 0.2), ShaperType::zvd, StepCommand{0.5}, {}};
  neg.ranges.deadzones_negative = std::pair{0.01, 0.05};
  const Report n = predict_report(neg);
  EXPECT_NE(n.text.find("dead-zone 0 to 0 (negative side 0.01 to 0.05)): worst |R|/H 0 "), std::string::npos) << n.text;
  EXPECT_NE(n.text.find(" at 0.2 Hz, zeta 0, d 0 (negative side 0.01);"), std::string::npos) << n.text;
}

TEST(Commands, DesignSaysWhenTheDeadZoneSwallowsTheCommandOverTheBox) {
  // 0.2-0.3 Hz, a dead-zone of 2 to 3 under a step of 1: every family's worst is 0 because the plant
  // never moves; the design says so (JSON notes, a note line). Below the step (1.5 to 3 of a step
  // of 2) it moves and says nothing; with --compensate the inverse can clear it (no note either).
  DesignRequest req;
  req.box.ranges.freqs = std::pair{0.2, 0.3};
  req.box.ranges.deadzones = std::pair{2.0, 3.0};
  req.box.step = 1.0;
  req.options.families = {ShaperType::zv, ShaperType::ei};
  const Report r = design_report(req);
  EXPECT_EQ(r.json.at("worst_residual").get<double>(), 0.0);
  ASSERT_EQ(r.json.at("notes").size(), 1u) << r.json.dump();
  const std::string note = r.json.at("notes").at(0).get<std::string>();
  EXPECT_EQ(
      note.rfind("the drive passes nothing: the dead-zone (d >= 2) is at least as wide as the command (H = 1)", 0), 0u)
      << note;
  EXPECT_NE(r.text.find("\nnote: " + note + "\n"), std::string::npos) << r.text;
  req.box.ranges.deadzones = std::pair{1.5, 3.0};
  req.box.step = 2.0;
  const Report moves = design_report(req);
  EXPECT_GT(moves.json.at("worst_residual").get<double>(), 0.0);
  EXPECT_EQ(moves.json.at("notes"), nlohmann::json::array());
  EXPECT_EQ(moves.text.find("note:"), std::string::npos) << moves.text;
}

TEST(Commands, PredictSaysWhenTheDriveAbsorbsTheWholeStep) {
  // A dead-zone of 2 under a step of 1 passes nothing: |R| = 0 because the plant never moves, which
  // the report says (JSON notes, a note line); an inverse that clears it, or a narrower dead-zone,
  // passes the move and says nothing.
  PredictRequest req{Mode(2 * pi * 0.5), ShaperType::zv, StepCommand{1.0}, {}};
  req.drive.deadzone = 2.0;
  const Report r = predict_report(req);
  EXPECT_EQ(r.json.at("r_value").get<double>(), 0.0);
  ASSERT_EQ(r.json.at("notes").size(), 1u);
  const std::string note = r.json.at("notes").at(0).get<std::string>();
  EXPECT_EQ(note.rfind("the drive passes nothing: the dead-zone (d = 2) is at least as wide as the shaped command, so "
                       "the plant never moves",
                       0),
            0u)
      << note;
  EXPECT_NE(r.text.find("\nnote: " + note + "\n"), std::string::npos) << r.text;
  req.drive.inverse = 0.5;  // 1 + 0.5 < 2: still nothing
  const Report small = predict_report(req);
  ASSERT_EQ(small.json.at("notes").size(), 1u);
  EXPECT_NE(small.json.at("notes").at(0).get<std::string>().find(" with the inverse d_m = 0.5,"), std::string::npos);
  req.drive.inverse = 1.5;  // 1 + 1.5 > 2: the drive moves
  const Report cleared = predict_report(req);
  EXPECT_GT(cleared.json.at("r_value").get<double>(), 0.0);
  EXPECT_EQ(cleared.json.at("notes"), nlohmann::json::array());
  EXPECT_EQ(cleared.text.find("note:"), std::string::npos) << cleared.text;
  req.drive.inverse.reset();
  req.drive.deadzone = 0.999;  // just inside the step: a sliver passes
  EXPECT_EQ(predict_report(req).json.at("notes"), nlohmann::json::array());
}

TEST(Commands, AShaperOfAnotherOrderIsLabelledByItsOrder) {
  ShaperSpec spec(ShaperType::zvd);
  spec.design.order = 3;
  const Report r = shaper_report({{Mode(1.0)}, spec, std::nullopt, GridPlacement::split});
  EXPECT_EQ(r.text.rfind("zvd order 3 shaper", 0), 0u) << r.text;
  EXPECT_EQ(r.json.at("order").get<unsigned>(), 3u);
  EXPECT_EQ(r.json.at("impulses").size(), 5u);  // ZV-D^n: n + 2 impulses
  const Report plain = shaper_report({{Mode(1.0)}, ShaperSpec(ShaperType::zvd), std::nullopt, GridPlacement::split});
  EXPECT_EQ(plain.text.rfind("zvd shaper", 0), 0u) << plain.text;
  EXPECT_EQ(plain.json.at("order").get<unsigned>(), 1u);
  EXPECT_TRUE(shaper_report({{Mode(1.0)}, ShaperSpec(ShaperType::ei), std::nullopt, GridPlacement::split})
                  .json.at("order")
                  .is_null());
}

TEST(Commands, AdviseOverTheRopeRangeThroughTheRateLimit) {
  // Sec. 4.1 at one mode is unchanged (the exact minimax); with the rope's range and the rate limit
  // the d_m minimizes the worst over the box, and it does better than none.
  AdviseRequest one{Mode(pendulum_wn(6.0)), ShaperType::zvd, 0.5, 0.05, 0.1};
  const Report exact = advise_report(one);
  EXPECT_FALSE(exact.json.contains("over_box"));
  AdviseRequest r = one;
  r.ranges.lengths = std::pair{4.0, 8.0};
  r.drive.rate_limit = 0.4;
  const Report a = advise_report(r);
  ASSERT_TRUE(a.json.at("mitigate").get<bool>()) << a.text;
  const double with = a.json.at("over_box_mitigated").at("worst_residual").get<double>();
  EXPECT_LT(with, a.json.at("over_box").at("worst_residual").get<double>());
  EXPECT_EQ(a.json.at("worst_mitigated").get<double>(), with);  // |R|/H, as over the box
  EXPECT_NEAR(a.json.at("worst_mitigated_r_value").get<double>(), 0.5 * with, 1e-15);
  // No width of a 0.005 grid does better than the advised one by more than the search's 1e-4.
  UncertainBox b;
  b.wn = {pendulum_wn(8.0), pendulum_wn(4.0)};
  b.deadzone = {0.05, 0.1};
  b.drive.rate_limit = 0.4;
  b.command = PiecewiseLinear::step(0.5);
  const Shaper zvd = designed_shaper(ShaperType::zvd, Mode(pendulum_wn(6.0)));
  for (int i = 0; i <= 30; ++i) EXPECT_GE(worst_over_box(zvd, 0.005 * i, b).value, with - 1e-4) << i;
}

TEST(Commands, AdviseSaysTheDesignFrequencyAndThePlantsLabelled) {
  // A ZV designed at 0.3 Hz on a plant at 0.2 Hz: the advice is the 0.3 Hz design's, and the text
  // says so (it said "zv shaper for wn = 1.25664 rad/s (0.2 Hz)", the plant's), with and without a box.
  AdviseRequest r{Mode(2 * pi * 0.2), ShaperType::zv, 1.0, 0.1, 0.3};
  r.spec.modes = {Mode(2 * pi * 0.3)};
  const Report a = advise_report(r);
  const std::string head =
      "zv shaper designed for wn = 1.88496 rad/s (0.3 Hz), zeta = 0; plant wn = 1.25664 rad/s (0.2 Hz), zeta = 0; "
      "step H = 1;";
  EXPECT_EQ(a.text.rfind(head, 0), 0u) << a.text;
  // The 0.3 Hz design's worst at the 0.2 Hz plant (an independent evaluation at its width).
  const Shaper zv = designed_shaper(ShaperType::zv, Mode(2 * pi * 0.3));
  const double d = a.json.at("worst_unmitigated_d").get<double>();
  EXPECT_NEAR(a.json.at("worst_unmitigated").get<double>(),
              step_deadzone_vibration(zv, Mode(2 * pi * 0.2), 1.0, 0.0, d), 1e-12);
  AdviseRequest box = r;
  box.drive.rate_limit = 2.0;
  const Report b = advise_report(box);
  EXPECT_EQ(b.text.rfind(head + " rate limit 2", 0), 0u) << b.text;
  // Without --design-freq the shaper is the plant's, said once.
  EXPECT_EQ(advise_report({Mode(2 * pi * 0.2), ShaperType::zv, 1.0, 0.1, 0.3})
                .text.rfind("zv shaper for wn = 1.25664 rad/s (0.2 Hz), zeta = 0; step H = 1;", 0),
            0u);
}

TEST(ShaperCommand, SnaZvdsNegativeIsDesignSnaZvdsN) {
  // --negative N as the options fill it (ShaperChoice::negative), through shaper_spec and the
  // report's JSON (what --json prints; the binary's own run: Cli.SnaZvdTakesNegative...): the
  // impulses are design_sna_zvd(mode, N)'s doubles
  for (double N : {0.75, 1.5, 2.0}) {
    ShaperChoice choice;
    choice.type = ShaperType::sna_zvd;
    choice.negative = N;
    const Mode m(3.0, 0.1);
    const nlohmann::json j = nlohmann::json::parse(
        render(shaper_report({{m}, shaper_spec(choice, m), std::nullopt, GridPlacement::split}), true));
    const Shaper want = *design_sna_zvd(m, N);
    ASSERT_EQ(j.at("impulses").size(), want.impulses().size());
    for (std::size_t i = 0; i < want.impulses().size(); ++i) {
      EXPECT_EQ(j["impulses"][i].at("t").get<double>(), want.impulses()[i].t);
      EXPECT_EQ(j["impulses"][i].at("a").get<double>(), want.impulses()[i].a);
    }
  }
}
}  // namespace
}  // namespace posicast::cli
