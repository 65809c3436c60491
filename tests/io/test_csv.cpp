#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "posicast/io/csv.hpp"
#include "posicast/io/grid_input.hpp"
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
    } catch (const Error& e) { return e.what(); }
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
  EXPECT_NE(error_of(write("order.csv", "t,u\n0,0\n1,1\n1,2\n")).find("order.csv:4:1: t=1 is not after"),
            std::string::npos);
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

TEST_F(Csv, PicksColumnsOfAWiderLogByNameOrPosition) {
  const std::string p = write("log.csv", " time , cmd,sway,note\n0,0,0.25,start\n0.01,1,0.5,\n0.02,1,-0.75,x y\n");
  const auto first = read_samples(p);  // by position: time, then the next column
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[2].t, 0.02);
  EXPECT_EQ(first[2].u, 1.0);
  const auto sway = read_samples(p, {std::nullopt, {std::string("sway")}});
  EXPECT_EQ(sway[2].u, -0.75);
  // A named value takes its column; an unnamed one the first column not taken (here cmd).
  const CsvLog log = read_log(p, {std::string("time"), {std::string("sway"), std::nullopt}});
  EXPECT_EQ(log.names, (std::vector<std::string>{"time", "sway", "cmd"}));
  ASSERT_EQ(log.values.size(), 2u);
  EXPECT_EQ(log.values[0], (std::vector<double>{0.25, 0.5, -0.75}));
  EXPECT_EQ(log.values[1], (std::vector<double>{0.0, 1.0, 1.0}));
  // The time need not come first.
  const auto swapped = read_samples(write("swap.csv", "u,t\n5,0\n6,1\n"), {std::string("t"), {std::nullopt}});
  EXPECT_EQ(swapped[1].t, 1.0);
  EXPECT_EQ(swapped[1].u, 6.0);
}

TEST_F(Csv, ColumnErrorsNameTheColumnAndTheHeader) {
  const std::string p = write("log.csv", "t,cmd,sway\n0,0,0\n1,1,oops\n");
  const auto error = [&](const CsvColumns& c) {
    try {
      read_log(p, c);
    } catch (const Error& e) { return std::string(e.what()); }
    return std::string();
  };
  EXPECT_EQ(error({std::nullopt, {std::string("speed")}}), p + ":1: no column 'speed' (the header has: t, cmd, sway)");
  EXPECT_EQ(error({std::string("t"), {std::string("t")}}), p + ":1: column 't' is the time column");
  EXPECT_EQ(error({std::nullopt, {std::string("t")}}),
            p + ":1: column 't' is the time column (the first, when no time column is named)");
  EXPECT_EQ(error({std::nullopt, {std::string("cmd"), std::string("cmd")}}), p + ":1: column 'cmd' is asked for twice");
  // A name the header has twice is ambiguous when asked for; taken by position it is not.
  const std::string twice = write("twice.csv", "t,u,u\n0,1,2\n");
  const auto twice_error = [&](const CsvColumns& c) {
    try {
      read_log(twice, c);
    } catch (const Error& e) { return std::string(e.what()); }
    return std::string();
  };
  EXPECT_EQ(twice_error({std::nullopt, {std::string("u")}}),
            twice + ":1: column 'u' is ambiguous: the header has it 2 times");
  EXPECT_EQ(twice_error({std::string("u"), {std::nullopt}}),
            twice + ":1: column 'u' is ambiguous: the header has it 2 times");
  EXPECT_EQ(read_log(twice, {}).values[0], std::vector<double>{1.0});
  EXPECT_EQ(error({std::nullopt, {std::string("sway")}}), p + ":3:5: expected a finite number for sway, got 'oops'");
  EXPECT_EQ(error({std::nullopt, {std::nullopt, std::nullopt, std::nullopt}}),
            p + ":1: expected at least 4 columns (time and values), the header has 3");
  EXPECT_EQ(error({}), "");  // t and cmd: the text in sway is not read
  const std::string narrow = write("narrow.csv", "t\n0\n");
  EXPECT_NE(error_of(narrow).find("expected at least 2 columns (t,u), the header has 1"), std::string::npos);
  const std::string ragged = write("ragged.csv", "t,a,b\n0,1,2\n1,2\n");
  EXPECT_NE(error_of(ragged).find("ragged.csv:3:1: expected 3 columns as in the header"), std::string::npos);
  EXPECT_NE(error_of(write("numeric.csv", "0,1,2\n1,2,3\n")).find("numeric.csv:1:1: expected a header row"),
            std::string::npos);
}

