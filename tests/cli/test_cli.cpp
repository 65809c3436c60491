// End-to-end tests of the `posicast` binary (POSICAST_EXE): every expected number is computed
// here from the paper's formulas, independently of the library.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "posicast/rt/drive_blocks.hpp"

namespace {

using namespace cli_test;

struct Zv {
  double a1, a2, t2;
};
Zv zv(double wn, double zeta) {  // eqs. (1)-(4)
  const double e = std::exp(pi * zeta / std::sqrt(1.0 - zeta * zeta));
  const double a1 = e / (1.0 + e);
  return {a1, 1.0 - a1, pi / (wn * std::sqrt(1.0 - zeta * zeta))};
}

void expect_rel(double actual, double expected, double rel, const std::string& what) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << what;
}

struct Table {
  std::string header;
  std::vector<std::vector<double>> rows;
};
Table read_table(const fs::path& p) {
  std::ifstream f(p);
  Table t;
  std::getline(f, t.header);
  for (std::string line; std::getline(f, line);) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    t.rows.push_back(row);
  }
  return t;
}

TEST_F(Cli, ShaperZvMatchesFormulas) {
  struct Case {
    std::string flag;
    double value, zeta, wn;
  };
  for (const Case& c : {Case{"--wn", 3.0, 0.0, 3.0}, Case{"--wn", 3.0, 0.1, 3.0}, Case{"--wn", 0.7, 0.6, 0.7},
                        Case{"--freq", 2.0, 0.05, 4.0 * pi}}) {
    const std::vector<std::string> args{"shaper",     "--type", "zv",        c.flag,
                                        num(c.value), "--zeta", num(c.zeta), "--json"};
    SCOPED_TRACE(describe(args));
    const json j = run_json(args);
    const Zv e = zv(c.wn, c.zeta);
    EXPECT_EQ(j.at("type"), "zv");
    ASSERT_EQ(j.at("impulses").size(), 2u);
    EXPECT_EQ(j["impulses"][0].at("t").get<double>(), 0.0);
    expect_rel(j["impulses"][0].at("a"), e.a1, 1e-12, "A1");
    expect_rel(j["impulses"][1].at("a"), e.a2, 1e-12, "A2");
    expect_rel(j["impulses"][1].at("t"), e.t2, 1e-12, "t2");
    expect_rel(j.at("duration"), e.t2, 1e-12, "duration");
    EXPECT_LE(std::abs(j.at("residual").get<double>()), 1e-12);
    expect_rel(j.at("mode").at("wn"), c.wn, 1e-12, "mode.wn");
    EXPECT_EQ(j["mode"].at("zeta").get<double>(), c.zeta);
  }
}

TEST_F(Cli, EveryDriveBlockOfTheTableIsAnOptionThatChecksItsRangeAndReachesTheJson) {
  // Stamped from rt's drive_blocks: each form of each option, given valid numbers, lands in the
  // move's JSON under its Drive fields; an out-of-range number exits 2 naming the option (and the
  // part of A:B that is wrong) and the range.
  for (const posicast::DriveBlock& b : posicast::drive_blocks) {
    const double good[] = {0.3, 0.7};
    std::string value;
    for (std::size_t i = 0; i < b.arity; ++i) value.append(i ? ":" : "").append(num(good[i]));  // (see run())
    const json j = run_json({"predict", "--wn", "1", "--step", "1", std::string(b.option), value, "--json"});
    for (std::size_t i = 0; i < b.arity; ++i)
      EXPECT_EQ(j.at(std::string(b.parameters[i].field)).get<double>(), good[i]) << b.name;
    for (std::size_t bad = 0; bad < b.arity; ++bad) {
      std::string text;
      for (std::size_t i = 0; i < b.arity; ++i) text.append(i ? ":" : "").append(i == bad ? "-1" : num(good[i]));
      const std::string part = b.arity > 1 ? std::string(b.parameters[bad].metavar) + " " : "";
      expect_usage_error(
          {"predict", "--wn", "1", "--step", "1", std::string(b.option), text},
          std::string(b.option) + ": " + part + "must be " + std::string(b.parameters[bad].expected) + ", got -1");
    }
  }
}

TEST_F(Cli, PredictZvStepThroughDeadzoneIsEq12) {
  // zeta = 0, H = 1, d = 0.25: |R| = d = 0.25, t_f = t2 = pi/wn.
  json j = run_json({"predict", "--wn", "2", "--step", "1", "--deadzone", "0.25", "--json"});
  EXPECT_NEAR(j.at("r_value"), 0.25, 1e-12);
  EXPECT_NEAR(j.at("closed_form"), 0.25, 1e-12);
  EXPECT_NEAR(j.at("simulated"), 0.25, 1e-9);
  EXPECT_EQ(j.at("closed_form_equation"), "12");
  EXPECT_NEAR(j.at("tf"), pi / 2.0, 1e-12);
  EXPECT_TRUE(j.at("K").is_null());
  // zeta = 0.1: d e^{-pi zeta/sqrt(1-zeta^2)} = 0.25 e^{-0.1 pi/sqrt(0.99)} = 0.18231190357191...
  const double damped = 0.25 * std::exp(-pi * 0.1 / std::sqrt(1.0 - 0.01));
  j = run_json({"predict", "--wn", "1", "--zeta", "0.1", "--step", "1", "--deadzone", "0.25", "--json"});
  EXPECT_NEAR(j.at("r_value"), damped, 1e-9);
  EXPECT_NEAR(j.at("closed_form"), damped, 1e-9);
  EXPECT_NEAR(j.at("simulated"), damped, 1e-9);
  EXPECT_NEAR(j.at("tf"), zv(1.0, 0.1).t2, 1e-12);
  // d = 0.7 >= A1 H = 0.5: |R| = H - d = 0.3.
  j = run_json({"predict", "--wn", "1", "--step", "1", "--deadzone", "0.7", "--json"});
  EXPECT_NEAR(j.at("r_value"), 0.3, 1e-9);
  EXPECT_NEAR(j.at("closed_form"), 0.3, 1e-9);
  EXPECT_NEAR(j.at("simulated"), 0.3, 1e-9);
  // d = 0: the ZV shaper cancels the vibration.
  j = run_json({"predict", "--wn", "1", "--zeta", "0.2", "--step", "1", "--deadzone", "0", "--json"});
  EXPECT_LE(j.at("r_value").get<double>(), 1e-12);
  EXPECT_LE(std::abs(j.at("simulated").get<double>()), 1e-9);
  EXPECT_NEAR(j.at("closed_form"), 0.0, 1e-12);
}

TEST_F(Cli, DesignFreqDesignsAtThePlantsDampingUnlessDesignZetaIsGiven) {
  // A ZV designed at the plant's own mode (0.5 Hz, zeta 0.05) leaves nothing of a linear step; the
  // undamped ZV (0.5, 0.5 at 0 and 1 s) leaves e^{-s} |0.5 + 0.5 e^{(s + i wd) 1 s}| = 0.0727047
  // (s = zeta wn, wd = wn sqrt(1 - zeta^2): the vibration of eq. 7 summed by hand).
  const json at_plant =
      run_json({"predict", "--freq", "0.5", "--zeta", "0.05", "--step", "1", "--design-freq", "0.5", "--json"});
  EXPECT_LT(at_plant.at("r_over_H").get<double>(), 1e-12);
  const json at_zero = run_json({"predict", "--freq", "0.5", "--zeta", "0.05", "--step", "1", "--design-freq", "0.5",
                                 "--design-zeta", "0", "--json"});
  EXPECT_NEAR(at_zero.at("r_over_H").get<double>(), 0.0727046917, 1e-9);
}

TEST_F(Cli, PredictUnshapedStepIsEq14) {
  const json j = run_json({"predict", "--wn", "1", "--shaper", "none", "--step", "1", "--deadzone", "0.25", "--json"});
  EXPECT_NEAR(j.at("r_value"), 0.75, 1e-12);
  EXPECT_NEAR(j.at("closed_form"), 0.75, 1e-12);
  EXPECT_NEAR(j.at("simulated"), 0.75, 1e-9);
  EXPECT_EQ(j.at("closed_form_equation"), "14");
  EXPECT_NEAR(j.at("tf"), 0.0, 1e-15);
}

