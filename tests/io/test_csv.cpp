#include <filesystem>
#include <fstream>
#include <cmath>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "posicast/io/csv.hpp"
#include "posicast/rt/status.hpp"

using namespace posicast;
namespace fs = std::filesystem;

namespace {
class Csv : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("posicast_csv_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string error_of(const std::string& path) {
    try {
      read_samples(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
};
}  // namespace

TEST(ParseDouble, AcceptsNumbersOnly) {
  EXPECT_EQ(parse_double("1.5"), 1.5);
  EXPECT_EQ(parse_double(" -2e-3 "), -2e-3);
  EXPECT_EQ(parse_double("+4"), 4.0);
  for (const char* bad : {"", "abc", "1.5x", "nan", "inf", "-inf", "1e999", "1,5", "+-1", "++1", "-+1", "+", "--1"})
    EXPECT_FALSE(parse_double(bad).has_value()) << bad;
}

TEST_F(Csv, ReadsRows) {
  const auto rows = read_samples(write("a.csv", "t,u\n0,0\n0.5,1.25\r\n1,2\n\n"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].t, 0.5);
  EXPECT_EQ(rows[1].u, 1.25);
}

TEST_F(Csv, ErrorsNameFileLineAndColumn) {
  const auto p = write("bad.csv", "t,u\n0,0\n1,abc\n");
  EXPECT_EQ(error_of(p), p + ":3:3: expected a finite number for u, got 'abc'");
  EXPECT_NE(error_of(write("cols.csv", "t,u\n0,0,1\n")).find("cols.csv:2:1: expected 2 columns"), std::string::npos);
  EXPECT_NE(error_of(write("order.csv", "t,u\n0,0\n1,1\n1,2\n")).find("order.csv:4:1: t=1 is not after"), std::string::npos);
  EXPECT_NE(error_of(write("nan.csv", "t,u\n0,nan\n")).find("nan.csv:2:3"), std::string::npos);
  EXPECT_NE(error_of(write("empty.csv", "")).find("file is empty"), std::string::npos);
  EXPECT_NE(error_of(write("header.csv", "t,u\n")).find("no data rows"), std::string::npos);
  EXPECT_NE(error_of((dir / "missing.csv").string()).find("cannot open"), std::string::npos);
}

TEST_F(Csv, WriterCommitsAtomically) {
  const auto p = (dir / "out.csv").string();
  {
    CsvWriter w(p, "t,u");
    const double row[2] = {0.1, 1.0 / 3.0};
    w.row(row, 2);
    EXPECT_FALSE(fs::exists(p));  // nothing visible before commit
    w.commit();
  }
  std::ifstream in(p);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  EXPECT_EQ(header, "t,u");
  EXPECT_EQ(line, "0.1,0.3333333333333333");  // shortest round-trip form
  {
    CsvWriter w((dir / "abandoned.csv").string(), "t,u");
    const double nan_row[1] = {std::nan("")};
    EXPECT_THROW(w.row(nan_row, 1), Error);
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);  // only out.csv
}

TEST_F(Csv, AnAbandonedOutputLeavesNothingAndANewFileGetsTheUmaskMode) {
  const std::string p = (dir / "new.csv").string();
  const mode_t mask = ::umask(022);
  {
    Output o(p);
    o.write("t,u\n");
    EXPECT_FALSE(o.direct());
  }
  EXPECT_TRUE(fs::is_empty(dir));  // never committed: neither the file nor a temporary
  {
    Output o(p);
    o.write("t,u\n");
    o.commit();
  }
  EXPECT_EQ(fs::status(p).permissions(), fs::perms(0644));
  ::umask(mask);
  EXPECT_THROW(Output(dir.string()), Error);  // a directory is no output
  EXPECT_THROW(Output(""), Error);
  EXPECT_TRUE(Output("-").direct());
  EXPECT_TRUE(Output("/dev/null").direct());
}

// Fuzz finding K3 (tests/fuzz/README.md): a constructor that threw after opening the file left
// its FILE and descriptor open. The lowest free descriptor is what the next open() gets.
TEST_F(Csv, AReaderThatRefusesItsFileClosesIt) {
  const auto lowest_free_fd = [] {
    const int fd = ::dup(0);
    ::close(fd);
    return fd;
  };
  const std::string empty = write("empty.csv", "");
  const std::string numeric_header = write("numeric.csv", "0,1\n1,2\n");
  const std::string good = write("good.csv", "t,u\n0,1\n");
  const int before = lowest_free_fd();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NE(error_of(empty).find("file is empty"), std::string::npos);
    EXPECT_NE(error_of(numeric_header).find("expected a header row"), std::string::npos);
    EXPECT_EQ(error_of(good), "");
  }
  EXPECT_EQ(lowest_free_fd(), before);
}
