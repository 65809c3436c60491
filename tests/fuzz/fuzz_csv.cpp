// fuzz_csv: the bytes as a command CSV file, read by posicast::read_samples (CsvReader), and as
// one number for posicast::parse_double.
//
// Checks:
//  - read_samples either throws posicast::Error (bad input) or returns rows; nothing else escapes;
//  - it agrees with a reference reading written here from the format's contract (io/csv.hpp and
//    the README): lines end at LF, CR LF or a lone CR; the first line is the header (a UTF-8 BOM
//    dropped); its separator is a tab if it holds one, else ';' if it holds one, else ','; it is
//    refused if all its fields are numbers (with either decimal mark); lines of blanks and tabs
//    are skipped; every other line has the header's number of fields, the first two parse_double
//    numbers with the decimal mark ('.' with ',' separators, else the mark of the first field read
//    that holds ',' or '.'), t strictly increasing; at least one row. Same outcome, the same rows
//    bit for bit, and an error about a row names path:line: of that row;
//  - no file descriptor is left open, whether it succeeds or throws (finding K3, fixed;
//    tests/io/test_csv.cpp);
//  - every number read is finite and comes back from its shortest form (std::to_chars and fmt's
//    "{}", which CsvWriter writes) through parse_double, bit for bit;
//  - parse_double on the raw bytes: a finite number or nothing; it round-trips as above, and it
//    agrees with std::from_chars (general format) on the same text, trimmed as parse_double trims,
//    whenever from_chars gives a finite value for the whole text; with a decimal comma it reads the
//    text with ',' and '.' swapped as parse_double with '.' does, bit for bit.
// Each input is read as it is, and inputs whose size is a multiple of 32 a second time with blanks
// appended to their first line (the header: trailing blanks change nothing there), so that the
// rest starts just before the reader's 64 KiB block boundary (at offset 65536 - k,
// k = (size / 32) % 16), where a CR LF or a line is split between two reads. (Only some inputs:
// reading 64 KiB costs more than all the rest.)
//
// The file is a memfd, read through its /dev/fd path: nothing touches the disk.
#include <sys/mman.h>
#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "fuzz_support.hpp"
#include "posicast/io/csv.hpp"
#include "posicast/rt/status.hpp"

using namespace posicast;

namespace {

constexpr std::size_t kBlock = 1 << 16;  // CsvReader's read size (io/csv.hpp)

void check_round_trip(double v, const char* what) {
  FUZZ_CHECK(std::isfinite(v), "%s = %a is not finite", what, v);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  FUZZ_CHECK(r.ec == std::errc{}, "to_chars failed for %a", v);
  const std::optional<double> back = parse_double(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)));
  FUZZ_CHECK(back && fuzz::same_bits(*back, v), "%s = %a: to_chars gives '%.*s', parse_double gives %a", what, v,
             static_cast<int>(r.ptr - buf), buf, back ? *back : 0.0);
  const std::string f = fmt::format("{}", v);
  const std::optional<double> back2 = parse_double(f);
  FUZZ_CHECK(back2 && fuzz::same_bits(*back2, v), "%s = %a: fmt gives '%s', parse_double gives %a", what, v, f.c_str(),
             back2 ? *back2 : 0.0);
}

void check_parse_double(std::string_view text) {
  const std::optional<double> v = parse_double(text);
  if (v) check_round_trip(*v, "parse_double(input)");
  // from_chars on the text trimmed as parse_double trims (blanks and tabs in front, blanks, tabs
  // and CRs behind; a '+' in front that is not followed by a sign).
  std::string_view t = text;
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t' || t.back() == '\r')) t.remove_suffix(1);
  if (!t.empty() && t.front() == '+') {
    t.remove_prefix(1);
    if (!t.empty() && (t.front() == '-' || t.front() == '+')) return;
  }
  std::string swapped(text);
  for (char& c : swapped) c = c == ',' ? '.' : c == '.' ? ',' : c;
  const std::optional<double> comma = parse_double(swapped, ',');
  FUZZ_CHECK(comma.has_value() == v.has_value() && (!v || fuzz::same_bits(*comma, *v)),
             "parse_double reads %s%a, with ',' and '.' swapped and a decimal comma %s%a", v ? "" : "nothing ",
             v ? *v : 0.0, comma ? "" : "nothing ", comma ? *comma : 0.0);
  if (t.empty()) return;
  double w = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), w);
  if (r.ec != std::errc{} || r.ptr != t.data() + t.size() || !std::isfinite(w)) return;
  FUZZ_CHECK(v && fuzz::same_bits(*v, w), "from_chars reads %a from the whole text, parse_double %s%a", w,
             v ? "" : "nothing ", v ? *v : 0.0);
}

// What the file should give, from the contract alone.
struct Expectation {
  bool ok = false;
  std::vector<Sample> rows;
  std::size_t error_line = 0;  // 0: an error without a line (empty file, no rows, numeric header: 1)
};