TEST_F(Cli, PredictRateLimitedZvIsEq20) {
  const double K = 8.0, H = 1.0, d = 0.25;
  const std::complex<double> j1(0.0, 1.0);
  const std::complex<double> c = K * H / (2.0 * pi * j1);
  const double ta = 2.0 * pi / K * (0.5 - d / H), tb = pi / K * (1.0 + K);
  const double eq20 = std::abs(c * (std::exp(j1 * ta) + std::exp(j1 * tb)));  // 0.2495985982589...
  const double unit = std::abs(c * (1.0 - std::exp(2.0 * pi * j1 / K)));      // eq. (18)
  const json j =
      run_json({"predict", "--wn", "1", "--zeta", "0", "--step", "1", "--deadzone", "0.25", "--K", "8", "--json"});
  EXPECT_EQ(j.at("closed_form_equation"), "20");
  EXPECT_NEAR(j.at("K"), 8.0, 1e-12);
  EXPECT_NEAR(j.at("rate_limit"), H * K / (2.0 * pi), 1e-12);  // rate = H K / T, T = 2 pi
  EXPECT_NEAR(j.at("r_value"), eq20, 1e-9);
  EXPECT_NEAR(j.at("closed_form"), eq20, 1e-9);
  EXPECT_NEAR(j.at("simulated"), eq20, 1e-9);
  EXPECT_NEAR(j.at("ratio"), eq20 / unit, 1e-9);
  EXPECT_NEAR(j.at("closed_form_ratio"), eq20 / unit, 1e-9);
}

TEST_F(Cli, PredictInverseDeadzoneIsEq26) {
  const double zeta = 0.05, d = 0.3, E = 0.2;  // d_m = d (1 + E) = 0.36
  const double expected = d * E * std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta));
  const json j = run_json(
      {"predict", "--wn", "1", "--zeta", "0.05", "--step", "1", "--deadzone", "0.3", "--inverse", "0.36", "--json"});
  EXPECT_EQ(j.at("closed_form_equation"), "26");
  EXPECT_NEAR(j.at("closed_form"), expected, 1e-9);
  EXPECT_NEAR(j.at("r_value"), expected, 1e-9);
  EXPECT_NEAR(j.at("simulated"), expected, 1e-9);
}

TEST_F(Cli, PredictCommandFileMatchesStepAndShapedStaircaseCancels) {
  const std::string step = file("step.csv", "t,u\n0,1\n");
  const json a = run_json({"predict", "--wn", "1", "--zeta", "0.1", "--deadzone", "0.25", "--command", step, "--json"});
  const json b = run_json({"predict", "--wn", "1", "--zeta", "0.1", "--deadzone", "0.25", "--step", "1", "--json"});
  for (const char* key : {"r_value", "r_phase", "simulated", "tf", "H", "closed_form"})
    EXPECT_NEAR(a.at(key).get<double>(), b.at(key).get<double>(), 1e-12) << key;
  EXPECT_EQ(a.at("closed_form_equation"), "12");  // a file holding one step is a step
  EXPECT_NEAR(a.at("r_value"), 0.25 * std::exp(-pi * 0.1 / std::sqrt(0.99)), 1e-9);

  const Zv e = zv(2.0, 0.1);  // the ZV-shaped unit step, written by hand, needs no further shaping
  const std::string stair = file("stair.csv", "t,u\n0," + num(e.a1) + "\n" + num(e.t2) + ",1\n");
  const json s = run_json({"predict", "--wn", "2", "--zeta", "0.1", "--shaper", "none", "--command", stair, "--json"});
  EXPECT_LT(s.at("r_value").get<double>(), 1e-9);
  EXPECT_LT(std::abs(s.at("simulated").get<double>()), 1e-9);
  EXPECT_NEAR(s.at("tf"), e.t2, 1e-12);
}

TEST_F(Cli, PredictInterpLinearVsHold) {
  const std::string ramp = file("ramp.csv", "t,u\n0,0\n1,1\n");
  const std::vector<std::string> base{"predict", "--wn", "2", "--shaper", "none", "--command", ramp, "--json"};
  auto with = [&](const char* interp) {
    auto args = base;
    args.insert(args.end(), {"--interp", interp});
    return run_json(args);
  };
  const json hold = with("hold");  // 0 until t = 1, then a unit step: |R| = 1
  EXPECT_NEAR(hold.at("r_value"), 1.0, 1e-12);
  EXPECT_NEAR(hold.at("tf"), 1.0, 1e-12);
  const json lin = with("linear");  // ramp over [0, 1]: |R| = |(e^{i w} - 1)/(i w)| = |sin(1)|
  const std::complex<double> iw(0.0, 2.0);
  const double expected = std::abs((std::exp(iw) - 1.0) / iw);
  EXPECT_NEAR(lin.at("r_value"), expected, 1e-12);
  EXPECT_NEAR(lin.at("simulated"), expected, 1e-9);
  EXPECT_NEAR(lin.at("tf"), 1.0, 1e-12);
  EXPECT_EQ(run_json(base).at("r_value"), hold.at("r_value"));  // hold is the default
}

