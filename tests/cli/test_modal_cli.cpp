// End-to-end tests of plants of several modes (POSICAST_EXE): predict, simulate and move with a
// double pendulum (--rigging, --mass-ratio below --length), modes with weights (--modes) and the
// modes identify writes (--modes-from); the numbers against (P4), (M3) and the ZV's closed form
// computed here, the JSON keys, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "cli_support.hpp"

namespace {

using namespace cli_test;

// Hook 1 kg on 5 m, payload 4 kg 1.5 m below: (P4) with the masses, and the payload's weights
// from the modal participation (the eigenvectors of diag(m)^-1 K), written out again here.
struct Pendulum {
  double g = 9.80665, l1 = 5.0, l2 = 1.5, m1 = 1.0, m2 = 4.0;
  std::array<double, 2> wn() const {
    const double M = m1 + m2, b = M * g * (l1 + l2), c = m1 * l1 * l2;
    const double d = std::sqrt(b * b - 4.0 * c * M * g * g);
    return {std::sqrt((b - d) / (2.0 * c)), std::sqrt((b + d) / (2.0 * c))};
  }
  std::array<double, 2> payload_weights() const {
    const double M = m1 + m2, k11 = g * (M / l1 + m2 / l2), k12 = -g * m2 / l2;
    std::array<double, 2> c{};
    for (std::size_t i = 0; i < 2; ++i) {
      const double lambda = wn()[i] * wn()[i];
      double v1 = -k12 / m1, v2 = k11 / m1 - lambda;
      const double n = std::sqrt(m1 * v1 * v1 + m2 * v2 * v2);
      v1 /= n, v2 /= n;
      c[i] = v2 * (m1 * v1 + m2 * v2);
    }
    return c;
  }
};

const std::vector<std::string> kRigging{"--length", "5", "--rigging", "1.5", "--mass-ratio", "4"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

double at(const json& j, std::size_t i, const char* key) { return j.at("plant_modes").at(i).at(key).get<double>(); }

TEST_F(Cli, PredictADoublePendulumGivesEachModesResidualAndAZvForOneLeavesTheOther) {
  const Pendulum p;
  const auto wn = p.wn();
  const auto c = p.payload_weights();
  const double H = 0.5;
  const json j = run_json(with({"predict", "--step", "0.5", "--json"}, kRigging));
  ASSERT_EQ(j.at("plant_modes").size(), 2u);
  for (const char* key : {"freq", "wn", "zeta", "weight", "r_value", "r_over_H", "sway"})
    EXPECT_TRUE(j.at("plant_modes").at(1).contains(key)) << key;
  EXPECT_EQ(j.at("plant_modes_from"), json({{"rigging", 1.5}, {"mass_ratio", 4.0}, {"length", 5.0}}));
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(at(j, i, "wn"), wn[i], 1e-12 * wn[1]) << i;
    EXPECT_NEAR(at(j, i, "weight"), c[i], 1e-12) << i;
    EXPECT_NEAR(at(j, i, "sway"), std::abs(c[i]) * at(j, i, "r_value") / wn[i], 1e-15) << i;
  }
  // The default ZV is the low mode's (the plant's mode): it nulls mode 1, leaves mode 2
  // H |cos(pi w2 / (2 w1))| of |R|.
  EXPECT_NEAR(j.at("mode").at("wn").get<double>(), wn[0], 1e-12);
  EXPECT_LT(at(j, 0, "r_value"), 1e-14);
  EXPECT_NEAR(at(j, 1, "r_over_H"), std::abs(std::cos(pi * wn[1] / (2.0 * wn[0]))), 1e-13);
  EXPECT_NEAR(j.at("total_sway").get<double>(), at(j, 0, "sway") + at(j, 1, "sway"), 1e-16);
  EXPECT_GT(j.at("total_sway").get<double>(), 1e-4);
  // Unshaped: each mode |c_i| H / w_i.
  const json none = run_json(with({"predict", "--step", "0.5", "--shaper", "none", "--json"}, kRigging));
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(at(none, i, "sway"), std::abs(c[i]) * H / wn[i], 1e-14) << i;
  // A shaper for both modes (one ZV each, convolved) leaves neither.
  const json both = run_json(
      with({"predict", "--step", "0.5", "--design-wn", num(wn[0]), "--design-wn", num(wn[1]), "--json"}, kRigging));
  EXPECT_LT(both.at("total_sway").get<double>(), 1e-14);
  // The same modes given as F:W give the same numbers.
  const std::string modes = num(wn[0] / (2 * pi)) + ":" + num(c[0]) + "," + num(wn[1] / (2 * pi)) + ":" + num(c[1]);
  const json given = run_json({"predict", "--step", "0.5", "--modes", modes, "--json"});
  EXPECT_EQ(given.at("plant_modes_from"), "modes");
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(at(given, i, "sway"), at(j, i, "sway"), 1e-15) << i;
  const Result text = run(with({"predict", "--step", "0.5"}, kRigging));
  EXPECT_NE(text.out.find("plant of 2 modes"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("  total "), std::string::npos) << text.out;
  // The headline sway is the lowest mode's at weight 1, and says so (a reader took it for the plant's).
  EXPECT_NE(text.out.find("the lowest mode alone at weight 1"), std::string::npos) << text.out;
  EXPECT_EQ(run({"predict", "--step", "0.5", "--length", "6"}).out.find("the lowest mode alone"), std::string::npos);
}

TEST_F(Cli, SimulateAndMoveReportTheModesToo) {
  // Simulate: an unshaped step held from t = 0 is exact on the grid, so each mode's sampled sway
  // equals predict's (undamped: it does not decay over the tail) to rounding; column plant_modes.
  const std::string in = sampled_step("step.csv", 0.01, 100);
  const std::string out = path("out.csv");
  const json sim = run_json(with({"simulate", "--in", in, "--out", out, "--shaper", "none", "--json"}, kRigging));
  const json pre = run_json(with({"predict", "--step", "1", "--shaper", "none", "--json"}, kRigging));
  ASSERT_EQ(sim.at("plant_modes").size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(at(sim, i, "sway"), at(pre, i, "sway"), 1e-12) << i;
  // Damped, after a tail: the plant's sway (the low mode alone) is that mode's modal sway over its
  // weight, |R| / w_d of the sampled state (was: the velocity's amplitude / w_d, w_n / w_d too large).
  const json damped = run_json(with(
      {"simulate", "--in", in, "--out", path("d.csv"), "--shaper", "none", "--zeta", "0.2", "--tail", "3", "--json"},
      kRigging));
  EXPECT_NEAR(damped.at("sway").get<double>(), at(damped, 0, "sway") / std::abs(at(damped, 0, "weight")), 1e-15);
  std::ifstream csv(out);
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,command,shaped,plant,modal_plant");
  // Move: the whole move's residual per mode, |R|/H relative to the speed.
  const json mv = run_json(with({"move", "--distance", "2", "--speed", "0.4", "--json"}, kRigging));
  ASSERT_EQ(mv.at("plant_modes").size(), 2u);
  EXPECT_LT(at(mv, 0, "r_value"), 1e-14);  // the ZV of the low mode
  EXPECT_NEAR(at(mv, 1, "r_over_H"), at(mv, 1, "r_value") / 0.4, 1e-15);
  EXPECT_TRUE(mv.contains("total_sway"));
}

TEST_F(Cli, PlantModeOptionsRefuseWhatTheyCannotUse) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"predict", "--step", "1", "--length", "5", "--mass-ratio", "4"}, "--mass-ratio"},
      {{"predict", "--step", "1", "--length", "5", "--rigging", "1.5"}, "--rigging"},
      {{"predict", "--step", "1", "--length", "5", "--rigging", "0", "--mass-ratio", "4"}, "--rigging"},
      {{"predict", "--step", "1", "--length", "5", "--rigging", "-1", "--mass-ratio", "4"}, "--rigging"},
      {{"predict", "--step", "1", "--length", "5", "--rigging", "1.5", "--mass-ratio", "0"}, "--mass-ratio"},
      {{"predict", "--step", "1", "--length", "5", "--rigging", "1.5", "--mass-ratio", "-4"}, "--mass-ratio"},
      {{"predict", "--step", "1", "--freq", "0.2", "--rigging", "1.5", "--mass-ratio", "4"},
       "--rigging needs the length of the hoist cable"},
      {{"predict", "--step", "1", "--modes", "0:1"}, "--modes"},
      {{"predict", "--step", "1", "--modes", "0.2:0"}, "--modes"},
      {{"predict", "--step", "1", "--modes", "0.2"}, "--modes"},
      {{"predict", "--step", "1", "--modes", "0.2:1", "--freq", "0.2"}, "--freq"},
      {{"predict", "--step", "1", "--modes-from", "no-such-file.json"}, "--modes-from no-such-file.json"},
      {{"move", "--distance", "1", "--speed", "0.3", "--length", "5", "--mass-ratio", "4"}, "--mass-ratio"},
      {{"simulate", "--in", "x.csv", "--out", "y.csv", "--length", "5", "--mass-ratio", "4"}, "--mass-ratio"},
      {{"crane", "--experiment", "log", "--out", "x.csv", "--mass-ratio", "4"}, "--mass-ratio"},
      // g only turns a length into a frequency: refused where none is given, not ignored
      {{"predict", "--step", "1", "--modes", "0.2:1", "--gravity", "3"},
       "--gravity 3 is used only with --length or --length-range: --modes gives the modes as frequencies"},
      {{"move", "--distance", "1", "--speed", "0.3", "--freq", "0.2", "--gravity", "3"},
       "--gravity 3 is used only with --length or --length-range"},
      {{"simulate", "--in", "x.csv", "--out", "y.csv", "--freq", "0.2", "--gravity", "3"},
       "--gravity 3 is used only with --length or --length-column"},
      {{"sensitivity", "--freq", "0.2", "--gravity", "3"}, "--gravity 3 is used only with --length"},
  };
  for (const auto& [args, needle] : cases) expect_usage_error(args, needle);
  // where a length is given, g moves the mode: 4 m at g = 9 is 0.2387 Hz
  const Result g9 = run({"predict", "--step", "1", "--length", "4", "--gravity", "9", "--json"});
  ASSERT_EQ(g9.code, 0) << g9.err;
  EXPECT_NEAR(json::parse(g9.out)["mode"]["freq_hz"].get<double>(), 1.5 / (2 * std::numbers::pi), 1e-12);
  EXPECT_EQ(run({"predict", "--step", "1", "--modes", "0.2:1", "--length-range", "4:8", "--gravity", "9"}).code, 0);
  const std::string bad = file("bad.json", "{\"modes\": [{\"zeta\": 0.1}]}");
  expect_usage_error({"predict", "--step", "1", "--modes-from", bad}, "has no \"freq\"");
  const std::string text = file("text.json", "freq 0.2");
  expect_usage_error({"predict", "--step", "1", "--modes-from", text},
                     "text.json: not identify's fields as JSON (at byte 2)");
}

