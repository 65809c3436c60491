// End-to-end tests of `posicast identify` and `posicast identify-drive` (POSICAST_EXE): logs made
// here from first principles (a pendulum on a trolley integrated by RK4, a drive of dead-zone and
// per-sample rate clamp), the binary's numbers against their truth, and its refusals of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "cli_support.hpp"

namespace {

using namespace cli_test;

struct Crane {
  double length = 4.0, zeta = 0.01, g = 9.81;
};

// One RK4 step h of theta'' + 2 zeta wn theta' + wn^2 theta = -a/L, the trolley's acceleration a
// held over it.
void swing_step(double& th, double& om, double a, const Crane& c, double zeta, double wn, double h) {
  const auto f = [&](double x, double w) { return -2.0 * zeta * wn * w - wn * wn * x - a / c.length; };
  const double k1x = om, k1w = f(th, om);
  const double k2x = om + 0.5 * h * k1w, k2w = f(th + 0.5 * h * k1x, om + 0.5 * h * k1w);
  const double k3x = om + 0.5 * h * k2w, k3w = f(th + 0.5 * h * k2x, om + 0.5 * h * k2w);
  const double k4x = om + h * k3w, k4w = f(th + h * k3x, om + h * k3w);
  th += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
  om += h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
}

// t,cmd,sway at 100 Hz: the trolley's velocity command steps to 0.5 m/s at 1 s and back to 0 at
// 6 s through a 1 m/s^2 ramp; the sway L theta of theta'' + 2 zeta wn theta' + wn^2 theta = -a/L,
// RK4 at 1 ms; 2 mm of camera noise and a drift of 0.1 mm/s. `growth` flips the damping's sign.
std::string crane_log(const Crane& c, double seconds, std::uint64_t seed, double zeta_sign = 1.0) {
  const double wn = std::sqrt(c.g / c.length), h = 1e-3;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  double v = 0.0, th = 0.0, om = 0.0;
  std::string s = "t,cmd,sway\n";
  const auto steps = static_cast<long>(seconds / h);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    const double cmd = t >= 1.0 && t < 6.0 ? 0.5 : 0.0;
    if (k % 10 == 0) s += num(t) + "," + num(cmd) + "," + num(c.length * th + noise(rng) + 1e-4 * t) + "\n";
    const double a = std::clamp((cmd - v) / h, -1.0, 1.0);  // the ramp's acceleration over this step
    v += a * h;
    swing_step(th, om, a, c, zeta_sign * c.zeta, wn, h);
  }
  return s;
}

// t,cmd,v at fs Hz: held commands through v = rate-clamped(sgn(u) max(|u| - d, 0)), noise 0.005.
std::string drive_log(double d, double rate, double fs, std::uint64_t seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> command(-1.0, 1.0), hold(1.0, 4.0);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::string s = "t,cmd,v\n";
  double v = 0.0;
  long k = 0;
  for (int h = 0; h < 25; ++h) {
    const double u = h == 0 ? 0.0 : scale * command(rng);
    const double target = u > d ? u - d : (u < -d ? u + d : 0.0);
    for (long i = 0, n = static_cast<long>(hold(rng) * fs); i < n; ++i, ++k) {
      v = std::clamp(target, v - rate / fs, v + rate / fs);
      s += num(static_cast<double>(k) / fs) + "," + num(u) + "," + num(v + noise(rng)) + "\n";
    }
  }
  return s;
}

// t,cmd,velocity,sway at 100 Hz while the trolley keeps moving: a new command in [-0.5, 0.5] m/s
// every 2 to 5 s, reached at 1 m/s^2; the sway as in crane_log (2 mm noise), never a free decay.
std::string moving_crane_log(const Crane& c, double seconds, std::uint64_t seed) {
  const double wn = std::sqrt(c.g / c.length), h = 1e-3;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> level(-0.5, 0.5), hold(2.0, 5.0);
  double v = 0.0, th = 0.0, om = 0.0, cmd = 0.0, next = 0.0;
  std::string s = "t,cmd,velocity,sway\n";
  for (long k = 0; k <= static_cast<long>(seconds / h); ++k) {
    const double t = static_cast<double>(k) * h;
    if (t >= next) cmd = level(rng), next = t + hold(rng);
    if (k % 10 == 0) s += num(t) + "," + num(cmd) + "," + num(v) + "," + num(c.length * th + noise(rng)) + "\n";
    const double a = std::clamp((cmd - v) / h, -1.0, 1.0);
    v += a * h;
    swing_step(th, om, a, c, c.zeta, wn, h);
  }
  return s;
}