TEST_F(Cli, PredictHumanReadableOutput) {
  const Result r = run({"predict", "--wn", "1", "--step", "1", "--deadzone", "0.25"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("closed form"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("eq. 12"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.25"), std::string::npos) << r.out;
  EXPECT_FALSE(json::accept(r.out));  // plain text, not JSON
}

TEST_F(Cli, ShapeWritesTheZvStaircaseOnlyOnSuccess) {
  const double zeta = 0.2, wn = pi / std::sqrt(1.0 - zeta * zeta);  // t2 = 1 s = 100 dt
  const Zv e = zv(wn, zeta);
  const std::string in = sampled_step("cmd.csv", 0.01, 201);  // t = 0 .. 2
  const std::string out = path("shaped.csv");
  std::vector<std::string> args{"shape",   "--type", "zv", "--wn",  num(wn), "--zeta",
                                num(zeta), "--in",   in,   "--out", out};
  expect_usage_error({"shape", "--wn", num(wn), "--zeta", "1", "--in", in, "--out", out}, "--zeta");
  EXPECT_FALSE(fs::exists(out));
  for (const bool given_dt : {false, true}) {  // dt taken from the input's rows, or given
    SCOPED_TRACE(given_dt ? "--dt 0.01" : "dt from the input");
    if (given_dt) args.insert(args.end(), {"--dt", "0.01"});
    fs::remove(out);
    const Result r = run(args);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(listing(), (std::set<std::string>{"cmd.csv", "shaped.csv"}));  // no temporary left
    const Table t = read_table(out);
    EXPECT_EQ(t.header, "t,u");
    ASSERT_EQ(t.rows.size(), 301u);  // the input, then t2/dt rows for the last impulse to arrive
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
      ASSERT_EQ(t.rows[k].size(), 2u);
      EXPECT_NEAR(t.rows[k][0], 0.01 * static_cast<double>(k), 1e-9) << "row " << k;
      EXPECT_NEAR(t.rows[k][1], k < 100 ? e.a1 : 1.0, 1e-9) << "row " << k;
    }
  }
}

// A log in a PLC's dialect (';' and decimal commas): t; cmd (a unit step from t = 0); f, a
// frequency ramping 0.2 -> 0.3 Hz; L, the pendulum of the same frequency; c, constant 0.25 Hz.
std::string comma(std::string s) {
  std::replace(s.begin(), s.end(), '.', ',');
  return s;
}

TEST_F(Cli, ShapeFollowsAFrequencyOrLengthColumn) {
  const double dt = 0.01, zeta = 0.02, g = 9.80665;
  const int n = 1200;
  std::string csv = "t;cmd;f;L;c\n";
  const auto f_at = [&](int k) { return 0.2 + 0.1 * k / (n - 1.0); };
  for (int k = 0; k < n; ++k) {
    const double f = f_at(k), L = g / std::pow(2.0 * pi * f, 2);
    csv += comma(num(k * dt)) + ";" + (k < 700 ? "1" : "0,5") + ";" + comma(num(f)) + ";" + comma(num(L)) + ";0,25\n";
  }
  const std::string in = file("log.csv", csv);
  const std::vector<std::string> common{"shape", "--in", in, "--column", "cmd", "--zeta", num(zeta)};
  const auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> a = common;
    a.insert(a.end(), extra.begin(), extra.end());
    a.insert(a.end(), {"--out", path(out)});
    const Result r = run(a);
    EXPECT_EQ(r.code, 0) << describe(a) << "\n" << r.err;
    return read_table(path(out));
  };
  // A constant column is the fixed shaper at that frequency: the same bytes.
  with({"--freq-column", "c", "--type", "zvd"}, "c.csv");
  with({"--freq", "0.25", "--type", "zvd"}, "fixed.csv");
  std::ifstream a(path("c.csv"), std::ios::binary), b(path("fixed.csv"), std::ios::binary);
  const std::string bytes_c((std::istreambuf_iterator<char>(a)), {}), bytes_f((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(bytes_c, bytes_f);
  EXPECT_GT(bytes_c.size(), 20000u);

  // A ZV following f: until the delayed impulse arrives the output is 1 - w1, w1 = A1 r / (A0 + A1 r),
  // r = sqrt(f_k / f_0) (T2: the step's first impulse was given at f_0); with the design's
  // amplitudes A0. It arrives where the phase sum_j 2 pi f_j dt reaches pi / sqrt(1 - zeta^2).
  const Zv e = zv(1.0, zeta);
  const Table velocity = with({"--freq-column", "f"}, "v.csv");
  const Table design = with({"--freq-column", "f", "--tracking-amplitudes", "design"}, "d.csv");
  double phase = 0.0;
  int arrival = 0;
  while (phase + 2.0 * pi * f_at(arrival + 1) * dt <= e.t2) phase += 2.0 * pi * f_at(++arrival) * dt;
  ASSERT_GT(arrival, 100);
  for (int k = 0; k < arrival; ++k) {
    const double r = std::sqrt(f_at(k) / f_at(0)), w1 = e.a2 * r / (e.a1 + e.a2 * r);
    ASSERT_NEAR(velocity.rows[k][1], 1.0 - w1, 1e-12) << k;
    ASSERT_EQ(design.rows[k][1], e.a1) << k;
  }
  // the impulse spans one sample (the input joined linearly to the rest before it), then y = G = 1
  EXPECT_GT(velocity.rows[arrival][1], velocity.rows[arrival - 1][1]);
  EXPECT_LT(velocity.rows[arrival][1], 1.0);
  EXPECT_EQ(velocity.rows[arrival + 1][1], 1.0);
  // The same mode given as the pendulum's length: the same output to the rounding of wn.
  const Table length = with({"--length-column", "L", "--gravity", num(g)}, "l.csv");
  ASSERT_EQ(length.rows.size(), velocity.rows.size());
  for (std::size_t k = 0; k < length.rows.size(); ++k) ASSERT_NEAR(length.rows[k][1], velocity.rows[k][1], 1e-12);

  // Refused, naming file:line or the option, and no output written.
  const auto line_of = [&](int k) { return std::to_string(k + 2); };
  std::string zero = "t;cmd;f\n", nyquist = "t;cmd;f\n";
  for (int k = 0; k < 50; ++k) {
    zero += comma(num(k * dt)) + ";1;" + (k == 30 ? "0" : "0,5") + "\n";
    nyquist += comma(num(k * dt)) + ";1;" + (k == 40 ? "60" : "0,5") + "\n";
  }
  const std::string out = path("never.csv");
  expect_usage_error({"shape", "--in", file("zero.csv", zero), "--column", "cmd", "--freq-column", "f", "--out", out},
                     "zero.csv:" + line_of(30) + ": --freq-column f = 0: expected a frequency (Hz) > 0");
  expect_usage_error({"shape", "--in", file("nyq.csv", nyquist), "--column", "cmd", "--freq-column", "f", "--out", out},
                     "nyq.csv:" + line_of(40) + ": --freq-column f = 60: wn = 376.991 rad/s is above pi / dt");
  expect_usage_error(
      {"shape", "--in", file("nan.csv", "t,u,f\n0,1,0.5\n0.01,1,nan\n"), "--freq-column", "f", "--out", out},
      "nan.csv:3");
  expect_usage_error({"shape", "--in", in, "--column", "cmd", "--freq-column", "nope", "--out", out}, "nope");
  expect_usage_error({"shape", "--in", in, "--column", "cmd", "--freq-column", "f", "--freq", "1", "--out", out},
                     "--freq");
  // A design option the column overrides is named (it said --design-freq/--design-wn for --design-zeta).
  expect_usage_error(
      {"shape", "--in", in, "--column", "cmd", "--freq-column", "f", "--design-zeta", "0.1", "--out", out},
      "not --design-freq, --design-wn or --design-zeta");
  expect_usage_error(
      {"shape", "--in", in, "--column", "cmd", "--freq", "1", "--tracking-amplitudes", "design", "--out", out},
      "--tracking-amplitudes needs --freq-column or --length-column");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, SimulateFollowsTheColumnWithTheShaperAndThePlant) {
  // A unit step at t = 5 s while the mode ramps 0.2 -> 0.3 Hz over 60 s (dt 5 ms, zeta 0): the
  // plant follows the column too. (T2)'s amplitudes for the plant's forcing cancel the first-order
  // term of the changing mode: the crane (forced by the trolley velocity's rate) with "velocity",
  // the oscillator (a position command) with "position". Measured: crane 1.3e-4 against 5.6e-3
  // (design), oscillator 7.5e-5 against 3.9e-3 of P_unit.
  std::string csv = "t,u,f,c\n";
  for (int k = 0; k < 12000; ++k)
    csv += num(k * 0.005) + "," + (k >= 1000 ? "1" : "0") + "," + num(0.2 + 0.1 * k / 11999.0) + ",0.25\n";
  const std::string in = file("ramp.csv", csv);
  const auto residual = [&](const std::string& plant, const std::string& rule) {
    const json j = run_json({"simulate", "--in", in, "--out", path("o.csv"), "--freq-column", "f", "--plant", plant,
                             "--tracking-amplitudes", rule, "--tail", "0", "--json"});
    EXPECT_EQ(j.at("schedule").at("clamped_samples"), 0);
    return j.at("residual_over_p_unit").get<double>();
  };
  const double crane_design = residual("crane", "design"), crane_velocity = residual("crane", "velocity");
  const double osc_design = residual("oscillator", "design"), osc_position = residual("oscillator", "position");
  EXPECT_GT(crane_design, 3e-3);
  EXPECT_LT(crane_velocity, crane_design / 20.0);
  EXPECT_GT(osc_design, 2e-3);
  EXPECT_LT(osc_position, osc_design / 20.0);
  EXPECT_GT(residual("crane", "position"), crane_design);  // the other rule: the wrong sign, twice the error
  // A constant column is `simulate --freq`: the same bytes.
  for (const char* plant : {"crane", "oscillator"}) {
    ASSERT_EQ(run({"simulate", "--in", in, "--out", path("c.csv"), "--freq-column", "c", "--plant", plant,
                   "--rate-limit", "0.5"})
                  .code,
              0);
    ASSERT_EQ(
        run({"simulate", "--in", in, "--out", path("f.csv"), "--freq", "0.25", "--plant", plant, "--rate-limit", "0.5"})
            .code,
        0);
    std::ifstream a(path("c.csv"), std::ios::binary), b(path("f.csv"), std::ios::binary);
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(a)), {}),
              std::string((std::istreambuf_iterator<char>(b)), {}));
  }
  expect_usage_error({"simulate", "--in", in, "--out", path("never.csv"), "--freq-column", "f", "--K", "4"}, "--K");
}

TEST_F(Cli, SimulateWritesOneColumnPerBlock) {
  const std::string in = sampled_step("cmd.csv", 0.01, 201);
  const std::string out = path("response.csv");
  // wn = pi: T = 2 s, t2 = 1 s; default tail = duration + 3 T = 7 s after the last row (t = 2).
  json j = run_json({"simulate", "--wn", num(pi), "--deadzone", "0.25", "--in", in, "--out", out, "--json"});
  EXPECT_NEAR(j.at("residual_over_p_unit"), 0.25, 1e-9);  // eq. (12), as predict gives
  EXPECT_EQ(listing(), (std::set<std::string>{"cmd.csv", "response.csv"}));
  Table t = read_table(out);
  EXPECT_EQ(t.header, "t,command,shaped,deadzone,plant");
  EXPECT_EQ(j.at("rows").get<std::size_t>(), t.rows.size());
  ASSERT_GT(t.rows.size(), 201u);
  EXPECT_NEAR(t.rows.back()[0], 9.0, 1e-9);
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    ASSERT_EQ(t.rows[k].size(), 5u);
    const double shaped = k < 100 ? 0.5 : 1.0;
    EXPECT_NEAR(t.rows[k][1], 1.0, 1e-12) << "row " << k;
    EXPECT_NEAR(t.rows[k][2], shaped, 1e-12) << "row " << k;
    EXPECT_NEAR(t.rows[k][3], shaped - 0.25, 1e-12) << "row " << k;
  }
  EXPECT_EQ(t.rows[0][4], 0.0);  // the plant starts from rest

  fs::remove(out);
  const Result r = run({"simulate", "--wn", num(pi), "--in", in, "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  t = read_table(out);
  EXPECT_EQ(t.header, "t,command,shaped,plant");
  ASSERT_GT(t.rows.size(), 201u);
  for (std::size_t k = t.rows.size() - 200; k < t.rows.size(); ++k)  // ZV: no residual swing
    EXPECT_NEAR(t.rows[k][3], 1.0, 1e-9) << "row " << k;
}

TEST_F(Cli, SimulateWithTheRampPlacementKeepsTheExactResidualThroughARateLimiter) {
  // The case: ZV at 0.23 Hz through a rate limit of 2, dt = 0.02. predict's exact residual
  // is 0 (equal ramps); split's sampled one is 1.0e-2 (its second ramp starts 0.7 samples early),
  // ramp's 4.9e-7.
  const std::string in = sampled_step("step.csv", 0.02, 1500);
  const std::string out = path("out.csv");
  const auto residual = [&](const char* placement) {
    return run_json({"simulate", "--freq", "0.23", "--rate-limit", "2", "--placement", placement, "--in", in, "--out",
                     out, "--json"})
        .at("residual_over_p_unit")
        .get<double>();
  };
  EXPECT_NEAR(residual("split"), 1.0e-2, 1e-4);
  EXPECT_LT(residual("ramp"), 1e-6);
  json j = run_json(
      {"shape", "--freq", "0.23", "--rate-limit", "2", "--placement", "ramp", "--in", in, "--out", out, "--json"});
  EXPECT_EQ(j.at("placement"), "ramp");
  const Table t = read_table(out);
  for (std::size_t k = 1; k < t.rows.size(); ++k)  // the output ramps at the rate limit at most
    ASSERT_LE(std::abs(t.rows[k][1] - t.rows[k - 1][1]), 2 * 0.02 * (1 + 1e-12)) << "row " << k;
  EXPECT_EQ(t.rows.back()[1], 1.0);  // the tail covers the last ramp
  const Result taps = run({"shaper", "--freq", "0.23", "--dt", "0.02", "--placement", "ramp"});
  ASSERT_EQ(taps.code, 0) << taps.err;
  EXPECT_NE(taps.out.find("split's taps: ramp realizes them with the drive's rate limit"), std::string::npos);
  expect_usage_error({"shape", "--freq", "0.23", "--placement", "ramp", "--in", in, "--out", out}, "--rate-limit");
  expect_usage_error({"shape", "--freq", "0.23", "--rate-limit", "2", "--in", in, "--out", out}, "--placement ramp");
  expect_usage_error({"simulate", "--freq", "0.23", "--deadzone", "0.1", "--rate-limit", "2", "--placement", "ramp",
                      "--in", in, "--out", out},
                     "--placement ramp needs a drive that is a rate limiter alone");
  expect_usage_error({"simulate", "--freq", "0.23", "--placement", "ramp", "--in", in, "--out", out},
                     "--placement ramp");
}

TEST_F(Cli, SimulateRunsALogSampledFarSlowerThanTheMode) {
  // A 1 Hz mode at zeta 0.5 logged every 1000 s: Phi = e^{-3141} underflows (PlantStream's state()
  // cannot be recovered there; the residual is propagated on its own). The plant settles within
  // each sample: its output is the input one sample late, and nothing is left to swing.
  const std::string in = file("coarse.csv", "t,u\n0,0\n1000,1\n2000,1\n3000,-2\n");
  const std::string out = path("coarse_out.csv");
  json j =
      run_json({"simulate", "--freq", "1", "--zeta", "0.5", "--shaper", "none", "--in", in, "--out", out, "--json"});
  EXPECT_LE(std::abs(j.at("residual_over_p_unit").get<double>()), 1e-12);
  const Table t = read_table(out);
  ASSERT_GE(t.rows.size(), 5u);
  for (std::size_t k = 1; k < t.rows.size(); ++k) EXPECT_NEAR(t.rows[k][3], t.rows[k - 1][2], 1e-12) << "row " << k;
}

TEST_F(Cli, BadOptionsExitTwoWithOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"predict", "--wn", "1", "--step", "1", "--zeta", "1"}, "--zeta"},
      {{"predict", "--wn", "1", "--step", "1", "--zeta", "-0.1"}, "--zeta"},
      {{"predict", "--wn", "1", "--step", "1", "--zeta", "nan"}, "--zeta"},
      {{"predict", "--freq", "0", "--step", "1"}, "--freq"},
      {{"predict", "--freq", "-1", "--step", "1"}, "--freq"},
      {{"predict", "--wn", "inf", "--step", "1"}, "--wn"},
      {{"predict", "--wn", "1", "--step", "1", "--deadzone", "-1"}, "--deadzone"},
      {{"predict", "--wn", "1", "--step", "1", "--rate-limit", "0"}, "--rate-limit"},
      {{"predict", "--wn", "1", "--step", "1", "--inverse", "-0.5"}, "--inverse"},
      {{"predict", "--wn", "1", "--step", "1", "--K", "-2"}, "--K"},
      {{"shaper", "--type", "bogus", "--wn", "1"}, "bogus"},
      {{"predict", "--wn", "1", "--step", "1", "--shaper", "bogus"}, "bogus"},
      {{"shaper", "--freq", "1", "--wn", "2"}, "--wn"},
      {{"predict", "--freq", "1", "--wn", "2", "--step", "1"}, "--wn"},
      {{"predict", "--wn", "1", "--step", "1", "--command", "x.csv"}, "--command"},
      {{"predict", "--wn", "1", "--step", "1", "--rate-limit", "1", "--K", "2"}, "--K"},
      {{"shaper", "--type", "zv"}, "--wn"},
      {{"predict", "--step", "1"}, "--freq"},
      {{"predict", "--wn", "1"}, "--step"},
      {{"predict", "--wn", "1", "--step", "1", "--interp", "linear"}, "--command"},
      {{"bogus"}, "unknown subcommand 'bogus'"},
      {{"sweep", "fig99", "--out", "x.csv"}, "fig99"},
      {{"sweep", "fig4"}, "--out"},
      {{"crane", "--experiment", "bogus"}, "bogus"},
      {{"crane", "--experiment", "deadzone", "--cable-length", "-1"}, "--cable-length"},
      {{"crane", "--experiment", "deadzone", "--zeta", "1"}, "--zeta"},
      {{"crane", "--experiment", "trace"}, "--out"},
      {{"shape", "--wn", "1", "--in", "a.csv", "--out", "b.csv", "--interp", "linear"}, "--dt"},
      {{"predict", "--wn", "1e-300", "--step", "1"}, "--wn"},
      {{}, "subcommand"},
  };
  for (const auto& [args, needle] : cases) expect_usage_error(args, needle);
}

