#pragma once
// Running the posicast binary (POSICAST_EXE) from a test: its exit code, stdout and stderr, and a
// fixture with a scratch folder. Shared by test_cli.cpp and test_hostile.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cli_test {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double pi = std::numbers::pi;

struct Result {
  int code = -1;
  std::string out, err;
};

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string unique_name(const std::string& stem) {
  static std::atomic<int> counter{0};
  return stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// Runs the binary with `args` (and standard input from `stdin_path`, if given); stdout through a
// pipe, stderr into a temporary file.
inline Result run(const std::vector<std::string>& args, const std::string& stdin_path = "") {
  const fs::path err = fs::temp_directory_path() / unique_name("posicast-cli-stderr");
  std::string cmd = quote(POSICAST_EXE);
  // appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "literal" + std::string&&
  for (const auto& a : args) cmd.append(" ").append(quote(a));
  cmd.append(" 2>").append(quote(err.string()));
  if (!stdin_path.empty()) cmd.append(" <").append(quote(stdin_path));
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;  // code -1: every caller's check then fails
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream ss;
  ss << std::ifstream(err, std::ios::binary).rdbuf();
  r.err = ss.str();
  fs::remove(err);
  return r;
}

inline std::string describe(const std::vector<std::string>& args) {
  std::string s = "posicast";
  for (const auto& a : args) s += " " + a;
  return s;
}

// Runs a --json command that must succeed and returns its one JSON object.
inline json run_json(const std::vector<std::string>& args) {
  const Result r = run(args);
  EXPECT_EQ(r.code, 0) << describe(args) << "\nstderr: " << r.err;
  EXPECT_EQ(r.err, "") << describe(args);
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << describe(args) << ": stdout is not one JSON object: " << e.what() << "\n" << r.out;
    return json::object();
  }
}

// Bad input: status 2, nothing on stdout, exactly one "posicast: error: " line on stderr.
inline void expect_usage_error(const std::vector<std::string>& args, const std::string& must_contain = "") {
  const Result r = run(args);
  EXPECT_EQ(r.code, 2) << describe(args) << "\nstderr: " << r.err;
  EXPECT_EQ(r.out, "") << describe(args);
  EXPECT_EQ(r.err.rfind("posicast: error: ", 0), 0u) << describe(args) << "\nstderr: " << r.err;
  EXPECT_TRUE(std::count(r.err.begin(), r.err.end(), '\n') == 1 && r.err.back() == '\n')
      << describe(args) << "\nstderr: " << r.err;
  if (!must_contain.empty()) {
    EXPECT_NE(r.err.find(must_contain), std::string::npos)
        << describe(args) << "\nstderr: " << r.err << "\nexpected to contain: " << must_contain;
  }
}

inline std::string num(double x) {  // 17 significant digits: round-trips exactly
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / unique_name("posicast-cli-test");
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& content) const {
    std::ofstream(dir_ / name, std::ios::binary) << content;
    return path(name);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }
  // Rows "t,1" at t = k dt, k = 0..n-1: a uniformly sampled unit step.
  std::string sampled_step(const std::string& name, double dt, int n) const {
    std::string s = "t,u\n";
    for (int k = 0; k < n; ++k) s += num(k * dt) + ",1\n";
    return file(name, s);
  }

  fs::path dir_;
};

}  // namespace cli_test