TEST_F(Cli, IdentifyTheSwayOfAMovingCraneFromItsTrolleysVelocity) {
  const Crane c;
  const std::string log = file("moving.csv", moving_crane_log(c, 90.0, 4));
  const json j = run_json({"identify", "--in", log, "--column", "sway", "--input-column", "velocity", "--json"});
  const double f = std::sqrt(c.g / c.length) / (2 * pi);
  EXPECT_EQ(j.at("method"), "forced");
  EXPECT_EQ(j.at("input"), "velocity");
  EXPECT_EQ(j.at("input_kind"), "velocity");
  EXPECT_NEAR(j.at("freq").get<double>(), f, 5.0 * j.at("freq_sigma").get<double>());
  EXPECT_NEAR(j.at("zeta").get<double>(), c.zeta, 5.0 * j.at("zeta_sigma").get<double>());
  EXPECT_NEAR(j.at("gain").get<double>(), -1.0, 5.0 * j.at("gain_sigma").get<double>());  // y = L theta: -L/L
  EXPECT_LT(j.at("gain_sigma").get<double>(), 0.01);
  EXPECT_EQ(j.at("noise").at("model"), "white");
  EXPECT_TRUE(j.at("warnings").empty()) << j.at("warnings").dump();
  EXPECT_NEAR(j.at("residual_rms").get<double>(), 0.002, 2e-4);
  // The same log as a free decay: refused, or answered with a warning; never a quiet wrong answer.
  const Result free = run({"identify", "--in", log, "--column", "sway", "--json"});
  if (free.code == 0) {
    const json k = json::parse(free.out);
    const bool inside = std::abs(k.at("freq").get<double>() - f) <= 2.0 * k.at("freq_sigma").get<double>() &&
                        std::abs(k.at("zeta").get<double>() - c.zeta) <= 2.0 * k.at("zeta_sigma").get<double>();
    EXPECT_TRUE(inside || !k.at("warnings").empty()) << free.out;
  } else {
    EXPECT_EQ(free.code, 2) << free.err;
  }
  const Result text = run({"identify", "--in", log, "--column", "sway", "--input-column", "velocity"});
  EXPECT_NE(text.out.find("forced by velocity (velocity)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(", gain -"), std::string::npos) << text.out;
  // Refusals: with --command-column; an unknown --input; --input without a column; an input that
  // does not move.
  expect_usage_error(
      {"identify", "--in", log, "--column", "sway", "--input-column", "velocity", "--command-column", "cmd"},
      "--command-column");
  expect_usage_error({"identify", "--in", log, "--column", "sway", "--input-column", "velocity", "--input", "jerk"},
                     "--input");
  expect_usage_error({"identify", "--in", log, "--column", "sway", "--input", "position"}, "--input-column");
  const std::string still = file(
      "still.csv", "t,u,y\n" + [] {
        std::string rows;
        for (int k = 0; k < 500; ++k)
          rows += num(k / 50.0) + ",0.2," + num(std::cos(k / 5.0) * std::exp(-k / 400.0)) + "\n";
        return rows;
      }());
  expect_usage_error({"identify", "--in", still, "--column", "y", "--input-column", "u"}, "does not move");
}

TEST_F(Cli, IdentifyACraneLogAfterItsLastCommand) {
  const Crane c;
  const std::string log = file("crane.csv", crane_log(c, 60.0, 1));
  const json j = run_json({"identify", "--in", log, "--column", "sway", "--command-column", "cmd", "--json"});
  const double f = std::sqrt(c.g / c.length) / (2 * pi);
  // The free decay starts 1 s (--settle) after the command's last change at 6 s.
  EXPECT_NEAR(j.at("from").get<double>(), 7.0, 1e-9);
  EXPECT_EQ(j.at("samples").get<int>(), 5301);
  // Within 5 stated sigmas (each is ~1e-5 relative: 5300 samples of 2 mm noise on 0.4 m).
  EXPECT_NEAR(j.at("freq").get<double>(), f, 5.0 * j.at("freq_sigma").get<double>());
  EXPECT_LT(j.at("freq_sigma").get<double>(), 1e-5 * f);
  EXPECT_NEAR(j.at("zeta").get<double>(), c.zeta, 5.0 * j.at("zeta_sigma").get<double>());
  EXPECT_NEAR(j.at("drift").get<double>(), 1e-4, 5e-6);
  EXPECT_NEAR(j.at("residual_rms").get<double>(), 0.002, 1e-4);
  ASSERT_EQ(j.at("modes").size(), 1u);
  EXPECT_EQ(j["modes"][0].at("freq"), j.at("freq"));
  const Result text = run({"identify", "--in", log, "--column", "sway", "--command-column", "cmd"});
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("freq 0.2492"), std::string::npos) << text.out;
  // An explicit window, the default columns (t, then cmd: no oscillation there).
  const json w = run_json({"identify", "--in", log, "--column", "sway", "--from", "10", "--to", "40", "--json"});
  EXPECT_EQ(w.at("samples").get<int>(), 3001);
  EXPECT_NEAR(w.at("freq").get<double>(), f, 5.0 * w.at("freq_sigma").get<double>());
  expect_usage_error({"identify", "--in", log, "--from", "10"}, "no oscillation");
}

TEST_F(Cli, IdentifyRefusesBadInput) {
  const std::string log = file("crane.csv", crane_log(Crane{}, 60.0, 2));
  expect_usage_error({"identify", "--in", log, "--column", "sway", "--from", "20", "--to", "20"},
                     "--from 20 is not below --to 20");
  expect_usage_error({"identify", "--in", log, "--column", "sway", "--from", "20", "--to", "20.1"},
                     log + ": too short: 11 samples");
  expect_usage_error({"identify", "--in", log, "--column", "sway", "--modes", "4"}, "--modes");
  expect_usage_error({"identify", "--in", log, "--column", "nope"}, "nope");
  expect_usage_error({"identify", "--in", path("missing.csv")}, "missing.csv");
  expect_usage_error({"identify", "--in", log, "--column", "sway", "--command-column", "cmd", "--settle", "100"},
                     "no free decay is left");
  const std::string growth = file("growth.csv", crane_log(Crane{}, 30.0, 3, -1.0));
  expect_usage_error({"identify", "--in", growth, "--column", "sway", "--command-column", "cmd"},
                     "growth instead of decay");
  std::string noise = "t,y\n";
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) noise += num(k / 100.0) + "," + num(n(rng)) + "\n";
  expect_usage_error({"identify", "--in", file("noise.csv", noise)}, "no significant oscillation");
  expect_usage_error({"identify", "--in", file("bad.csv", "t,y\n0,1\n0.1,x\n")}, "bad.csv:3");
  const Result r = run({"identify", "--in", file("noise2.csv", noise), "--json"});
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
}