TEST_F(Cli, BadCsvNamesFileAndLine) {
  std::string late = "t,u\n";  // a bad row after 50 good ones: output already being written
  for (int k = 0; k < 50; ++k) late += num(0.01 * k) + ",1\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      // {file, expected in message}
      {path("missing.csv"), path("missing.csv") + ":"},
      {file("empty.csv", ""), path("empty.csv") + ":"},
      {file("header.csv", "t,u\n"), path("header.csv") + ":"},
      {file("text.csv", "t,u\n0,0\nabc,1\n"), path("text.csv") + ":3:"},
      {file("cols.csv", "t,u\n0,0,1\n1,1\n"), path("cols.csv") + ":2:"},
      {file("order.csv", "t,u\n0,0\n1,1\n1,2\n"), path("order.csv") + ":4:"},
      {file("nan.csv", "t,u\n0,0\n1,nan\n"), path("nan.csv") + ":3:"},
      {file("late.csv", late + "0.5,x\n"), path("late.csv") + ":52:"},
  };
  const std::string out = path("out.csv");
  for (const auto& [csv, needle] : cases) {
    const std::set<std::string> before = listing();
    expect_usage_error({"predict", "--wn", "1", "--command", csv}, needle);
    expect_usage_error({"shape", "--wn", "1", "--in", csv, "--out", out}, needle);
    expect_usage_error({"simulate", "--wn", "1", "--in", csv, "--out", out}, needle);
    EXPECT_EQ(listing(), before) << csv << ": output or temporary file left behind";
  }
}

