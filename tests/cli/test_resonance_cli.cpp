// posicast excite and posicast resonance end to end: a virtual printer axis of two modes (42 and
// 61 Hz, the issue's) swept as Klipper sweeps, analysed from its raw CSV; and the refusals, each
// exit 2 with one line naming the option or the file and the numbers.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_support.hpp"

using namespace cli_test;

namespace {

std::string virtual_log(const std::vector<std::string>& extra = {}) {
  const std::string path = (fs::temp_directory_path() / unique_name("posicast-raw")).string() + ".csv";
  std::vector<std::string> args{"excite",      "--out",   path,  "--response", "42:0.05:1", "--response",
                                "61:0.04:0.5", "--noise", "200", "--seed",     "3"};
  args.insert(args.end(), extra.begin(), extra.end());
  EXPECT_EQ(run(args).code, 0);
  return path;
}

TEST(ResonanceCli, TwoModesAndTheRecommendation) {
  const std::string log = virtual_log();
  const std::string psd = log + ".psd.csv";
  const json j = run_json({"resonance", "--in", log, "--json", "--psd-out", psd});
  ASSERT_EQ(j["modes"].size(), 2u);
  // Truth 42 and 61 Hz, zeta 0.05 and 0.04: within 3 sigma (plus 0.02 Hz, 0.001 of modelling).
  EXPECT_NEAR(j["modes"][0]["freq"].get<double>(), 42.0, 3.0 * j["modes"][0]["freq_sigma"].get<double>() + 0.02);
  EXPECT_NEAR(j["modes"][1]["freq"].get<double>(), 61.0, 3.0 * j["modes"][1]["freq_sigma"].get<double>() + 0.02);
  EXPECT_NEAR(j["modes"][0]["zeta"].get<double>(), 0.05, 3.0 * j["modes"][0]["zeta_sigma"].get<double>() + 0.001);
  EXPECT_NEAR(j["modes"][1]["zeta"].get<double>(), 0.04, 3.0 * j["modes"][1]["zeta_sigma"].get<double>() + 0.001);
  EXPECT_EQ(j["method"], "resonance");
  EXPECT_EQ(j["warnings"].size(), 0u);
  EXPECT_EQ(j["candidates"].size(), 6u);
  const json& rec = j["recommended"];
  EXPECT_LT(rec["vibration"].get<double>(), 0.05);
  // smoothing and max_accel of the recommended impulses, recomputed here from Klipper's definition.
  double sum = 0.0, ts = 0.0, o90 = 0.0, o180 = 0.0;
  for (const auto& i : rec["impulses"]) sum += i["a"].get<double>(), ts += i["a"].get<double>() * i["t"].get<double>();
  ts /= sum;
  for (const auto& i : rec["impulses"]) {
    const double a = i["a"].get<double>(), d = i["t"].get<double>() - ts;
    if (d >= 0) o90 += a * (5.0 + 2500.0 * d) * d;
    o180 += a * 2500.0 * d * d;
  }
  EXPECT_NEAR(rec["smoothing"].get<double>(), std::max(o90 * std::sqrt(2.0) / sum, o180 / sum), 1e-12);
  std::ifstream in(psd);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "freq,psd_x,psd_y,psd_z,psd_sum,fitted");
  fs::remove(log);
  fs::remove(psd);
}

TEST(ResonanceCli, ExcitationFromALoggedCommandColumn) {
  // The commanded acceleration logged beside the axes: E(f) from its spectrum, so that the sweep's
  // --rate and --accel-per-hz no longer matter (given wrong here on purpose).
  const std::string log = virtual_log({"--log-command"});
  const json j = run_json(
      {"resonance", "--in", log, "--command-column", "command", "--rate", "3", "--accel-per-hz", "1", "--json"});
  ASSERT_EQ(j["modes"].size(), 2u);
  EXPECT_EQ(j["excitation"], "command");
  EXPECT_NEAR(j["modes"][0]["freq"].get<double>(), 42.0, 3.0 * j["modes"][0]["freq_sigma"].get<double>() + 0.02);
  EXPECT_NEAR(j["modes"][1]["freq"].get<double>(), 61.0, 3.0 * j["modes"][1]["freq_sigma"].get<double>() + 0.02);
  EXPECT_NEAR(j["modes"][0]["zeta"].get<double>(), 0.05, 3.0 * j["modes"][0]["zeta_sigma"].get<double>() + 0.001);
  EXPECT_NEAR(j["modes"][1]["zeta"].get<double>(), 0.04, 3.0 * j["modes"][1]["zeta_sigma"].get<double>() + 0.001);
  fs::remove(log);
}

