// The binary against hostile paths, signals, huge outputs and odd input (issue 9): each case is a
// reproducer of a defect a break-it run found, run end to end.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <thread>

#include "cli_support.hpp"

namespace {

using namespace cli_test;

mode_t mode_of(const std::string& p) {
  struct stat st {};
  ::lstat(p.c_str(), &st);
  return st.st_mode;
}

class Hostile : public Cli {
 public:
  std::string step_csv() const { return file("step.csv", "t,u\n0,0\n1,1\n2,1\n"); }
  std::vector<std::string> shape_to(const std::string& out) const {
    return {"shape", "--freq", "0.25", "--in", step_csv(), "--out", out};
  }
  bool has_temporaries() const {
    for (const auto& n : listing())
      if (n.find(".tmp") != std::string::npos) return true;
    return false;
  }
};

TEST_F(Hostile, DevicesAreWrittenNotReplaced) {
  EXPECT_EQ(run(shape_to("/dev/null")).code, 0);
  EXPECT_TRUE(S_ISCHR(mode_of("/dev/null")));
}

TEST_F(Hostile, FifosAreStreamedNotReplaced) {
  const std::string fifo = path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string got;
  std::thread reader([&] {
    std::ifstream in(fifo);
    std::stringstream ss;
    ss << in.rdbuf();
    got = ss.str();
  });
  const Result r = run(shape_to(fifo));
  reader.join();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(S_ISFIFO(mode_of(fifo)));
  EXPECT_EQ(got.rfind("t,u\n0,0\n1,0.5\n", 0), 0u) << got;
}

TEST_F(Hostile, SymlinksAreFollowedAndKept) {
  const std::string target = file("target.csv", "old\n");
  ASSERT_EQ(::symlink("target.csv", path("link.csv").c_str()), 0);
  ASSERT_EQ(::symlink("new.csv", path("dangling.csv").c_str()), 0);
  EXPECT_EQ(run(shape_to(path("link.csv"))).code, 0);
  EXPECT_EQ(run(shape_to(path("dangling.csv"))).code, 0);
  EXPECT_TRUE(S_ISLNK(mode_of(path("link.csv"))));
  EXPECT_TRUE(S_ISLNK(mode_of(path("dangling.csv"))));
  for (const auto& p : {target, path("new.csv")}) {
    std::ifstream in(p);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header, "t,u") << p;
  }
  EXPECT_FALSE(has_temporaries());
}

TEST_F(Hostile, ReplacedFilesKeepTheirMode) {
  for (const mode_t m : {mode_t{0444}, mode_t{0640}}) {
    const std::string p = file("kept.csv", "old\n");
    ASSERT_EQ(::chmod(p.c_str(), m), 0);
    EXPECT_EQ(run(shape_to(p)).code, 0);
    EXPECT_EQ(mode_of(p) & 07777, m);
    EXPECT_TRUE(S_ISREG(mode_of(p)));
    fs::remove(p);
  }
}

// An output that names the input (by its name, another spelling of it, or a link to it) is
// refused before anything is written: the log being read stays as it was.
TEST_F(Hostile, AnOutputNeverReplacesItsInput) {
  const std::string in = step_csv(), before = "t,u\n0,0\n1,1\n2,1\n";
  ASSERT_EQ(::symlink("step.csv", path("alias.csv").c_str()), 0);
  const std::string spelled = path("sub") + "/../step.csv";
  fs::create_directory(path("sub"));
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"shape", "--freq", "0.25", "--in", in, "--out", in},
                                             {"shape", "--freq", "0.25", "--in", in, "--out", spelled},
                                             {"simulate", "--freq", "0.25", "--in", in, "--out", path("alias.csv")},
                                             {"sweep", "deadzone", "--freq", "0.25", "--command", in, "--out", in},
                                             {"resonance", "--in", in, "--psd-out", in}}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args[0] << " " << args.back();
    const std::string option = args[0] == "resonance" ? "--psd-out " : "--out ";
    EXPECT_EQ(r.err.rfind("posicast: error: " + option, 0), 0u) << r.err;
    EXPECT_NE(r.err.find("is the input file " + in), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    std::ifstream file(in);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(file), {}), before) << args[0] << " " << args.back();
  }
  EXPECT_EQ(run({"shape", "--freq", "0.25", "--in", in, "--out", path("other.csv")}).code, 0);  // another file: fine
  EXPECT_FALSE(has_temporaries());
}

TEST_F(Hostile, DashIsStandardInputAndOutput) {
  const Result r = run({"shape", "--freq", "0.25", "--in", "-", "--out", "-"}, step_csv());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "t,u\n0,0\n1,0.5\n2,0.5\n3,1\n4,1\n");                  // the data, alone on stdout
  EXPECT_NE(r.err.find("wrote 5 rows to -"), std::string::npos) << r.err;  // the report beside it
  // --K needs the command's H before its first sample: stdin is read once all the same.
  const Result k =
      run({"simulate", "--freq", "0.25", "--K", "8", "--in", "-", "--out", path("k.csv"), "--json"}, step_csv());
  EXPECT_EQ(k.code, 0) << k.err;
}