TEST_F(Cli, FailedStreamRunsLeaveNoOutput) {
  const std::string in = sampled_step("cmd.csv", 0.01, 201);
  std::string uneven = "t,u\n";
  for (int k = 0; k < 60; ++k) uneven += num(0.01 * k + (k >= 40 ? 0.005 : 0.0)) + ",1\n";
  const std::string jagged = file("uneven.csv", uneven);  // row 41 (line 42) breaks the step
  const std::string out = path("out.csv");
  const std::set<std::string> before = listing();
  for (const char* cmd : {"shape", "simulate"}) {
    expect_usage_error({cmd, "--wn", "1", "--in", in, "--out", out, "--dt", "0"}, "--dt");
    expect_usage_error({cmd, "--wn", "1", "--in", in, "--out", path("no/such/dir/out.csv")}, "no/such/dir/out.csv");
    expect_usage_error({cmd, "--wn", "1", "--in", jagged, "--out", out}, jagged + ":42:");
    expect_usage_error({cmd, "--wn", "1", "--zeta", "nan", "--in", in, "--out", out}, "--zeta");
    expect_usage_error({cmd, "--in", in, "--out", out}, "--freq");
    EXPECT_EQ(listing(), before) << cmd;
  }
  EXPECT_FALSE(fs::exists(dir_ / "no"));
}

}  // namespace

TEST_F(Cli, SweepAndCraneWriteTheirFigureData) {
  const std::string sweep_csv = path("fig15.csv");
  const Result s = run({"sweep", "fig15", "--out", sweep_csv, "--points", "11"});
  ASSERT_EQ(s.code, 0) << s.err;
  const Table t = read_table(sweep_csv);
  EXPECT_EQ(t.header, "zeta,D_over_H,closed_form,numeric");
  ASSERT_EQ(t.rows.size(), 44u);  // 4 damping ratios x 11 points
  for (const auto& r : t.rows) EXPECT_NEAR(r[2], r[3], 1e-9);
  EXPECT_NE(s.out.find("largest |closed form - numeric|"), std::string::npos);

  const json c = run_json({"crane", "--experiment", "deadzone", "--points", "3", "--seed", "7", "--json"});
  ASSERT_EQ(c.at("trials").size(), 3u);
  EXPECT_NEAR(c.at("crane").at("K").get<double>(), 8.0, 0.0);
  for (const auto& tr : c.at("trials")) {
    EXPECT_TRUE(tr.at("E").is_null());
    EXPECT_LE(std::abs(tr.at("measured").get<double>() - tr.at("theory_linear").get<double>()),
              2.0 * tr.at("uncertainty").get<double>());
  }
  EXPECT_NEAR(c.at("trials")[1].at("theory"), 0.5 * std::exp(-pi * 0.01 / std::sqrt(1 - 1e-4)),
              1e-12);  // eq. (12) at d = H/2
  const json again = run_json({"crane", "--experiment", "deadzone", "--points", "3", "--seed", "7", "--json"});
  EXPECT_EQ(c, again);  // reproducible for a seed
}

TEST_F(Cli, CraneHoistExperimentEndToEnd) {
  const json h = run_json({"crane", "--experiment", "hoist", "--hoist-from", "4", "--hoist-to", "10", "--hoist-speed",
                           "0.4", "--travel", "6", "--json"});
  ASSERT_EQ(h.at("trials").size(), 5u);  // unshaped, fixed, tracking (T2), robust, tracking (T1)
  EXPECT_EQ(h.at("hoist").at("from_m").get<double>(), 4.0);
  EXPECT_EQ(h.at("hoist").at("profile"), "smooth");
  EXPECT_NEAR(h.at("hoist").at("duration_s").get<double>(), 6.0 / 0.2, 1e-12);  // cycloid: mean = peak/2
  EXPECT_GT(h["trials"][1].at("measured").get<double>(), 5.0 * h["trials"][2].at("measured").get<double>());
  expect_usage_error({"crane", "--experiment", "hoist", "--hoist-profile", "jerky"}, "jerky");
}

TEST_F(Cli, ExtremeSamplingIsRefusedNotAttempted) {
  const std::string one = file("one.csv", "t,u\n0,1\n");
  const std::string out = path("o.csv");
  expect_usage_error({"shape", "--freq", "0.25", "--in", one, "--out", out, "--dt", "1e-300"}, "dt");
  expect_usage_error({"simulate", "--freq", "0.25", "--in", one, "--out", out, "--dt", "0.5", "--tail", "1e300"},
                     "--tail");
  expect_usage_error({"simulate", "--freq", "0.25", "--in", one, "--out", out, "--dt", "0.5", "--rate-limit", "1e-300"},
                     "--tail");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(listing(), (std::set<std::string>{"one.csv"}));
}