TEST_F(Csv, AMultiRateLogSkipsRowsWithBlankValuesOnlyWhenAsked) {
  const std::string p = write("multi.csv", "t,cmd,camera\n0,1,0.5\n0.01,1,\n0.02,1, \n0.033,0,0.25\n");
  CsvColumns c{std::nullopt, {std::string("camera"), std::string("cmd")}, true};
  const CsvLog log = read_log(p, c);
  EXPECT_EQ(log.t, (std::vector<double>{0.0, 0.033}));
  EXPECT_EQ(log.values[0], (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(log.values[1], (std::vector<double>{1.0, 0.0}));
  c.skip_empty = false;
  EXPECT_THROW(read_log(p, c), Error);
  // Skipped rows still keep time in order, and text is never a blank.
  c.skip_empty = true;
  const auto error = [&](const std::string& file) {
    try {
      read_log(file, c);
    } catch (const Error& e) { return std::string(e.what()); }
    return std::string();
  };
  EXPECT_NE(error(write("order.csv", "t,cmd,camera\n0,1,0.5\n0.02,1,\n0.01,1,0.2\n"))
                .find("order.csv:4:1: t=0.01 is not after"),
            std::string::npos);
  EXPECT_NE(error(write("text.csv", "t,cmd,camera\n0,1,x\n")).find("text.csv:2:5: expected a finite number for camera"),
            std::string::npos);
  EXPECT_NE(error(write("none.csv", "t,cmd,camera\n0,1,\n")).find("no data rows"), std::string::npos);
}

// GridInput (io/grid_input.hpp): rows resampled onto t0 + n dt, held or joined linearly, against
// the values computed here by hand; uniform rows passed through; the bounds refused before a sample.
namespace {
std::vector<Sample> grid_of(const std::string& path, Interp interp, std::optional<double> dt, std::size_t max_rows) {
  InputRows rows(path, CsvColumns{}, false);
  GridInput in(rows, interp, dt, max_rows);
  std::vector<Sample> out;
  Sample s{};
  while (in.next(s.t, s.u)) out.push_back(s);
  return out;
}
}  // namespace

TEST_F(Csv, GridInputResamplesHeldAndLinear) {
  const auto p = write("r.csv", "t,u\n0,0\n0.3,3\n1,10\n");
  const auto linear = grid_of(p, Interp::linear, 0.25, 100);
  const double t[] = {0.0, 0.25, 0.5, 0.75, 1.0};
  // u on [0, 0.3] is 10 t, on [0.3, 1] 3 + 10 (t - 0.3): the same line here, 10 t.
  ASSERT_EQ(linear.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(linear[k].t, t[k]);
    EXPECT_NEAR(linear[k].u, 10.0 * t[k], 1e-14);
  }
  const auto held = grid_of(p, Interp::hold, 0.25, 100);
  const double u_held[] = {0.0, 0.0, 3.0, 3.0, 10.0};
  ASSERT_EQ(held.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(held[k].u, u_held[k]) << k;
}

TEST_F(Csv, GridInputPassesUniformRowsAndRefusesOthers) {
  const auto uniform = grid_of(write("u.csv", "t,u\n1,1\n1.1,2\n1.2,3\n"), Interp::hold, std::nullopt, 100);
  ASSERT_EQ(uniform.size(), 3u);
  EXPECT_EQ(uniform[2].t, 1.2);
  EXPECT_EQ(uniform[2].u, 3.0);
  const auto broken = write("b.csv", "t,u\n0,0\n1,1\n3,2\n");
  try {
    grid_of(broken, Interp::hold, std::nullopt, 100);
    ADD_FAILURE() << "a non-uniform step was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              broken + ":4:1: t=3 breaks the uniform step dt=1 of the rows before; pass --dt to resample");
  }
  try {  // 0..1 at dt 0.25 needs 5 rows
    grid_of(write("m.csv", "t,u\n0,0\n1,1\n"), Interp::linear, 0.25, 4);
    ADD_FAILURE() << "more rows than max_rows were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than --max-rows 4"), std::string::npos) << e.what();
  }
}

namespace {
// The log of a comma file, read as every dialect the reader detects, to compare doubles bit for bit.
const char* const comma_log = "time,sway,cmd\n0,0.1,1\n0.01,-0.123456789012345,2\n1.5e-2,3.3,2.5\n";

CsvLog read_text(const fs::path& dir, const std::string& text, CsvDialect dialect = {}) {
  const auto p = (dir / "log.csv").string();
  std::ofstream(p) << text;
  CsvColumns c;
  c.values = {std::nullopt, std::nullopt};
  c.dialect = dialect;
  return read_log(p, c);
}

CsvDialect dialect_of(const fs::path& dir, const std::string& text) {
  const auto p = (dir / "d.csv").string();
  std::ofstream(p) << text;
  CsvReader r(p);
  Sample s;
  while (r.next(s)) {}
  return r.dialect();
}

void expect_same_log(const CsvLog& a, const CsvLog& b) {
  ASSERT_EQ(a.t.size(), b.t.size());
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.t[i]), std::bit_cast<std::uint64_t>(b.t[i]));
    for (std::size_t k = 0; k < a.values.size(); ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.values[k][i]), std::bit_cast<std::uint64_t>(b.values[k][i]));
  }
  EXPECT_EQ(a.names, b.names);
}