TEST_F(Cli, IdentifyDriveFromACommandAndVelocityLog) {
  const std::string log = file("drive.csv", drive_log(0.15, 2.0, 200.0, 5));
  const json j = run_json({"identify-drive", "--in", log, "--json"});
  EXPECT_NEAR(j.at("deadzone").get<double>(), 0.15, 5.0 * j.at("deadzone_sigma").get<double>());
  EXPECT_NEAR(j.at("deadzone_positive").get<double>(), 0.15, 5.0 * j.at("deadzone_positive_sigma").get<double>());
  EXPECT_NEAR(j.at("deadzone_negative").get<double>(), 0.15, 5.0 * j.at("deadzone_negative_sigma").get<double>());
  EXPECT_FALSE(j.at("asymmetric").get<bool>());
  EXPECT_NEAR(j.at("rate_limit").get<double>(), 2.0, 5.0 * j.at("rate_limit_sigma").get<double>());
  EXPECT_LT(j.at("rate_limit_sigma").get<double>(), 0.02);
  EXPECT_NEAR(j.at("noise").get<double>(), 0.005, 5e-4);
  // Named columns of a wider log, in another order.
  std::string wide = "v,extra,cmd,time\n";
  std::stringstream in(drive_log(0.15, 2.0, 200.0, 5));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.rfind(',');
    wide += line.substr(b + 1) + ",7," + line.substr(a + 1, b - a - 1) + "," + line.substr(0, a) + "\n";
  }
  const json w = run_json({"identify-drive", "--in", file("wide.csv", wide), "--time-column", "time",
                           "--command-column", "cmd", "--velocity-column", "v", "--json"});
  EXPECT_EQ(w.at("deadzone"), j.at("deadzone"));
  EXPECT_EQ(w.at("rate_limit"), j.at("rate_limit"));
  const Result text = run({"identify-drive", "--in", log});
  EXPECT_NE(text.out.find("rate limit 2"), std::string::npos) << text.out;
}