TEST_F(Cli, CsvQuirks) {
  // No header: the first data row must not be swallowed silently.
  expect_usage_error({"predict", "--wn", "1", "--command", file("nohdr.csv", "0,1\n1,2\n")}, "nohdr.csv:1:1");
  // A byte-order mark, CR-only line ends and spaces are fine.
  const json a = run_json({"predict", "--wn", "1", "--shaper", "none", "--command",
                           file("quirks.csv", "\xEF\xBB\xBFt,u\r0, 1\r"), "--json"});
  EXPECT_NEAR(a.at("r_value").get<double>(), 1.0, 1e-12);
  // Uniform rows printed with 3 decimals after a large offset: rounding is not a broken step.
  std::string rows = "t,u\n";
  for (int k = 0; k < 50000; ++k) rows += num(std::round((1000.0 + k * 0.001) * 1000.0) / 1000.0) + ",1\n";
  const Result r = run({"shape", "--freq", "0.25", "--in", file("offset.csv", rows), "--out", path("s.csv")});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(Cli, RateLimitedMoveThatReturnsToRest) {
  const json p = run_json({"predict", "--freq", "0.25", "--command", file("pulse.csv", "t,u\n0,1\n3,0\n"),
                           "--rate-limit", "2", "--deadzone", "0.1", "--json"});
  EXPECT_TRUE(p.at("K").is_null());
  EXPECT_TRUE(p.at("ratio").is_null());
  EXPECT_NEAR(p.at("simulated").get<double>(), p.at("r_value").get<double>(), 1e-9);
  expect_usage_error({"predict", "--freq", "0.25", "--command", path("pulse.csv"), "--K", "8"}, "--K");
}

TEST_F(Cli, SweepYourOwnMoveThroughAnyShaperAndDrive) {
  // An explicit impulse sequence: the undamped ZV of wn = 2 rad/s, T/2 = pi/2 s. Over the plant
  // frequency, its residual of a step is |cos(pi r / 2)|.
  const std::string impulses = "0:0.5," + num(pi / 2.0) + ":0.5";
  const std::string f_csv = path("freq.csv");
  const json f = run_json({"sweep", "frequency", "--wn", "2", "--impulses", impulses, "--step", "3", "--from", "0.6",
                           "--to", "1.4", "--points", "9", "--out", f_csv, "--json"});
  EXPECT_EQ(f.at("rows"), 9);
  const Table ft = read_table(f_csv);
  ASSERT_EQ(ft.header, "ratio,freq,closed_form,equation,numeric,simulated");
  for (const auto& r : ft.rows) EXPECT_NEAR(r[4], std::abs(std::cos(pi * r[0] / 2.0)), 1e-12) << r[0];
  EXPECT_NEAR(f.at("worst").get<double>(), std::abs(std::cos(pi * 0.6 / 2.0)), 1e-12);
  EXPECT_LE(f.at("max_simulated_minus_numeric").get<double>(), 1e-12);

  // The dead-zone swept under a ZVD shaper, with an inverse: |R| vanishes where d = d_m (eq. 25).
  const std::string d_csv = path("dz.csv");
  const json d = run_json({"sweep", "deadzone", "--wn", "1", "--type", "zvd", "--step", "1", "--inverse", "0.25",
                           "--from", "0", "--to", "0.5", "--points", "3", "--out", d_csv, "--json"});
  const Table dt = read_table(d_csv);
  ASSERT_EQ(dt.rows.size(), 3u);
  EXPECT_NEAR(dt.rows[1][0], 0.25, 0.0);
  EXPECT_LE(dt.rows[1][4], 1e-12);
  EXPECT_GT(dt.rows[0][4], 0.01);  // an inverse over-compensates when there is no dead-zone
  EXPECT_EQ(d.at("closed_form_rows"), 3);
  EXPECT_LE(d.at("max_closed_minus_numeric").get<double>(), 1e-9);

  // With ranges: each row also the worst over them, the JSON's the largest row's (and where).
  const std::string b_csv = path("box.csv");
  const json b = run_json({"sweep", "deadzone", "--length", "6", "--length-range", "4:8", "--type", "zvd", "--step",
                           "0.5", "--to", "0.2", "--points", "5", "--out", b_csv, "--json"});
  const Table bt = read_table(b_csv);
  ASSERT_EQ(bt.header, "d,d_over_H,closed_form,equation,numeric,simulated,worst_over_box,worst_bound");
  double worst = 0.0, at = 0.0;
  for (const auto& r : bt.rows) {
    EXPECT_LE(r[4], r[6] + 1e-12) << r[0];  // the nominal rope (6 m) is in the box
    EXPECT_LE(r[6], r[7]) << r[0];
    if (r[6] >= worst) worst = r[6], at = r[0];
  }
  EXPECT_EQ(b.at("over_box").at("worst_residual").get<double>(), worst);
  EXPECT_EQ(b.at("over_box").at("worst_at").get<double>(), at);
  EXPECT_EQ(b.at("over_box").at("length_range"), json::array({4.0, 8.0}));

  const std::vector<std::pair<std::vector<std::string>, std::string>> bad{
      {{"sweep", "deadzone", "--wn", "1", "--deadzone-range", "0:0.1", "--out", path("x.csv")}, "--deadzone-range"},
      {{"sweep", "frequency", "--wn", "1", "--freq-range", "0.1:0.2", "--out", path("x.csv")}, "--freq-range"},
      {{"sweep", "fig4", "--out", path("x.csv"), "--zeta-range", "0:0.1"}, "--zeta-range"},
      // a box's cost is checked before the work: an S-curve's chords are many knots
      {{"move", "--freq", "0.2", "--distance", "2", "--speed", "0.5", "--accel", "0.4", "--jerk", "2", "--shaper",
        "zvd", "--length-range", "4:8", "--deadzone-range", "0.05:0.1"},
       "--length-range 4:8 m needs"},
      {{"predict", "--freq", "0.2", "--step", "1", "--freq-range", "0.1:0.3", "--max-evaluations", "10"},
       "more than --max-evaluations 10"},
      {{"sweep", "deadzone", "--freq", "0.2", "--freq-range", "0.1:0.3", "--max-evaluations", "10", "--out",
        path("x.csv")},
       "more than --max-evaluations 10"},
      {{"sweep", "fig4", "--out", path("x.csv"), "--freq", "1"}, "--freq"},
      {{"sweep", "deadzone", "--wn", "1", "--deadzone", "0.1", "--out", path("x.csv")}, "--deadzone"},
      {{"sweep", "frequency", "--wn", "1", "--from", "0", "--out", path("x.csv")}, "--from"},
      {{"sweep", "frequency", "--wn", "1", "--from", "1.2", "--to", "1.1", "--out", path("x.csv")}, "--from"},
      {{"sweep", "frequency", "--out", path("x.csv")}, "--freq"},
      {{"shaper", "--wn", "1", "--impulses", "0:0.5,1"}, "--impulses"},
      {{"shaper", "--wn", "1", "--impulses", "-1:0.5"}, "--impulses"},
      {{"shaper", "--wn", "1", "--impulses", "0:0.5,1:nan"}, "--impulses"},
      {{"predict", "--wn", "1", "--step", "1", "--impulses", "0:1", "--type", "zvd"}, "--type"},
      // a family's refusal names the option to change
      {{"shaper", "--wn", "1", "--type", "ei", "--zeta", "0.5"}, "--zeta 0.5: ei is solved for zeta in [0, 0.3]"},
      {{"predict", "--wn", "1", "--step", "1", "--type", "ei", "--design-zeta", "0.5"}, "--design-zeta 0.5"},
      {{"shaper", "--wn", "1", "--type", "um_zv", "--zeta", "0.9"}, "--zeta 0.9: um_zv"},
      {{"shaper", "--wn", "1", "--type", "3hump_ei", "--zeta", "0.29"}, "--vtol 0.05: 3hump_ei"},
      {{"shaper", "--wn", "1", "--type", "si", "--band", "0.1:1.9", "--vtol", "0.01"}, "--band 0.1:1.9"},
      // below the family's vtol_min the refusal blames --vtol (um_si's other refusals blame --band)
      {{"shaper", "--wn", "1", "--type", "um_si", "--band", "0.9:1.1", "--vtol", "0.0005"},
       "--vtol 0.0005: um_si is solved for vtol >= 0.001 only"},
      {{"shaper", "--wn", "1", "--type", "ei", "--vtol", "0.0009"},
       "--vtol 0.0009: ei is solved for vtol >= 0.001 only"},
  };
  for (const auto& [args, needle] : bad) expect_usage_error(args, needle);
  EXPECT_FALSE(fs::exists(path("x.csv")));
}

TEST_F(Cli, SiDesignsTheReviewersSeventeenToOneBandAndRefusesTwentyToOneAtVtol001) {
  // issue 25's review: "si finds no shaper" on 0.2425:4.1231 at the default vtol 0.05. V over the
  // band from the printed impulses (independently of residual_vibration), zeta 0.
  const json j = run_json({"shaper", "--type", "si", "--freq", "1", "--band", "0.2425:4.1231", "--json"});
  const double wn = 2 * std::acos(-1.0);
  double vmax = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double w = wn * (0.2425 + (4.1231 - 0.2425) * k / 20000.0);
    std::complex<double> z = 0.0;
    for (const auto& p : j.at("impulses")) z += p.at("a").get<double>() * std::polar(1.0, w * p.at("t").get<double>());
    vmax = std::max(vmax, std::abs(z));
  }
  EXPECT_LE(vmax, 0.05 * (1 + 1e-6));
  EXPECT_GT(vmax, 0.05 * (1 - 1e-3));  // equiripple: it reaches vtol
  // 20:1 at vtol 0.01 needs 71 impulses, past si's 64: exit 2, one line naming what to change
  expect_usage_error({"shaper", "--type", "si", "--wn", "1", "--band", "0.25:5", "--vtol", "0.01"},
                     "--band 0.25:5: si finds no shaper keeping V <= 0.01 over it at zeta 0 (narrow the band or "
                     "raise --vtol)");
}

TEST_F(Cli, SnaZvdTakesNegativeAndOtherFamiliesRefuseIt) {
  // the impulses bit for bit against design_sna_zvd: tests/cli/test_commands.cpp (in-process)
  for (double N : {0.75, 1.5, 2.0}) {
    const json j =
        run_json({"shaper", "--type", "sna_zvd", "--wn", "3", "--zeta", "0.1", "--negative", num(N), "--json"});
    ASSERT_EQ(j.at("impulses").size(), 5u);
    for (std::size_t i = 0; i < 5; ++i)
      EXPECT_EQ(j["impulses"][i].at("a").get<double>(), i == 0 ? 1.0 : i % 2 == 1 ? -N : N);
    EXPECT_LE(std::abs(j.at("residual").get<double>()), 1e-12);
  }
  expect_usage_error({"shaper", "--type", "zv", "--wn", "1", "--negative", "1.5"}, "--negative is for sna_zvd, not zv");
  expect_usage_error({"predict", "--type", "um_zvd", "--wn", "1", "--step", "1", "--negative", "1"},
                     "--negative is for sna_zvd, not um_zvd");
  expect_usage_error({"shaper", "--type", "sna_zvd", "--wn", "1", "--negative", "2.5"}, "--negative");
  expect_usage_error({"shaper", "--type", "sna_zvd", "--wn", "1", "--negative", "nan"}, "--negative");
  expect_usage_error({"shaper", "--impulses", "0:1", "--wn", "1", "--negative", "1"}, "--negative");
  // no UM shaper found for the band: exit 2 naming --band, nothing printed but the one line
  expect_usage_error({"shaper", "--type", "um_si", "--wn", "1", "--band", "0.5:1.8"}, "--band 0.5:1.8: um_si");
}