TEST(ResonanceCli, ATapTestIsRefusedNotAnsweredWrongly) {
  // A 4 ms tap logged with its command: the Welch spectrum of a transient is not the model's; the
  // fit degenerates (zeta -> 0) and must say so rather than print it.
  const std::string tap = (fs::temp_directory_path() / unique_name("posicast-tap")).string() + ".csv";
  ASSERT_EQ(run({"excite", "--out", tap, "--pulse", "0.004", "--accel", "3000", "--duration", "3", "--response",
                 "42:0.05:1", "--response", "61:0.04:0.5", "--noise", "5", "--log-command"})
                .code,
            0);
  const Result r = run({"resonance", "--in", tap, "--command-column", "command", "--sweep", "20:120", "--column",
                        "accel_x", "--segment", "0.25"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find("the fit is degenerate"), std::string::npos) << r.err;
  // Without the command, read as Klipper's default sweep (130 s): refused by its length, pointing
  // to identify, which fits the ring-down after the tap (0.004 s) as a free decay.
  const Result as_sweep = run({"resonance", "--in", tap, "--column", "accel_x"});
  EXPECT_EQ(as_sweep.code, 2) << as_sweep.out;
  EXPECT_NE(as_sweep.err.find("the log lasts 3 s, but the sweep 5:135 Hz at 1 Hz/s takes 130 s"), std::string::npos)
      << as_sweep.err;
  EXPECT_NE(as_sweep.err.find("posicast identify"), std::string::npos) << as_sweep.err;
  const Result ring = run({"identify", "--in", tap, "--column", "accel_x", "--from", "0.05", "--modes", "2", "--json"});
  ASSERT_EQ(ring.code, 0) << ring.err;
  const json modes = json::parse(ring.out)["modes"];
  for (int k = 0; k < 2; ++k) {
    const double f = k == 0 ? 42.0 : 61.0, zeta = k == 0 ? 0.05 : 0.04;
    EXPECT_NEAR(modes[k]["freq"].get<double>(), f, 5.0 * modes[k]["freq_sigma"].get<double>()) << k;
    EXPECT_NEAR(modes[k]["zeta"].get<double>(), zeta, 5.0 * modes[k]["zeta_sigma"].get<double>()) << k;
  }
  fs::remove(tap);
}

TEST(ResonanceCli, Refusals) {
  const std::string log = virtual_log({"--sweep", "20:100", "--rate", "5"});
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases{
      {{"resonance", "--in", log, "--sweep", "20:1700", "--rate", "5"}, "Nyquist frequency 1600 Hz"},
      {{"resonance", "--in", log, "--sweep", "2:100", "--rate", "5"}, "below the log's frequency resolution"},
      {{"resonance", "--in", log, "--sweep", "20:100", "--rate", "0"}, "--rate"},
      {{"excite", "--out", "-", "--sweep", "5:4"}, "--sweep"},
      {{"excite", "--out", "-", "--response", "42"}, "--response 42: expected F:ZETA"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << describe(c.args);
    EXPECT_NE(r.err.find(c.says), std::string::npos) << describe(c.args) << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // Noise alone: no response above it.
  const std::string quiet = (fs::temp_directory_path() / unique_name("posicast-quiet")).string() + ".csv";
  ASSERT_EQ(run({"excite", "--out", quiet, "--sweep", "20:100", "--rate", "5", "--response", "42:0.05:1e-6", "--noise",
                 "100"})
                .code,
            0);
  const Result r = run({"resonance", "--in", quiet, "--sweep", "20:100", "--rate", "5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(quiet + ": no response above the noise"), std::string::npos) << r.err;
  // Too short a log.
  const Result s = run({"resonance", "--in", log, "--segment", "1000"});
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("too short a log"), std::string::npos) << s.err;
  fs::remove(log);
  fs::remove(quiet);
}

}  // namespace