// Starts a long run, sends `signo` once it is writing (its temporary file exists), and expects
// exit 128 + signo with no file left behind.
void expect_clean_exit_on(int signo, const Hostile& t, const std::string& in, const std::string& out) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl(POSICAST_EXE, POSICAST_EXE, "simulate", "--freq", "0.25", "--in", in.c_str(), "--dt", "0.01", "--tail",
            "1e6", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 1000 && !t.has_temporaries(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(t.has_temporaries()) << "the run never started writing";
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, signo);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "signal " << signo;
  EXPECT_EQ(WEXITSTATUS(status), 128 + signo);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(t.has_temporaries());
}

TEST_F(Hostile, SignalsRemoveTheTemporaryFile) {
  for (int s : {SIGINT, SIGTERM, SIGHUP}) expect_clean_exit_on(s, *this, step_csv(), path("o.csv"));
}

// Runs the binary in a child whose stdout is `stdout_path` and whose file size limit
// is `fsize` bytes (0: none); stderr into `err`. Returns the child's wait status.
int run_limited(const std::vector<std::string>& args, const std::string& err, const char* stdout_path, rlim_t fsize) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int o = ::open(stdout_path, O_WRONLY);
    if (e < 0 || o < 0 || ::dup2(e, 2) < 0 || ::dup2(o, 1) < 0) ::_exit(126);
    if (fsize > 0) {
      const struct rlimit lim { fsize, fsize };
      if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) ::_exit(125);
    }
    std::vector<char*> argv{const_cast<char*>(POSICAST_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(POSICAST_EXE, argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

void expect_one_error_line(int status, const std::string& err_path, const std::string& must_contain) {
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::stringstream ss;
  ss << std::ifstream(err_path).rdbuf();
  const std::string err = ss.str();
  EXPECT_EQ(err.rfind("posicast: error: ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(must_contain), std::string::npos) << err;
}

// Past the file size limit (SIGXFSZ, then EFBIG) and on a full device (ENOSPC): one message,
// exit 2, no temporary file; a report that cannot be written to stdout too.
TEST_F(Hostile, WriteErrorsAndTheFileSizeLimitEndWithOneMessage) {
  const std::string err = path("err.txt");
  const std::vector<std::string> big = {"simulate", "--freq", "0.25", "--in",  step_csv(),   "--dt",
                                        "0.01",     "--tail", "1e4",  "--out", path("f.csv")};
  expect_one_error_line(run_limited(big, err, "/dev/null", 1 << 16), err,
                        "f.csv: write failed: File too large (the file size limit, ulimit -f)");
  EXPECT_FALSE(fs::exists(path("f.csv")));
  EXPECT_FALSE(has_temporaries());
  std::vector<std::string> full = big;
  full.back() = "/dev/full";
  expect_one_error_line(run_limited(full, err, "/dev/null", 0), err,
                        "/dev/full: write failed: No space left on device");
  full.back() = "-";  // the rows to stdout, a full device
  expect_one_error_line(run_limited(full, err, "/dev/full", 0), err, "-: write failed: No space left on device");
  expect_one_error_line(run_limited({"shaper", "--freq", "1"}, err, "/dev/full", 0), err,
                        "cannot write the report to standard output");
  fs::remove(err);
  EXPECT_FALSE(has_temporaries());
}

TEST_F(Hostile, OutputSizeIsBoundedBeforeWriting) {
  const std::string far = file("far.csv", "t,u\n0,0\n1e10,1\n");
  expect_usage_error({"shape", "--freq", "0.25", "--in", far, "--dt", "0.01", "--out", path("o.csv")},
                     "needs 1e+12 rows from t=0, more than --max-rows 1000000000");
  expect_usage_error(
      {"shape", "--freq", "0.25", "--in", step_csv(), "--dt", "0.01", "--max-rows", "100", "--out", path("o.csv")},
      "--max-rows 100");
  expect_usage_error({"simulate", "--freq", "0.25", "--in", step_csv(), "--tail", "1e300", "--out", path("o.csv")},
                     "--tail would need");
  expect_usage_error({"shape", "--freq", "0.25", "--in", step_csv(), "--dt", "5e-324", "--out", path("o.csv")},
                     "below the resolution");
  expect_usage_error({"shape", "--freq", "1e8", "--in", file("tiny.csv", "t,u\n0,0\n1e-13,1\n"), "--dt", "5e-17",
                      "--out", path("o.csv")},
                     "history would exceed 256 MiB");
  expect_usage_error({"shape", "--freq", "0.25", "--in", step_csv(), "--max-rows", "-1", "--out", path("o.csv")},
                     "--max-rows");
  EXPECT_FALSE(fs::exists(path("o.csv")));
  EXPECT_FALSE(has_temporaries());
}

// Issue 23's break-it cases: each refused at once (exit 2, one line naming the option, the size it
// implies and the limit), where they took gigabytes, minutes, or never ended; a limit raised by
// its option lets the same request through.
TEST_F(Hostile, EveryRequestIsBoundedBeforeTheWork) {
  const std::string o = path("o.csv");
  expect_usage_error({"sweep", "fig9a", "--points", "10000", "--out", o},
                     "--points 10000 needs 100000000 rows for fig9a, more than --max-points 1000000");
  expect_usage_error({"sweep", "fig9a", "--points", "4", "--max-points", "15", "--out", o},
                     "--points 4 needs 16 rows for fig9a, more than --max-points 15");
  EXPECT_EQ(
      run_json({"sweep", "fig9a", "--points", "4", "--max-points", "16", "--out", path("ok.csv"), "--json"})["rows"],
      16);
  expect_usage_error({"sweep", "frequency", "--freq", "1", "--points", "5", "--max-points", "4", "--out", o},
                     "--points 5 needs 5 rows, more than --max-points 4");
  expect_usage_error({"sweep", "error_map", "--points", "578", "--out", o}, "needs 1002252 rows for error_map");
  expect_usage_error({"sweep", "fig9", "--points", "100000", "--out", o}, "needs 8600000 rows");
  expect_usage_error({"sensitivity", "--freq", "1", "--points", "10000000"},
                     "--points 10000000 needs 10000000 ratios, more than --max-points 1000000");
  EXPECT_EQ(run_json({"sensitivity", "--freq", "1", "--points", "12", "--max-points", "12", "--json"})["ratio"].size(),
            12u);
  expect_usage_error({"sensitivity", "--freq", "1", "--points", "12", "--max-points", "11"}, "--max-points 11");
  std::vector<std::string> modes{"shaper"};
  for (int i = 1; i <= 24; ++i) modes.insert(modes.end(), {"--freq", num(1.0 + 0.1 * i)});
  expect_usage_error(modes, "--freq 24 times: 24 shapers of zv convolve into 131072 impulses or more");
  std::vector<std::string> design_modes{"predict", "--freq", "1", "--step", "1"};
  for (int i = 1; i <= 22; ++i) design_modes.insert(design_modes.end(), {"--design-freq", num(1.0 + 0.1 * i)});
  expect_usage_error(design_modes, "--design-freq 22 times");
  expect_usage_error({"crane", "--experiment", "hoist", "--dt", "1e-9"},
                     "--dt 1e-09 s over a move of 37 s needs 3.7e+10 controller samples, more than --max-samples");
  expect_usage_error({"crane", "--experiment", "hoist", "--travel", "1e9"}, "--travel 1000000000 m at 0.3 m/s");
  expect_usage_error({"crane", "--experiment", "hoist", "--travel", "1e308"}, "needs over 1e308 controller samples");
  expect_usage_error({"crane", "--experiment", "hoist", "--hoist-start", "1e9"}, "--hoist-start 1000000000 s");
  expect_usage_error({"crane", "--experiment", "hoist", "--hoist-start", "1e308"}, "--hoist-start 1e+308 s");
  expect_usage_error({"crane", "--experiment", "hoist", "--hoist-speed", "1e-300"}, "hoist lasting 1.8e+301 s");
  expect_usage_error({"crane", "--experiment", "hoist", "--dt", "100"}, "--dt 100 s is above pi / wn = 1.74 s");
  expect_usage_error({"crane", "--experiment", "trace", "--K", "1e-6", "--out", o}, "more than --max-samples 2500000");
  expect_usage_error({"crane", "--experiment", "trace", "--impulses", "0:1,1e6:1", "--out", o}, "run of 1e+06 s");
  expect_usage_error({"crane", "--experiment", "trace", "--max-samples", "10", "--out", o}, "--max-samples 10");
  expect_usage_error({"design", "--freq-range", "1e-9:1e9"}, "--freq-range (1e-09:1e+09 Hz) must lie in");
  expect_usage_error({"design", "--freq-range", "1:2", "--max-evaluations", "1000"},
                     "knot terms of R to evaluate (the grids widen with the box's ranges), more than "
                     "--max-evaluations 1000");
  // a sweep's rows x knots against the fixed limit, not the box's --max-evaluations (which it is not)
  std::string knots = "t,u\n";
  for (int i = 0; i < 1500; ++i) knots += num(0.01 * i) + "," + num(i % 2) + "\n";
  expect_usage_error({"sweep", "deadzone", "--freq", "0.25", "--command", file("knots.csv", knots), "--points",
                      "100000", "--to", "0.5", "--out", o},
                     "--points 100000 needs 299700000 evaluations of a command of 2997 knots, more than the limit "
                     "100000000");
  // a box of cable lengths is refused as the lengths given, not as the frequencies they make
  expect_usage_error({"design", "--length-range", "1:50", "--max-evaluations", "1000"},
                     "posicast: error: --length-range 1:50 m needs ");
  const std::string log = file("decay.csv", "t,y\n0,1\n0.1,0.5\n0.2,-0.3\n");
  expect_usage_error({"identify", "--in", log, "--max-rows", "2"},
                     "needs 3 rows or more (a log is read whole), more "
                     "than --max-rows 2");
  expect_usage_error(
      {"identify-drive", "--in", file("drive.csv", "t,u,v\n0,0,0\n0.1,1,0\n0.2,1,0.5\n"), "--max-rows", "2"},
      "needs 3 rows or more (a log is read whole), more than --max-rows 2");
  expect_usage_error({"simulate", "--freq", "1", "--K", "1e-12", "--in", step_csv(), "--out", o},
                     "the default tail of");
  EXPECT_FALSE(fs::exists(o));
  EXPECT_FALSE(has_temporaries());
}

// A move whose shaped pulse or impulses its time scale cannot represent is refused with the reason
// (it exited 0 with "stops at 0.5: error -0.5", or |R| = 1 for a ZV move).
TEST_F(Hostile, MovesTheirTimesCannotResolveAreRefused) {
  expect_usage_error({"move", "--freq", "0.5", "--distance", "1", "--speed", "1e308"},
                     "--speed 1e+308 makes the move's command change within 1e-308 s");
  expect_usage_error({"move", "--freq", "1.5e8", "--distance", "1e10", "--speed", "1"},
                     "--distance 10000000000 at speed 1 makes a move of 1e+10 s, whose times cannot resolve the "
                     "shaper's impulses 3.33e-09 s apart");
  expect_usage_error({"move", "--freq", "1", "--distance", "1", "--speed", "1", "--accel", "1e-300"},
                     "--accel 1e-300 makes ramps that last 1e+300 s");
  // The shaped move's times rounded to half an ulp of 1e-3 s: |R| <= wd ulp / 2 = 1e-10 (measured 2.6e-12).
  EXPECT_NEAR(run_json({"move", "--freq", "1.5e8", "--distance", "1e-3", "--speed", "1", "--json"})["r_value"], 0.0,
              1e-10);
}

TEST_F(Hostile, TimesTheGridCannotResolveAreRefused) {
  expect_usage_error({"shape", "--freq", "0.25", "--in", file("late.csv", "t,u\n1e6,0\n1000001,1\n"), "--dt", "1e-12",
                      "--out", path("o.csv")},
                     "late.csv:3:1: --dt 1e-12 is below the resolution");
  expect_usage_error(
      {"shape", "--freq", "0.25", "--in", file("wide.csv", "t,u\n-1e308,0\n1e308,1\n"), "--out", path("o.csv")},
      "wide.csv:3:1: the step from t=-1e+308 to t=1e+308 is not a finite number");
}

TEST_F(Hostile, AFailedRunCommitsNothingAndPathsAreEscaped) {
  // Either it succeeds and writes, or it fails and leaves nothing.
  const Result r = run({"simulate", "--freq", "0.25", "--in", file("ext.csv", "t,u\n1e308,0\n1.797e308,1\n"), "--out",
                        path("o.csv"), "--json"});
  EXPECT_TRUE(r.code == 0 || r.code == 2);
  EXPECT_EQ(r.code == 0, fs::exists(path("o.csv"))) << r.err;
  const std::string odd = path("o\xff.csv");
  const Result j = run({"shape", "--freq", "0.25", "--in", step_csv(), "--out", odd, "--json"});
  EXPECT_EQ(j.code, 0) << j.err;
  const json parsed = json::parse(j.out, nullptr, false);  // no exception: a discarded value on error
  ASSERT_FALSE(parsed.is_discarded()) << j.out;
  EXPECT_EQ(parsed.at("rows").get<int>(), 5);
}

TEST_F(Hostile, NumbersAreParsedStrictly) {
  expect_usage_error({"predict", "--freq", "1", "--step", "+-1"}, "--step");
  expect_usage_error({"predict", "--freq", "1", "--command", file("pm.csv", "t,u\n0,+-1\n")}, "pm.csv:2:3");
  // Blanks around an option's number are accepted on both sides, the same number.
  const Result a = run({"shaper", "--freq", " 0.25"});
  const Result b = run({"shaper", "--freq", "0.25 "});
  EXPECT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  expect_usage_error({"crane", "--experiment", "deadzone", "--seed", "-1"}, "--seed");
  expect_usage_error({"crane", "--experiment", "deadzone", "--seed", ""}, "--seed");
}

TEST_F(Hostile, ShaperOptionsBelongToTheirFamilies) {
  expect_usage_error(
      {"shaper", "--type", "zvx", "--freq", "1"},
      "{none,zv,zvd,zvdd,mzv,ei,2hump_ei,3hump_ei,um_zv,si,um_zvd,um_ei,um_2hump_ei,um_3hump_ei,um_si,sna_zvd}");
  expect_usage_error({"shaper", "--type", "zv", "--band", "0.8:1.2", "--freq", "1"},
                     "--band is for si and um_si, not zv");
  expect_usage_error({"shaper", "--type", "si", "--freq", "1"},
                     "--shaper si needs a band LO:HI (frequency ratios to cover)");
  expect_usage_error({"shaper", "--type", "si", "--band", "1.2:0.8", "--freq", "1"}, "--band");
  expect_usage_error({"shaper", "--type", "mzv", "--order", "2", "--freq", "1"}, "--order is for zvd and zvdd");
  expect_usage_error({"shaper", "--type", "zv", "--vtol", "0.1", "--freq", "1"}, "--vtol is for ei");
  expect_usage_error({"shaper", "--type", "ei", "--vtol", "1", "--freq", "1"}, "--vtol");
  expect_usage_error({"shaper", "--type", "zvd", "--order", "33", "--freq", "1"}, "--order");
  expect_usage_error({"shaper", "--freq", "1", "--freq", "2", "--zeta", "0.1", "--zeta", "0.1", "--zeta", "0.1"},
                     "--zeta: give it once, or once per freq (2 of them), not 3 times");
  expect_usage_error({"shaper", "--freq", "1", "--placement", "nearest"}, "--placement");
  expect_usage_error({"predict", "--freq", "1", "--freq", "2", "--step", "1"}, "--freq");
  expect_usage_error({"shaper", "--freq", "1", "--dt", "0"}, "--dt");
}

TEST_F(Hostile, SensitivityAndAdviseNameTheirOptions) {
  expect_usage_error({"sensitivity", "--freq", "1", "--from", "1.5", "--to", "1.2"},
                     "--from 1.5 must be below --to 1.2");
  expect_usage_error({"sensitivity", "--freq", "1", "--from", "1", "--to", "1"}, "--from");
  expect_usage_error({"sensitivity", "--freq", "1", "--points", "1"}, "--points");
  expect_usage_error({"sensitivity", "--freq", "1", "--from", "-0.5"}, "--from");
  expect_usage_error({"sensitivity", "--freq", "1", "--vtol", "1"}, "--vtol");
  expect_usage_error({"sensitivity", "--type", "zv"}, "--freq");
  expect_usage_error({"advise", "--freq", "1", "--step", "1", "--deadzone-range", "2:1"}, "--deadzone-range");
  expect_usage_error({"advise", "--freq", "1", "--step", "1", "--deadzone-range", "-1:1"}, "--deadzone-range");
  expect_usage_error({"advise", "--freq", "1", "--step", "1", "--deadzone-range", "0.5"}, "--deadzone-range");
  expect_usage_error({"advise", "--freq", "1", "--deadzone-range", "0:1"}, "--step");
  expect_usage_error({"advise", "--freq", "1", "--step", "0", "--deadzone-range", "0:1"}, "--step");
  expect_usage_error({"advise", "--freq", "1", "--step", "1"}, "--deadzone-range");
  // --vtol is the band's threshold for every family in sensitivity (it is refused by shaper for zv)
  EXPECT_EQ(run({"sensitivity", "--freq", "1", "--type", "zv", "--vtol", "0.1"}).code, 0);
}

TEST_F(Hostile, DriveBeyondThePaperNamesItsOptions) {
  const std::vector<std::string> base = {"predict", "--freq", "0.25", "--step", "1"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  expect_usage_error(with({"--deadzone", "0.1:-1"}), "--deadzone");
  expect_usage_error(with({"--deadzone", "0.1:-1"}), "DNEG");
  expect_usage_error(with({"--deadzone", "-0.1:0.2"}), "DPOS");
  expect_usage_error(with({"--deadzone", "0.1:"}), "--deadzone");
  expect_usage_error(with({"--deadzone", "0.1:2e150"}), "[0, 1e150]");
  expect_usage_error(with({"--deadzone", "a:b"}), "--deadzone");
  expect_usage_error(with({"--deadzone", "0.1:0.2:0.3"}), "--deadzone");
  expect_usage_error(with({"--saturation", "0"}), "--saturation");
  expect_usage_error(with({"--saturation", "inf"}), "--saturation");
  expect_usage_error(with({"--backlash", "-1"}), "--backlash");
  expect_usage_error(with({"--backlash", "2e150"}), "--backlash");
  expect_usage_error(with({"--backlash", "nan"}), "--backlash");
  expect_usage_error({"simulate", "--freq", "0.25", "--in", step_csv(), "--out", path("o.csv"), "--backlash", "-0.5"},
                     "--backlash");
  EXPECT_FALSE(fs::exists(path("o.csv")));
  const Result ok = run(with({"--deadzone", "0.2:0.1", "--saturation", "0.9", "--backlash", "0.05", "--json"}));
  EXPECT_EQ(ok.code, 0) << ok.err;
  const json j = json::parse(ok.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << ok.out;
  EXPECT_EQ(j.at("deadzone").get<double>(), 0.2);
  EXPECT_EQ(j.at("deadzone_negative").get<double>(), 0.1);
  EXPECT_EQ(j.at("saturation").get<double>(), 0.9);
  EXPECT_EQ(j.at("backlash").get<double>(), 0.05);
}

TEST_F(Hostile, DesignRangesAreChecked) {
  expect_usage_error({"design", "--freq-range", "2:1"}, "--freq-range: expected LO:HI");
  expect_usage_error({"design", "--length-range", "0:3"}, "--length-range: expected LO:HI");
  expect_usage_error({"design", "--freq-range", "1:2", "--length-range", "3:12"}, "--freq-range");
  expect_usage_error({"design"}, "one of --freq-range LO:HI or --length-range L1:L2 is required");
  expect_usage_error({"design", "--freq-range", "1:2", "--deadzone", "0.1", "--deadzone-range", "0:1"}, "--deadzone");
  expect_usage_error({"design", "--freq-range", "1:2", "--distance", "1"}, "--speed");
  expect_usage_error({"design", "--freq-range", "1:2", "--zeta-range", "0.2:0.1"}, "--zeta-range");
  expect_usage_error({"design", "--freq-range", "1:2", "--objective", "smoothing"}, "--objective smoothing needs");
  expect_usage_error({"design", "--freq-range", "1:2", "--step", "0"}, "--step 0");
  expect_usage_error({"design", "--freq-range", "1:2", "--shapers", "zv,bogus"}, "--shapers");
  expect_usage_error({"design", "--freq-range", "1:2", "--vtol", "0"}, "--vtol");
}

TEST_F(Hostile, ThreadsAndMaxEvaluationsAreRefusedWithoutABox) {
  const std::string only =
      " applies only over a box: give a range (of the frequency, length, damping or dead-zone) too";
  const std::vector<std::string> predict{"predict", "--freq", "0.25", "--step", "1"};
  const std::vector<std::string> move{"move", "--freq", "0.25", "--distance", "1", "--speed", "0.3"};
  const std::string out = path("s.csv");
  const std::vector<std::string> sweep{"sweep", "deadzone", "--freq", "0.25", "--points", "3", "--out", out};
  const auto with = [](std::vector<std::string> args, std::initializer_list<std::string> more) {
    args.insert(args.end(), more);
    return args;
  };
  for (const auto& args : {predict, move}) {
    expect_usage_error(with(args, {"--threads", "2"}), "--threads 2" + only);
    expect_usage_error(with(args, {"--max-evaluations", "5"}), "--max-evaluations 5" + only);
    // over a box both act: 5 knot terms are too few (told of the range given, not of a --freq-range), and 2
    // threads give the fields of 1
    expect_usage_error(with(args, {"--zeta-range", "0:0.1", "--max-evaluations", "5"}), "--zeta-range 0:0.1 needs ");
    expect_usage_error(with(args, {"--zeta-range", "0:0.1", "--max-evaluations", "5"}),
                       "more than --max-evaluations 5");
    const Result two = run(with(args, {"--zeta-range", "0:0.1", "--threads", "2", "--json"}));
    ASSERT_EQ(two.code, 0) << two.err;
    EXPECT_EQ(two.out, run(with(args, {"--zeta-range", "0:0.1", "--threads", "1", "--json"})).out);
  }
  // a sweep's rows are split over the threads without a box too; max_evaluations needs one
  EXPECT_EQ(run(with(sweep, {"--threads", "2"})).code, 0);
  expect_usage_error(with(sweep, {"--max-evaluations", "5"}), "--max-evaluations 5" + only);
  // advise's own --deadzone-range is no box; a drive block is
  const std::vector<std::string> advise{"advise", "--freq", "0.25", "--step", "1", "--deadzone-range", "0:0.2"};
  expect_usage_error(with(advise, {"--threads", "2"}),
                     "--threads 2 applies only over a box: give a range (of the "
                     "frequency, length, damping or negative dead-zone) or a rate");
  expect_usage_error(with(advise, {"--max-evaluations", "5"}), "--max-evaluations 5 applies only over a box");
  EXPECT_EQ(run(with(advise, {"--threads", "2", "--rate-limit", "1"})).code, 0);
}

// crane --experiment's refusals name the option as typed: a parameter out of its range, or one the
// chosen experiment would ignore (issue 23: `crane --experiment hoist --d-over-H 0.2` printed the
// same as without it).
TEST_F(Hostile, CraneParametersNameTheirOptions) {
  const std::string o = path("o.csv");
  struct Refused {
    std::string experiment;
    std::vector<std::string> args;
    std::string message;
  };
  for (const Refused& r : std::vector<Refused>{
           {"trace",
            {"--rigging", "0.01", "--mass-ratio", "1", "--out", o},
            "--rigging must be in [0.05, 500] m, got 0.01"},
           // a payload mode too fast to integrate (1e12 ran for minutes), refused before any step
           {"deadzone",
            {"--rigging", "1", "--mass-ratio", "1e12", "--out", o},
            "--mass-ratio must be in [0.001, 1000] for the crane, got 1000000000000"},
           {"trace", {"--cable-length", "600", "--out", o}, "--cable-length must be in [0.05, 500] m, got 600"},
           // the hoist's first length is --hoist-from's (the crane's --cable-length is not used there)
           {"hoist", {"--hoist-from", "0.01"}, "--hoist-from must be in [0.05, 500] m, got 0.01"},
           {"hoist", {"--hoist-to", "600"}, "--hoist-to must be in [0.05, 500] m, got 600"},
           {"trace", {"--lag", "1000", "--out", o}, "--lag must be in [0.001, 100] s, got 1000"},
           {"trace", {"--camera-hz", "5000", "--out", o}, "--camera-hz must be at most 1000 Hz, got 5000"},
           {"trace", {"--max-speed", "1e300", "--out", o}, "--max-speed must be in (0, 1000] m/s, got 1e+300"},
           {"log", {"--d-over-H", "1e200", "--out", o}, "--d-over-H must be in [0, 100], got 1e+200"},
           {"hoist", {"--d-over-H", "0.2"}, "--d-over-H 0.2 is not used by --experiment hoist (only by trace, log)"},
           {"hoist",
            {"--cable-length", "5"},
            "--cable-length 5 is not used by --experiment hoist (only by deadzone, mitigation, trace, log)"},
           {"deadzone", {"--travel", "3"}, "--travel 3 is not used by --experiment deadzone (only by hoist)"},
           {"mitigation", {"--points", "5"}, "--points 5 is not used by --experiment mitigation (only by deadzone)"},
           {"log", {"--impulses", "0:1", "--out", o}, "--impulses 0:1 is not used by --experiment log (only by trace)"},
           {"trace", {"--holds", "3", "--out", o}, "--holds 3 is not used by --experiment trace (only by log)"}}) {
    std::vector<std::string> args{"crane", "--experiment", r.experiment};
    args.insert(args.end(), r.args.begin(), r.args.end());
    expect_usage_error(args, "posicast: error: " + r.message);
  }
  EXPECT_FALSE(fs::exists(o));
}

TEST_F(Hostile, LineNumbersCountBlankLines) {
  // An out-of-step row on line 4, then 7 blank lines.
  expect_usage_error({"shape", "--freq", "1", "--in",
                      file("gap.csv", "t,u\n0,0\n0.01,0\n0.05,1\n\n\n\n\n\n\n\n0.06,1\n"), "--out", path("o.csv")},
                     "gap.csv:4:1: t=0.05");
}

TEST_F(Hostile, MessagesSayWhatWasWrong) {
  EXPECT_EQ(run({"predict", "--freq", "0.25", "--step", "1", "--rate-limit", "1e308"}).code, 0);  // no K error
  expect_usage_error({"predict", "--freq", "0.25", "--step", "1e308", "--K", "8"},
                     "--K 8 with H = 1e+308 and T = 4 s gives the rate limit |H| K / T = inf");
  expect_usage_error({"predict", "--freq", "0.25", "--step", "1", "--K", "5e-324"}, "|H| K / T = 0");
  expect_usage_error({"crane", "--experiment", "trace", "--noise", "1e308", "--out", path("o.csv")},
                     "--noise must be at most 1000 m");
  expect_usage_error({"shaper", "--freq", "1.6e8"}, "159154943] Hz");
  // Fuzz finding K2: widths past 1e150 overflowed a block for a finite command.
  expect_usage_error({"predict", "--freq", "0.25", "--step", "1", "--inverse", "1e300"}, "--inverse");
  expect_usage_error({"predict", "--freq", "0.25", "--step", "1", "--deadzone", "2e150"}, "[0, 1e150]");
  // Fuzz finding K1: a command whose R-value overflows is refused, not printed as inf.
  expect_usage_error(
      {"predict", "--freq", "0.25", "--shaper", "none", "--command", file("big.csv", "t,u\n0,-1e308\n1,1e308\n")},
      "R-value overflows");
  EXPECT_EQ(run({"shaper", "--freq", "159154943"}).code, 0);
  // 100 KB of arbitrary bytes are not echoed back.
  const std::string junk = "\xff\xfe" + std::string(100000, 'a');
  const Result r = run({"shaper", "--freq", junk});
  EXPECT_EQ(r.code, 2);
  EXPECT_LT(r.err.size(), 400u);
  EXPECT_TRUE(std::all_of(r.err.begin(), r.err.end(), [](char c) { return c == '\n' || (c >= 0x20 && c < 0x7f); }));
}

// An option the chosen mode would ignore is refused, named as typed with its value (the crane's:
// CraneParametersNameTheirOptions); a refusal names the option the user gave, not the quantity
// computed from it.
TEST_F(Hostile, OptionsAModeDoesNotUseAreRefused) {
  const std::string o = path("o.csv");
  expect_usage_error({"sweep", "fig4", "--freq", "1", "--out", o},
                     "--freq 1 is not used by sweep fig4 (only by sweep deadzone, sweep frequency)");
  const std::string log = file("log.csv", "t,x\n0,1\n1,2\n2,3\n");
  expect_usage_error({"identify", "--in", log, "--column", "t"},
                     log + ":1: column 't' is the time column (the first, when no time column is named)");
  expect_usage_error({"identify", "--in", file("uu.csv", "t,u,u\n0,1,2\n"), "--column", "u"},
                     "uu.csv:1: column 'u' is ambiguous: the header has it 2 times");
  expect_usage_error({"identify", "--in", log, "--settle", "2"}, "--settle requires --command-column");
  expect_usage_error({"identify", "--in", log, "--command-column", "x", "--from", "1"},
                     "--command-column excludes --from");
  EXPECT_FALSE(fs::exists(o));
}

// A break-it review: a --freq-column value too fast for any mode was blamed on the slowest row
// ("f = 40: wn = 251.327 rad/s, the slowest mode ... must be in [1e-9, 1e9]").
TEST_F(Hostile, AScheduleColumnOutOfRangeNamesTheRowAtFault) {
  const std::string in = file("fast.csv", "t,u,f\n0,0,40\n0.001,1,1e300\n0.002,1,40\n");
  const std::string o = path("fast_out.csv");
  for (const char* command : {"shape", "simulate"})
    expect_usage_error({command, "--freq-column", "f", "--in", in, "--out", o},
                       in + ":3: --freq-column f = 1e+300: wn = 6.28319e+300 rad/s, the fastest mode");
  EXPECT_FALSE(fs::exists(o));
}

// A break-it review: a --length-range outside the natural frequencies was refused as "--freq-range
// (4.98403e-151:4.98403e+149 Hz) must lie in ...", an option the user did not give.
TEST_F(Hostile, ALengthRangeOutsideTheModesNamesItself) {
  for (const char* range : {"1e-300:1e300", "1e-30:1"})
    expect_usage_error({"predict", "--step", "1", "--freq", "1", "--length-range", range},
                       "posicast: error: --length-range " + std::string(range).substr(0, 6));
  expect_usage_error({"design", "--length-range", "1:1e30"}, "posicast: error: --length-range 1:1e+30 m gives wn");
}

// A break-it review: a sweep's refusal of a box ranging the swept axis named --freq-range for
// --length-range and --deadzone-range for --deadzone-negative-range.
TEST_F(Hostile, ASweepRangingItsOwnAxisNamesTheOptionGiven) {
  const std::string o = path("sweep.csv");
  expect_usage_error({"sweep", "frequency", "--freq", "1", "--out", o, "--length-range", "1:2"},
                     "posicast: error: --length-range: a frequency sweep sets the frequency itself");
  expect_usage_error({"sweep", "deadzone", "--freq", "1", "--out", o, "--deadzone-negative-range", "0:0.1"},
                     "posicast: error: --deadzone-negative-range: a dead-zone sweep sets the width itself");
  EXPECT_FALSE(fs::exists(o));
}

}  // namespace

TEST_F(Hostile, ThreadsAreAWholeNumberFromOneTo1024AndChangeNoResult) {
  const std::vector<std::vector<std::string>> commands{
      {"predict", "--freq", "0.2", "--step", "1", "--freq-range", "0.15:0.25"},
      {"move", "--freq", "0.2", "--distance", "1", "--speed", "0.5", "--freq-range", "0.15:0.25"},
      {"sweep", "deadzone", "--freq", "0.2", "--step", "1", "--points", "5", "--out", "-"},
      {"advise", "--freq", "0.2", "--step", "1", "--deadzone-range", "0.1:0.2", "--rate-limit", "0.5"},
      {"design", "--freq-range", "0.15:0.25", "--deadzone-range", "0.1:0.2", "--step", "1", "--shapers", "zv,ei"}};
  for (const std::vector<std::string>& c : commands)
    for (const char* bad : {"0", "-1", "x", "1025", "1.5"}) {
      std::vector<std::string> args = c;
      args.insert(args.end(), {"--threads", bad});
      expect_usage_error(args, std::string("--threads: expected a whole number from 1 to 1024, got '") + bad + "'");
    }
  for (const std::vector<std::string>& c : commands) {  // the same output, byte for byte
    std::vector<std::string> one = c, three = c;
    one.insert(one.end(), {"--threads", "1"});
    three.insert(three.end(), {"--threads", "3"});
    const Result a = run(one), b = run(three);
    EXPECT_EQ(a.code, 0) << a.err;
    EXPECT_EQ(a.out, b.out) << c[0];
  }
}