std::string swapped(std::string text, char delimiter, char decimal) {
  for (char& c : text) c = c == ',' ? delimiter : c == '.' ? decimal : c;
  return text;
}
}  // namespace

TEST(ParseDouble, DecimalCommaIsBitIdenticalToPoint) {
  for (const char* text : {"0.1", "-0.123456789012345", "3.3", "1.5e-2", "123456.789", "2.2250738585072014e-308"}) {
    std::string comma = text;
    std::replace(comma.begin(), comma.end(), '.', ',');
    ASSERT_TRUE(parse_double(comma, ',').has_value()) << comma;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*parse_double(comma, ',')),
              std::bit_cast<std::uint64_t>(*parse_double(text)))
        << text;
    EXPECT_FALSE(parse_double(text, ',').has_value()) << text;
  }
}

TEST_F(Csv, DetectsEachDialect) {
  const auto d = [this](const std::string& text) {
    const CsvDialect got = dialect_of(dir, text);
    return std::string{*got.delimiter, got.decimal.value_or('?')};
  };
  EXPECT_EQ(d("t,u\n0,0.5\n"), ",.");
  EXPECT_EQ(d("t;u\n0;0,5\n"), ";,");
  EXPECT_EQ(d("t;u\n0;0.5\n"), ";.");
  EXPECT_EQ(d("t\tu\n0\t0,5\n"), "\t,");
  EXPECT_EQ(d("t\tu\n0\t0.5\n"), "\t.");
  EXPECT_EQ(d("t;u\n0;1\n1;2\n"), ";?");    // no mark in any number: none needed
  EXPECT_EQ(d("t;u\n0;1\n1;2,5\n"), ";,");  // decided by the first number with one
  EXPECT_EQ(d("t,u\n0,5\n"), ",.");         // the ambiguous case: a comma file's commas separate fields
  EXPECT_EQ(d("t\tu;v\n0\t1\n"), "\t?");    // a tab before ';': a column named u;v
}

TEST_F(Csv, SemicolonAndTabFilesReadToTheCommaFilesDoubles) {
  const CsvLog comma = read_text(dir, comma_log);
  EXPECT_EQ(comma.values[0][1], -0.123456789012345);
  for (const auto& [delimiter, decimal] : {std::pair{';', ','}, {';', '.'}, {'\t', ','}, {'\t', '.'}}) {
    SCOPED_TRACE((std::string{delimiter, decimal}));
    expect_same_log(read_text(dir, swapped(comma_log, delimiter, decimal)), comma);
    expect_same_log(read_text(dir, swapped(comma_log, delimiter, decimal), {delimiter, decimal}), comma);
  }
  // A European PLC export: a BOM, quoted names, CR LF.
  expect_same_log(read_text(dir, "\xEF\xBB\xBF\"time\";\"sway\";\"cmd\"\r\n" +
                                     swapped(std::string(comma_log).substr(14), ';', ',')),
                  comma);
}

TEST_F(Csv, QuotedHeaderNamesAreUnquoted) {
  CsvColumns c;
  c.time = "time";
  c.values = {"say \"hi\""};
  const auto p = write("q.csv", "\"x\";\"time\";\"say \"\"hi\"\"\"\n1;0;2,5\n");
  CsvReader r(p, c);
  EXPECT_EQ(r.names(), (std::vector<std::string>{"time", "say \"hi\""}));
  Sample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(s.u, 2.5);
}

TEST_F(Csv, ADialectTheFileContradictsIsRefused) {
  const auto error = [this](const std::string& text, CsvDialect dialect) {
    try {
      read_text(dir, text, dialect);
    } catch (const Error& e) { return std::string(e.what()); }
    return std::string();
  };
  const std::string p = (dir / "log.csv").string();
  EXPECT_EQ(error(comma_log, {';', std::nullopt}),
            p + ":1:1: expected the header's fields separated by ';' (forced), got 'time,sway,cmd'");
  EXPECT_EQ(error(swapped(comma_log, ';', ','), {std::nullopt, '.'}),
            p + ":2:3: expected a finite number for sway, got '0,1' (the decimal mark is forced to '.')");
  EXPECT_EQ(error(swapped(comma_log, '\t', '.'), {'\t', ','}),
            p + ":2:3: expected a finite number for sway, got '0.1' (the decimal mark is forced to ',')");
  EXPECT_EQ(error(comma_log, {',', ','}), p + ": a decimal comma cannot go with fields separated by ','");
  // Detected, then contradicted by a later row.
  EXPECT_EQ(error("t;u;v\n0;0,5;1\n1;1.5;1\n", {}),
            p + ":3:3: expected a finite number for u, got '1.5' (the decimal mark is ',', as detected at line 2)");
}