// The comma log as a European PLC (';', decimal commas, quoted names) or a tab-separated logger writes it.
std::string in_dialect(std::string text, char delimiter, char decimal, bool quoted_header = false) {
  for (char& c : text) c = c == ',' ? delimiter : c == '.' ? decimal : c;
  if (quoted_header)
    text = "\"t\"" + std::string(1, delimiter) + "\"cmd\"" + std::string(1, delimiter) + "\"sway\"" +
           text.substr(text.find('\n'));
  return text;
}

TEST_F(Cli, IdentifyReadsSemicolonAndTabLogsAsTheCommaLog) {
  const std::string comma = crane_log(Crane{}, 30.0, 7);
  const std::vector<std::string> args{"--column", "sway", "--command-column", "cmd", "--json"};
  const auto identify = [&](const std::string& log, std::vector<std::string> more = {}) {
    std::vector<std::string> a{"identify", "--in", log};
    a.insert(a.end(), args.begin(), args.end());
    a.insert(a.end(), more.begin(), more.end());
    return run(a);
  };
  const Result want = identify(file("comma.csv", comma));
  ASSERT_EQ(want.code, 0) << want.err;
  const std::string plc = file("plc.csv", in_dialect(comma, ';', ',', true));
  const std::string tab = file("tab.csv", in_dialect(comma, '\t', '.'));
  EXPECT_EQ(identify(plc).out, want.out);
  EXPECT_EQ(identify(tab).out, want.out);
  EXPECT_EQ(identify(plc, {"--delimiter", "semicolon", "--decimal", "comma"}).out, want.out);
  EXPECT_EQ(identify(tab, {"--delimiter", "tab"}).out, want.out);
  expect_usage_error(
      {"identify", "--in", plc, "--decimal", "point"},
      "posicast: error: " + plc +
          ":3:1: expected a finite number for the time t, got '0,01' (the decimal mark is forced to '.')");
  expect_usage_error(
      {"identify", "--in", tab, "--delimiter", "semicolon"},
      "posicast: error: " + tab + ":1:1: expected the header's fields separated by ';' (forced), got 't?cmd?sway'");
  expect_usage_error({"identify", "--in", tab, "--delimiter", "colon"}, "--delimiter");
  expect_usage_error({"identify-drive", "--in", tab, "--delimiter", "comma"},
                     tab + ":1:1: expected the header's fields separated by ','");
  const std::string drive = drive_log(0.15, 2.0, 200.0, 5);
  EXPECT_EQ(run({"identify-drive", "--in", file("d.csv", in_dialect(drive, ';', ',')), "--json"}).out,
            run({"identify-drive", "--in", file("d0.csv", drive), "--json"}).out);
}

// The log with its times t0 + t: a logger's Unix timestamps.
std::string at_epoch(const std::string& log, double t0) {
  std::stringstream in(log);
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    out += num(t0 + std::stod(line.substr(0, comma))) + line.substr(comma) + "\n";
  }
  return out;
}