// Not instrumented for coverage: its branches are the test's, not the library's, and tracing its
// byte loop cost more than the reader itself.
__attribute__((no_sanitize("coverage"))) Expectation reference(std::string_view bytes) {
  std::vector<std::string_view> lines;
  std::size_t i = 0;
  while (i < bytes.size()) {
    std::size_t j = i;
    while (j < bytes.size() && bytes[j] != '\n' && bytes[j] != '\r') ++j;
    lines.push_back(bytes.substr(i, j - i));
    if (j == bytes.size()) break;
    i = j + 1;
    if (bytes[j] == '\r' && i < bytes.size() && bytes[i] == '\n') ++i;
  }
  Expectation e;
  if (lines.empty()) return e;  // empty file
  std::string_view header = lines[0];
  if (header.substr(0, 3) == "\xEF\xBB\xBF") header.remove_prefix(3);
  const char sep = header.find('\t') != std::string_view::npos  ? '\t'
                   : header.find(';') != std::string_view::npos ? ';'
                                                                : ',';
  char mark = sep == ',' ? '.' : 0;  // 0: not yet known
  const auto number = [&mark](std::string_view cell) {
    if (mark == 0)
      mark = cell.find(',') != std::string_view::npos ? ',' : cell.find('.') != std::string_view::npos ? '.' : 0;
    return parse_double(cell, mark == 0 ? '.' : mark);
  };
  const auto fields = [sep](std::string_view line) {
    std::vector<std::string_view> f;
    for (std::size_t c; (c = line.find(sep)) != std::string_view::npos; line.remove_prefix(c + 1))
      f.push_back(line.substr(0, c));
    f.push_back(line);
    return f;
  };
  const std::vector<std::string_view> names = fields(header);
  bool numeric = true;  // a first row of numbers only is data, not a header
  for (std::string_view n : names) numeric = numeric && (parse_double(n) || parse_double(n, ','));
  if (numeric || names.size() < 2) {  // and the default columns need two of them
    e.error_line = 1;
    return e;
  }
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const std::string_view line = lines[n];
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    const std::vector<std::string_view> f = fields(line);
    const auto bad = [&] {
      e.error_line = n + 1;
      e.rows.clear();
      return e;
    };
    if (f.size() != names.size()) return bad();  // as many fields as the header; only t, u are read
    const auto t = number(f[0]);
    const auto u = number(f[1]);
    if (!t || !u) return bad();
    if (!e.rows.empty() && !(*t > e.rows.back().t)) return bad();
    e.rows.push_back({*t, *u});
  }
  e.ok = !e.rows.empty();
  return e;
}

class MemFile {
 public:
  MemFile() : fd_(memfd_create("fuzz_csv", 0)) {
    FUZZ_CHECK(fd_ >= 0, "memfd_create failed");
    path_ = "/dev/fd/" + std::to_string(fd_);
  }
  // Overwrites from the start, then cuts to the size (so the file's pages are reused).
  const std::string& write(std::string_view bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t w = pwrite(fd_, bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
      FUZZ_CHECK(w > 0, "pwrite failed");
      done += static_cast<std::size_t>(w);
    }
    FUZZ_CHECK(ftruncate(fd_, static_cast<off_t>(bytes.size())) == 0, "ftruncate failed");
    return path_;
  }

 private:
  int fd_;
  std::string path_;
};

// The lowest free file descriptor: what the next open() gets.
int lowest_free_fd() {
  const int fd = dup(0);
  FUZZ_CHECK(fd >= 0, "dup failed");
  close(fd);
  return fd;
}

void read_and_compare(MemFile& file, std::string_view bytes) {
  const std::string& path = file.write(bytes);
  const Expectation want = reference(bytes);
  std::vector<Sample> rows;
  bool ok = false;
  std::string error;
  const int free_fd = lowest_free_fd();
  try {
    rows = read_samples(path);
    ok = true;
  } catch (const Error& e) { error = e.what(); }
  FUZZ_CHECK(lowest_free_fd() == free_fd, "a file descriptor leaked (read_samples %s, error '%.200s')",
             ok ? "succeeded" : "threw", error.c_str());
  FUZZ_CHECK(ok == want.ok, "read_samples %s, the reference %s (line %zu); error '%.200s'", ok ? "succeeds" : "throws",
             want.ok ? "succeeds" : "expects an error", want.error_line, error.c_str());
  if (!ok) {
    if (want.error_line > 0) {
      const std::string prefix = path + ":" + std::to_string(want.error_line) + ":";
      FUZZ_CHECK(error.rfind(prefix, 0) == 0, "the error should name %s, got '%.200s'", prefix.c_str(), error.c_str());
    }
    return;
  }
  FUZZ_CHECK(rows.size() == want.rows.size(), "read_samples gives %zu rows, the reference %zu", rows.size(),
             want.rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    FUZZ_CHECK(fuzz::same_bits(rows[k].t, want.rows[k].t) && fuzz::same_bits(rows[k].u, want.rows[k].u),
               "row %zu: (%a, %a), the reference (%a, %a)", k, rows[k].t, rows[k].u, want.rows[k].t, want.rows[k].u);
    check_round_trip(rows[k].t, "t");
    check_round_trip(rows[k].u, "u");
    if (k > 0) FUZZ_CHECK(rows[k].t > rows[k - 1].t, "row %zu: t does not increase", k);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static MemFile file;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  check_parse_double(bytes);
  read_and_compare(file, bytes);

  // Again with the rest of the file just before the block boundary.
  if (size % 32 != 0) return 0;
  const std::size_t eol = bytes.find_first_of("\r\n");
  if (eol == std::string_view::npos) return 0;
  std::size_t first = eol + 1;  // the first line with its terminator
  if (bytes[eol] == '\r' && first < size && bytes[first] == '\n') ++first;
  const std::size_t start = kBlock - (size / 32) % 16;  // where the rest begins
  if (first >= start) return 0;
  std::string padded;
  padded.reserve(size + start - first);
  padded.append(bytes.substr(0, eol));
  padded.append(start - first, ' ');
  padded.append(bytes.substr(eol));
  read_and_compare(file, padded);
  return 0;
}
