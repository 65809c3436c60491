#include "posicast/io/csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <fast_float/fast_float.h>
#include <fmt/format.h>

#include "posicast/analysis/check.hpp"

namespace posicast {

namespace {
// The text as it may be echoed in a one-line message: control bytes become '?', long text is cut.
std::string printable(std::string_view text) {
  std::string out;
  for (char c : text.substr(0, 60)) out.push_back(static_cast<unsigned char>(c) < 0x20 ? '?' : c);
  if (text.size() > 60) out += "...";
  return out;
}
}  // namespace

std::optional<double> parse_double(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
    text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  if (text.front() == '+') {  // fast_float follows from_chars: no '+'; and "+-1" is no number
    text.remove_prefix(1);
    if (text.empty() || text.front() == '-' || text.front() == '+') return std::nullopt;
  }
  double v = 0.0;
  const auto res = fast_float::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc{} || res.ptr != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

CsvReader::CsvReader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(fmt::format("{}: is a directory", path));
  file_.reset(path == "-" ? stdin : std::fopen(path.c_str(), "rb"));
  if (file_ == nullptr) throw Error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  if (!read_line()) throw Error(fmt::format("{}: file is empty (expected a header row, then rows t,u)", path));
  if (line_.rfind("\xEF\xBB\xBF", 0) == 0) line_.erase(0, 3);  // a UTF-8 byte-order mark
  const std::size_t comma = line_.find(',');
  if (comma != std::string::npos && parse_double(std::string_view(line_).substr(0, comma)) &&
      parse_double(std::string_view(line_).substr(comma + 1)))
    throw Error(fmt::format("{}:1:1: expected a header row (e.g. t,u) before the data, got '{}'", path,
                            printable(line_)));
}

void CsvReader::Closer::operator()(std::FILE* f) const noexcept {
  if (f != stdin) std::fclose(f);
}

// Lines end at LF, CR LF or a lone CR.
bool CsvReader::read_line() {
  line_.clear();
  bool any = false;
  for (;;) {
    if (pos_ == len_) {
      len_ = std::fread(buffer_.data(), 1, buffer_.size(), file_.get());
      pos_ = 0;
      if (len_ == 0) break;
    }
    if (skip_lf_) {
      skip_lf_ = false;
      if (buffer_[pos_] == '\n' && ++pos_ == len_) continue;
    }
    const char* begin = buffer_.data() + pos_;
    const char* end = buffer_.data() + len_;
    const char* p = begin;
    while (p != end && *p != '\n' && *p != '\r') ++p;
    line_.append(begin, p);
    any = true;
    pos_ += static_cast<std::size_t>(p - begin);
    if (p == end) continue;  // the line goes on in the next block
    skip_lf_ = *p == '\r';
    ++pos_;
    break;
  }
  if (any) ++line_no_;
  return any;
}

bool CsvReader::next(Sample& row) {
  for (;;) {
    if (!read_line()) {
      if (rows_ == 0) throw Error(fmt::format("{}: no data rows after the header (expected rows t,u)", path_));
      return false;
    }
    if (line_.find_first_not_of(" \t") != std::string::npos) break;  // skip blank lines
  }
  const std::string_view line(line_);
  const std::size_t comma = line.find(',');
  if (comma == std::string_view::npos || line.find(',', comma + 1) != std::string_view::npos)
    throw Error(fmt::format("{}:{}:1: expected 2 columns t,u, got {}", path_, line_no_,
                            std::count(line.begin(), line.end(), ',') + 1));
  const auto t = parse_double(line.substr(0, comma));
  if (!t) throw Error(fmt::format("{}:{}:1: expected a finite number for t, got '{}'", path_, line_no_, printable(line.substr(0, comma))));
  const auto u = parse_double(line.substr(comma + 1));
  if (!u) throw Error(fmt::format("{}:{}:{}: expected a finite number for u, got '{}'", path_, line_no_, comma + 2, printable(line.substr(comma + 1))));
  if (rows_ > 0 && !(*t > last_t_))
    throw Error(fmt::format("{}:{}:1: t={} is not after the previous row's t={} (t must strictly increase)",
                            path_, line_no_, *t, last_t_));
  last_t_ = *t;
  ++rows_;
  row = {*t, *u};
  return true;
}

std::vector<Sample> read_samples(const std::string& path) {
  CsvReader reader(path);
  std::vector<Sample> rows;
  Sample s;
  while (reader.next(s)) rows.push_back(s);
  return rows;
}

CsvWriter::CsvWriter(const std::string& path, std::string_view header) : out_(path) {
  out_.write(header);
  out_.write("\n");
}

void CsvWriter::row(const double* values, std::size_t n) {
  line_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i]))
      throw Error(fmt::format("{}: row {} would hold a non-finite value (the computation overflowed)",
                              out_.path(), rows_ + 1));
    if (i > 0) line_.push_back(',');
    fmt::format_to(std::back_inserter(line_), "{}", values[i]);
  }
  line_.push_back('\n');
  out_.write(line_);
  ++rows_;
}

void CsvWriter::text_row(std::string_view line) {
  out_.write(line);
  out_.write("\n");
  ++rows_;
}

}  // namespace posicast