TEST_F(Cli, AScheduleColumnRefusesAPlantOfSeveralModesNamingThatOptionFirst) {
  // --length-column's tracking shaper follows one mode: the option of several modes is named first
  // (--rigging's own check, which asked for --length, came first before).
  const std::string in = file("l.csv", "t,u,L\n0,0,5\n1,1,5\n2,1,5\n");
  const std::vector<std::string> sim{"simulate", "--in", in, "--out", path("o.csv")};
  const std::string modes = file("m.json", R"({"modes": [{"freq": 0.2, "weight": 1}]})");
  for (const auto& [given, name] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--rigging", "1.5", "--mass-ratio", "4"}, "--rigging"},
           {{"--modes", "0.2:1,0.5:-0.1"}, "--modes"},
           {{"--modes-from", modes}, "--modes-from"}})
    for (const char* column : {"--length-column", "--freq-column"})
      expect_usage_error(with(with(sim, {column, "L"}), given),
                         "error: " + name + ": a plant of several modes, not with " + column +
                             " (its tracking shaper follows one mode): give one of them\n");
}

TEST_F(Cli, IdentifiedModesPassStraightIntoPredict) {
  // The virtual crane's double pendulum logs a working session; identify fits its two modes from
  // the trolley's velocity; predict takes that JSON as the plant. Its modes are (P4)'s and its
  // weights (-gain) the payload's (M3), each within 5 sigma of the fit.
  const Pendulum p;
  const std::string log = path("log.csv");
  const json crane = run_json({"crane", "--experiment", "log", "--rigging", "1.5", "--mass-ratio", "4", "--max-speed",
                               "0.1", "--noise", "0.0002", "--zeta", "0.01", "--out", log, "--json"});
  const json& rigging = crane.at("crane").at("rigging");
  EXPECT_EQ(rigging.at("mass_ratio"), 4.0);
  for (std::size_t i = 0; i < 2; ++i) {  // the crane states the modes it simulates
    EXPECT_NEAR(rigging.at("modes").at(i).at("freq").get<double>(), p.wn()[i] / (2 * pi), 1e-12) << i;
    EXPECT_NEAR(rigging.at("modes").at(i).at("weight").get<double>(), p.payload_weights()[i], 1e-12) << i;
  }
  const Result fit =
      run({"identify", "--in", log, "--column", "sway", "--input-column", "velocity", "--modes", "2", "--json"});
  ASSERT_EQ(fit.code, 0) << fit.err;
  const json modes = json::parse(fit.out);
  const std::string file_path = file("modes.json", fit.out);
  const json j = run_json({"predict", "--step", "0.5", "--modes-from", file_path, "--json"});
  ASSERT_EQ(j.at("plant_modes").size(), 2u);
  EXPECT_EQ(j.at("plant_modes_from").at("method"), "forced");
  EXPECT_EQ(j.at("plant_modes_warnings"), json::array());  // a forced fit's gains are its weights
  const auto wn = p.wn();
  const auto c = p.payload_weights();
  for (std::size_t i = 0; i < 2; ++i) {
    const json& m = modes.at("modes").at(i);
    EXPECT_NEAR(at(j, i, "freq"), m.at("freq").get<double>(), 1e-15);
    EXPECT_NEAR(at(j, i, "weight"), -m.at("gain").get<double>(), 1e-15);
    EXPECT_NEAR(at(j, i, "freq"), wn[i] / (2 * pi), 5.0 * m.at("freq_sigma").get<double>()) << i;
    EXPECT_NEAR(at(j, i, "weight"), c[i], 5.0 * m.at("gain_sigma").get<double>()) << i;
  }
  // simulate takes the same file.
  const std::string in = sampled_step("step.csv", 0.01, 100);
  const json sim = run_json({"simulate", "--in", in, "--out", path("o.csv"), "--modes-from", file_path, "--json"});
  EXPECT_EQ(sim.at("plant_modes").size(), 2u);
}