TEST_F(Cli, IdentifyAnEpochLogReportsTimesFromItsStart) {
  const double t0 = 1766539983.25;  // 2025-12-24T01:33:03.250Z
  const std::string plain = crane_log(Crane{}, 30.0, 8);
  const std::string epoch = file("epoch.csv", at_epoch(plain, t0));
  const Result text = run({"identify", "--in", epoch, "--column", "sway", "--from", "+10", "--to", "+20"});
  EXPECT_NE(text.out.find("window 10 to 20 s from the log's start at 2025-12-24T01:33:03.250Z (1001 samples)"),
            std::string::npos)
      << text.out;
  const json j = run_json({"identify", "--in", epoch, "--column", "sway", "--from", "+10", "--to", "+20", "--json"});
  EXPECT_EQ(j.at("start_epoch").get<double>(), t0);
  EXPECT_NEAR(j.at("from_start").get<double>(), 10.0, 1e-6);
  EXPECT_NEAR(j.at("to_start").get<double>(), 20.0, 1e-6);
  EXPECT_NEAR(j.at("from").get<double>(), t0 + 10.0, 1e-6);  // "from"/"to" stay as in the time column
  // The same window by absolute epoch seconds, and of the log without the offset: the same fit.
  const json abs = run_json(
      {"identify", "--in", epoch, "--column", "sway", "--from", num(t0 + 10.0), "--to", num(t0 + 20.0), "--json"});
  EXPECT_EQ(abs.at("samples"), j.at("samples"));
  EXPECT_EQ(abs.at("freq"), j.at("freq"));
  const json p = run_json(
      {"identify", "--in", file("plain.csv", plain), "--column", "sway", "--from", "+10", "--to", "+20", "--json"});
  EXPECT_EQ(p.at("samples"), j.at("samples"));
  EXPECT_NEAR(p.at("freq").get<double>(), j.at("freq").get<double>(), 1e-6 * p.at("freq").get<double>());
  EXPECT_FALSE(p.contains("start_epoch"));
  EXPECT_EQ(p.at("from").get<double>(), 10.0);
  expect_usage_error({"identify", "--in", epoch, "--from", "+-5"},
                     "posicast: error: --from: expected a finite number, or +S (seconds after the log's start), got "
                     "'+-5'");
  expect_usage_error({"identify", "--in", epoch, "--column", "sway", "--from", "+20", "--to", num(t0 + 20.0)},
                     "posicast: error: --from +20 is not below --to 1766540003.25");
}

TEST_F(Cli, IdentifyScalesTheSignalAndStatesItsUnit) {
  const std::string log = file("crane.csv", crane_log(Crane{}, 30.0, 9));
  const std::vector<std::string> base{"identify", "--in", log, "--column", "sway", "--command-column", "cmd"};
  const auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), base.begin(), base.end());
    return more;
  };
  const json m = run_json(with({"--json"}));
  EXPECT_FALSE(m.contains("scale"));  // as Python's identify()
  EXPECT_TRUE(run_json(with({"--scale", "2", "--json"})).at("unit").is_null());
  const json mm = run_json(with({"--scale", "1000", "--unit", "mm", "--json"}));
  EXPECT_EQ(mm.at("scale").get<double>(), 1000.0);
  EXPECT_EQ(mm.at("unit").get<std::string>(), "mm");
  EXPECT_NEAR(mm.at("amplitude").get<double>(), 1000.0 * m.at("amplitude").get<double>(),
              1e-9 * mm.at("amplitude").get<double>());
  EXPECT_NEAR(mm.at("freq").get<double>(), m.at("freq").get<double>(), 1e-9 * m.at("freq").get<double>());
  EXPECT_NEAR(mm.at("zeta").get<double>(), m.at("zeta").get<double>(), 1e-7 * m.at("zeta").get<double>());
  const Result text = run(with({"--scale", "1000", "--unit", "mm"}));
  EXPECT_NE(text.out.find(" mm\n"), std::string::npos) << text.out;
  expect_usage_error(with({"--scale", "0"}), "posicast: error: --scale: must be a finite number > 0, got 0");
  const std::string big = file("big.csv", "t,y\n0,1\n0.1,100\n");
  expect_usage_error({"identify", "--in", big, "--scale", "1e307"},
                     "posicast: error: " + big + ": --scale 1e+307 takes a value of y past the largest double");
}

TEST_F(Cli, IdentifyDriveRefusesLogsWithoutInformation) {
  expect_usage_error({"identify-drive", "--in", file("inside.csv", drive_log(1.5, 2.0, 100.0, 6))},
                     "inside.csv: the velocity never leaves the dead-zone");
  expect_usage_error({"identify-drive", "--in", file("instant.csv", drive_log(0.1, 1e5, 100.0, 6))},
                     "instant.csv: no transition is rate-limited");
  expect_usage_error({"identify-drive", "--in", file("short.csv", "t,c,v\n0,0,0\n0.1,1,1\n")}, "too short");
  expect_usage_error({"identify-drive", "--in", file("two.csv", "t,c\n0,0\n")}, "two.csv");
  expect_usage_error({"identify-drive", "--velocity-column", "v"}, "--in");
}

}  // namespace