TEST_F(Cli, MoveReportsWhatTheDriveLosesAndTheInverseRestores) {
  // 2 m at 0.3 m/s stepped, T = 5 s, ZV through d = 0.06: the levels H/2, H, H/2 each lose d, so
  // the trolley covers H Tc - d (Tc + T/2) = 2 - 0.06 (20/3 + 2.5) = 1.45 m.
  const double Tc = 2.0 / 0.3;
  const json lossy =
      run_json({"move", "--freq", "0.2", "--distance", "2", "--speed", "0.3", "--deadzone", "0.06", "--json"});
  EXPECT_NEAR(lossy.at("final_position").get<double>(), 2.0 - 0.06 * (Tc + 2.5), 1e-12);
  EXPECT_NEAR(lossy.at("position_error").get<double>(), -0.06 * (Tc + 2.5), 1e-12);
  EXPECT_NEAR(lossy.at("start_residual").get<double>(), 0.06, 1e-12);  // eq. (12), zeta = 0
  EXPECT_NEAR(lossy.at("r_value").get<double>(), 2 * 0.06 * std::abs(std::cos(2 * pi * 0.2 * Tc / 2)), 1e-12);
  EXPECT_NEAR(lossy.at("sway_amplitude").get<double>(), lossy.at("r_value").get<double>() / (2 * pi * 0.2), 1e-15);
  const std::string csv = path("move.csv");
  const json exact = run_json({"move", "--freq", "0.2", "--distance", "2", "--speed", "0.3", "--accel", "0.5",
                               "--deadzone", "0.06", "--inverse", "0.06", "--out", csv, "--json"});
  EXPECT_NEAR(exact.at("position_error").get<double>(), 0.0, 1e-12);
  EXPECT_LE(exact.at("r_value").get<double>(), 1e-12);
  const Table t = read_table(csv);
  EXPECT_EQ(t.header, "t,command,shaped,velocity,position");
  ASSERT_EQ(t.rows.size(), 2001u);
  EXPECT_NEAR(t.rows.back()[4], 2.0, 1e-12);
  for (const auto& r : t.rows) EXPECT_LE(std::abs(r[1]), 0.3 + 1e-15);

  const std::vector<std::pair<std::vector<std::string>, std::string>> bad{
      {{"move", "--freq", "0.2", "--distance", "2", "--speed", "0.05", "--deadzone", "0.06"},
       "--speed 0.05 is inside the dead-zone"},
      {{"move", "--freq", "0.2", "--distance", "0", "--speed", "0.3"}, "--distance"},
      {{"move", "--freq", "0.2", "--distance", "2", "--speed", "-1"}, "--speed"},
      {{"move", "--freq", "0.2", "--distance", "2", "--speed", "1", "--accel", "0"}, "--accel"},
      {{"move", "--freq", "0.2", "--distance", "2", "--speed", "1", "--dt", "0.1"}, "--out"},
      {{"move", "--distance", "2", "--speed", "1"}, "--freq"},
  };
  for (const auto& [args, needle] : bad) expect_usage_error(args, needle);
}

TEST_F(Cli, MoveWithAJerkIsAnSCurveAndASmootherIsKlippers) {
  // 1.3 m at 0.5 m/s, 0.8 m/s^2, 2 m/s^3 on 0.4 Hz, ZV designed at 0.5 Hz (impulses 1/2 at 0 and 1 s):
  // jerk phases 0.4 s, accel held 0.5/0.8 - 0.4 = 0.225 s, ramps of 1.025 s covering 0.25625 m,
  // cruise (1.3 - 0.5125)/0.5 = 1.575 s. R by parts twice: -(1/lambda^2) sum_k j_k (e^{lambda t_k+1} -
  // e^{lambda t_k}), times the ZV's 1/2 (1 + e^{lambda 1 s}); undamped.
  const json j = run_json({"move", "--freq", "0.4", "--distance", "1.3", "--speed", "0.5", "--accel", "0.8", "--jerk",
                           "2", "--design-freq", "0.5", "--json"});
  const std::complex<double> lam(0.0, 2 * pi * 0.4);
  const double c0 = 2 * 1.025 + 1.575, t[] = {0, 0.4, 0.625, 1.025, 1.025 + 1.575, 1.425 + 1.575, 1.65 + 1.575, c0};
  const double jerk[] = {2, 0, -2, 0, -2, 0, 2};
  std::complex<double> sum = 0.0;
  for (int k = 0; k < 7; ++k) sum += jerk[k] * (std::exp(lam * t[k + 1]) - std::exp(lam * t[k]));
  const double expected = std::abs(-sum / (lam * lam) * 0.5 * (1.0 + std::exp(lam * 1.0)));
  EXPECT_NEAR(j.at("r_value_exact").get<double>(), expected, 1e-12);
  EXPECT_NEAR(j.at("r_value").get<double>(), expected, j.at("chords").at("r_bound").get<double>());
  EXPECT_LE(j.at("chords").at("r_bound").get<double>(), 1e-9 * 0.5);
  EXPECT_NEAR(j.at("final_position").get<double>(), 1.3, 1e-12);
  EXPECT_NEAR(j.at("duration").get<double>(), c0, 1e-12);
  EXPECT_EQ(j.at("peak_accel").get<double>(), 0.8);
  EXPECT_EQ(j.at("jerk").get<double>(), 2.0);
  EXPECT_FALSE(j.at("triangular").get<bool>());
  EXPECT_TRUE(j.at("smoother").is_null());
  // Too short for the speed and the accel: v = (X^2 J / 4)^(1/3), a_p = sqrt(v J).
  const json s = run_json({"move", "--freq", "0.4", "--distance", "0.05", "--speed", "1", "--accel", "1", "--jerk", "4",
                           "--deadzone", "0.01", "--json"});
  EXPECT_NEAR(s.at("peak_speed").get<double>(), std::cbrt(0.0025), 1e-15);
  EXPECT_NEAR(s.at("peak_accel").get<double>(), std::sqrt(4 * std::cbrt(0.0025)), 1e-15);
  EXPECT_TRUE(s.at("triangular").get<bool>());
  EXPECT_TRUE(s.at("r_value_exact").is_null());  // through a dead-zone: the chords, with their bound
  EXPECT_LT(s.at("final_position").get<double>(), 0.05);
  EXPECT_NE(run({"move", "--freq", "0.4", "--distance", "1.3", "--speed", "0.5", "--accel", "0.8", "--jerk", "2"})
                .out.find("an S-curve"),
            std::string::npos);

  // smooth_zv at a printer's 40 Hz, damping 0.1: V = 0.0098295132097750043 (mpmath, Klipper's
  // coefficients normalized to integral 1); it replaces the ZV default, or joins a --shaper.
  const json k = run_json({"move", "--freq", "40", "--zeta", "0.1", "--distance", "0.01", "--speed", "0.2", "--accel",
                           "5", "--smoother", "smooth_zv", "--json"});
  EXPECT_EQ(k.at("shaper").at("type"), "none");
  EXPECT_NEAR(k.at("smoother").at("residual").get<double>(), 0.0098295132097750043, 1e-15);
  EXPECT_NEAR(k.at("smoother").at("duration").get<double>(), 0.8025 / 40, 1e-17);
  EXPECT_EQ(k.at("smoother").at("impulses").get<int>(), 128);
  EXPECT_LE(k.at("smoother").at("train_error").get<double>(), k.at("smoother").at("train_error_bound").get<double>());
  // A drive without blocks: the train's R within its bound times |R| of the unsmoothed move (<= 2 x 0.2).
  EXPECT_GE(k.at("tf_exact").get<double>(), k.at("tf").get<double>());  // the kernel ends after the train
  EXPECT_NEAR(k.at("r_value").get<double>() *
                  std::exp(-0.1 * 2 * pi * 40 * (k.at("tf_exact").get<double>() - k.at("tf").get<double>())),
              k.at("r_value_exact").get<double>(), 0.4 * k.at("smoother").at("train_error_bound").get<double>());
  EXPECT_NEAR(k.at("final_position").get<double>(), 0.01, 1e-15);
  const json both =
      run_json({"move", "--freq",   "40", "--zeta",     "0.1",       "--distance",      "0.01", "--speed",
                "0.2",  "--accel",  "5",  "--smoother", "smooth_zv", "--smoother-freq", "50",   "--smoother-cells",
                "16",   "--shaper", "zv", "--json"});
  EXPECT_EQ(both.at("shaper").at("type"), "zv");
  EXPECT_EQ(both.at("smoother").at("impulses").get<int>(), 32);
  EXPECT_EQ(both.at("smoother").at("freq").get<double>(), 50.0);

  const std::vector<std::pair<std::vector<std::string>, std::string>> bad{
      {{"move", "--freq", "0.4", "--distance", "1", "--speed", "1", "--accel", "1", "--jerk", "0"}, "--jerk"},
      {{"move", "--freq", "0.4", "--distance", "1", "--speed", "1", "--jerk", "2"}, "--accel"},
      {{"move", "--freq", "0.4", "--distance", "1", "--speed", "1", "--smoother", "zv"}, "--smoother"},
      {{"move", "--freq", "0.4", "--distance", "1", "--speed", "1", "--smoother-freq", "2"}, "--smoother"},
      {{"move", "--freq", "0.4", "--distance", "1", "--speed", "1", "--smoother", "smooth_ei", "--smoother-freq", "0"},
       "--smoother-freq"},
      {{"move", "--freq", "0.4", "--distance", "1", "--speed", "1", "--smoother", "smooth_ei", "--smoother-cells", "0"},
       "--smoother-cells"},
      {{"move", "--freq", "0.4", "--distance", "1", "--speed", "1", "--accel", "1", "--jerk", "1e13"},
       "--jerk 10000000000000 makes jerk phases of 1e-13 s"},
      {{"move", "--freq", "0.4", "--distance", "1", "--speed", "1", "--smoother", "smooth_ei", "--smoother-cells",
        "32000"},
       "--smoother-cells 32000 with 1 impulses of the shaper needs"},
  };
  for (const auto& [args, needle] : bad) expect_usage_error(args, needle);
}