TEST_F(Cli, AFreeDecaysModesAreTakenAtWeightOneWithAWarning) {
  // A free decay's fit has no gains (its log has no input): predict takes each mode at weight 1
  // and says that the weights are unknown, in the text and the JSON; a mode with a weight is not
  // counted.
  const std::string free = file("free.json", R"({"method": "free decay", "modes": [{"freq": 0.2, "zeta": 0.01},
                                                 {"freq": 0.55, "zeta": 0.01}]})");
  const json j = run_json({"predict", "--step", "0.5", "--modes-from", free, "--json"});
  ASSERT_EQ(j.at("plant_modes").size(), 2u);
  EXPECT_EQ(at(j, 0, "weight"), 1.0);
  EXPECT_EQ(at(j, 1, "weight"), 1.0);
  ASSERT_EQ(j.at("plant_modes_warnings").size(), 1u);
  const std::string warning = j.at("plant_modes_warnings").at(0).get<std::string>();
  EXPECT_EQ(warning.rfind("the modes of " + free + " (free decay) have no weight or gain: taken at weight 1", 0), 0u)
      << warning;
  const Result text = run({"predict", "--step", "0.5", "--modes-from", free});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("  warning: " + warning + "\n"), std::string::npos) << text.out;
  const std::string half = file("half.json", R"({"modes": [{"freq": 0.2, "weight": 1.2}, {"freq": 0.55}]})");
  const json h = run_json({"simulate", "--in", sampled_step("step.csv", 0.01, 100), "--out", path("o.csv"),
                           "--modes-from", half, "--json"});
  ASSERT_EQ(h.at("plant_modes_warnings").size(), 1u);
  EXPECT_EQ(h.at("plant_modes_warnings").at(0).get<std::string>().rfind("1 of the modes of " + half + " has no", 0), 0u)
      << h.at("plant_modes_warnings");
  const std::string one = file("one.json", R"({"method": "free decay", "modes": [{"freq": 0.2}]})");
  const json o = run_json({"predict", "--step", "0.5", "--modes-from", one, "--json"});
  EXPECT_EQ(
      o.at("plant_modes_warnings").at(0).get<std::string>().rfind("the mode of " + one + " (free decay) has no", 0), 0u)
      << o.at("plant_modes_warnings");
  const json given = run_json({"predict", "--step", "0.5", "--modes", "0.2:1,0.55:1", "--json"});
  EXPECT_EQ(given.at("plant_modes_warnings"), json::array());
}

}  // namespace