TEST_F(Cli, CraneLogAndShapedTraceAreThePartsOfYourMachinesProcedure) {
  const std::string log = path("log.csv");
  const json l = run_json({"crane", "--experiment", "log", "--holds", "3", "--seed", "2", "--out", log, "--json"});
  const Table t = read_table(log);
  EXPECT_EQ(t.header, "t,command,velocity,sway");
  EXPECT_EQ(l.at("rows").get<std::size_t>(), t.rows.size());
  const json id = run_json({"identify", "--in", log, "--column", "sway", "--command-column", "command", "--json"});
  const double f = std::sqrt(9.80665 / 5.0) / (2 * pi);   // the default 5 m cable, standard gravity
  EXPECT_NEAR(id.at("freq").get<double>(), f, 2e-3 * f);  // the nonlinear pendulum's swing lowers it slightly
  const std::string trace = path("trace.csv");
  const json none = run_json({"crane", "--experiment", "trace", "--impulses", "0:1", "--out", trace, "--json"});
  const json zv = run_json({"crane", "--experiment", "trace", "--inverse", "0.075", "--out", trace, "--json"});
  EXPECT_LT(zv.at("residual_m").get<double>(), 0.01 * none.at("residual_m").get<double>());  // d = H/4, d_m = d
  expect_usage_error({"crane", "--experiment", "deadzone", "--impulses", "0:1"},
                     "--impulses 0:1 is not used by --experiment deadzone (only by trace)");
  expect_usage_error({"crane", "--experiment", "deadzone", "--inverse", "0.1"},
                     "--inverse 0.1 is not used by --experiment deadzone (only by trace)");
  expect_usage_error({"crane", "--experiment", "log"}, "--out");
}

// posicast export: the text on stdout, or written atomically to --out; refusals exit 2 naming the option.
TEST_F(Cli, ExportWritesTheTextOrTheFileAndRefusesWhatAFormatCannotTake) {
  const std::vector<std::string> header = {"export", "--format", "c-header", "--freq", "0.25", "--zeta",
                                           "0.01",   "--dt",     "0.001",    "--name", "crane"};
  const Result text = run(header);
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("static inline double crane_step(crane_state *s, double u)"), std::string::npos);
  std::vector<std::string> to_file = header;
  to_file.insert(to_file.end(), {"--out", path("crane.h")});
  const Result written = run(to_file);
  ASSERT_EQ(written.code, 0) << written.err;
  std::stringstream written_text;
  written_text << std::ifstream(path("crane.h")).rdbuf();
  EXPECT_EQ(written_text.str(), text.out);
  EXPECT_EQ(listing(), (std::set<std::string>{"crane.h"}));  // no temporary left
  const json j = run_json(
      {"export", "--format", "klipper", "--shaper", "mzv", "--freq", "45", "--zeta", "0.1", "--axis", "y", "--json"});
  EXPECT_EQ(j["format"], "klipper");
  EXPECT_NE(j["text"].get<std::string>().find("shaper_type_y: mzv\nshaper_freq_y: 45.0\ndamping_ratio_y: 0.1\n"),
            std::string::npos);

  expect_usage_error({"export", "--format", "klipper", "--shaper", "si", "--band", "0.8:1.2", "--freq", "40"},
                     "--format klipper: Klipper has no si shaper (it has zv, mzv, zvd, ei, 2hump_ei, 3hump_ei); "
                     "--format c-header, rrf, st or json takes it");
  expect_usage_error({"export", "--format", "marlin", "--freq", "40", "--freq", "60"},
                     "--format marlin: Marlin designs "
                     "one mode per axis");
  expect_usage_error({"export", "--format", "c-header", "--freq", "1"}, "--dt is required by --format c-header");
  expect_usage_error({"export", "--format", "rrf", "--freq", "40", "--dt", "0.001"},
                     "--dt is not used by --format rrf");
  expect_usage_error({"export", "--format", "st", "--freq", "1", "--dt", "0.01", "--name", "1x"}, "--name must be");
  expect_usage_error({"export", "--format", "json", "--freq", "1", "--axis", "y"},
                     "--axis is not used by --format json");
  expect_usage_error({"export", "--format", "yaml", "--freq", "1"}, "--format");
  // a refusal leaves a named file as it was; an --out in no folder is an error, not a crash
  const std::string kept = file("kept.h", "mine\n");
  expect_usage_error({"export", "--format", "klipper", "--shaper", "um_zv", "--freq", "40", "--out", kept}, "um_zv");
  std::stringstream still;
  still << std::ifstream(kept).rdbuf();
  EXPECT_EQ(still.str(), "mine\n");
  expect_usage_error({"export", "--format", "json", "--freq", "1", "--out", path("no/such/dir/x.json")}, "no/such/dir");

  // The scheduled shaper: --freq-range instead of --freq, the generator's header of the family at
  // wn = 1 rad/s (tests/io/test_export_tracking.cpp compiles it against the stream).
  const Result tracking = run({"export", "--format", "c-header", "--freq-range", "0.14:0.29", "--zeta", "0.01", "--dt",
                               "0.01", "--name", "hoist", "--tracking-amplitudes", "design"});
  ASSERT_EQ(tracking.code, 0) << tracking.err;
  EXPECT_NE(tracking.out.find("static inline double hoist_step(hoist_state *s, double u, double freq_hz)"),
            std::string::npos);
  EXPECT_NE(tracking.out.find("the tracking zv, zeta 0.01 shaper, following the mode from 0.14 to 0.29 Hz"),
            std::string::npos);
  expect_usage_error({"export", "--format", "st", "--freq-range", "0.1:0.2", "--dt", "0.01"},
                     "--freq-range: the scheduled shaper exports as c-header only, not st");
  expect_usage_error({"export", "--format", "c-header", "--freq-range", "0.1:0.2", "--freq", "1", "--dt", "0.01"},
                     "--freq excludes --freq-range");
  expect_usage_error({"export", "--format", "c-header", "--freq-range", "0.2:60", "--dt", "0.01"},
                     "--freq-range 0.2:60: its highest frequency is not below the Nyquist frequency");
  expect_usage_error(
      {"export", "--format", "c-header", "--freq", "1", "--dt", "0.01", "--tracking-amplitudes", "position"},
      "--tracking-amplitudes requires --freq-range");
}
