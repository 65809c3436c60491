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

std::optional<double> parse_double(std::string_view text, char decimal) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  if (text.front() == '+') {  // fast_float follows from_chars: no '+'; and "+-1" is no number
    text.remove_prefix(1);
    if (text.empty() || text.front() == '-' || text.front() == '+') return std::nullopt;
  }
  double v = 0.0;
  const fast_float::parse_options options{fast_float::chars_format::general, decimal};
  const auto res = fast_float::from_chars_advanced(text.data(), text.data() + text.size(), v, options);
  if (res.ec != std::errc{} || res.ptr != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

namespace {
// The fields of a line separated by `delimiter` (views into it).
void split(std::string_view line, char delimiter, std::vector<std::string_view>& out) {
  out.clear();
  for (;;) {
    const std::size_t comma = line.find(delimiter);
    out.push_back(line.substr(0, comma));
    if (comma == std::string_view::npos) return;
    line.remove_prefix(comma + 1);
  }
}

// A header name: trimmed, and a quoted name ("time", with "" for ") unquoted.
std::string header_name(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (s.size() < 2 || s.front() != '"' || s.back() != '"') return std::string(s);
  std::string name;
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    name.push_back(s[i]);
    if (s[i] == '"' && s[i + 1] == '"') ++i;
  }
  return name;
}

std::string_view delimiter_name(char d) { return d == '\t' ? "a tab" : d == ';' ? "';'" : "','"; }

bool any_number(std::string_view cell) { return parse_double(cell, '.') || parse_double(cell, ','); }
}  // namespace

// The separator (forced, or the header's: a tab, else ';', else ','), then the decimal mark.
void CsvReader::set_dialect(const CsvDialect& dialect) {
  if (dialect.delimiter) {
    delimiter_ = *dialect.delimiter;
    if (line_.find(delimiter_) == std::string::npos)
      throw Error(fmt::format("{}:1:1: expected the header's fields separated by {} (forced), got '{}'", path_,
                              delimiter_name(delimiter_), printable(line_)));
  } else {
    delimiter_ = line_.find('\t') != std::string::npos ? '\t' : line_.find(';') != std::string::npos ? ';' : ',';
  }
  decimal_forced_ = dialect.decimal.has_value();
  decimal_ = dialect.decimal ? *dialect.decimal : delimiter_ == ',' ? '.' : 0;
  if (decimal_ == ',' && delimiter_ == ',')
    throw Error(fmt::format("{}: a decimal comma cannot go with fields separated by ','", path_));
}

CsvDialect CsvReader::dialect() const noexcept {
  CsvDialect d{delimiter_, std::nullopt};
  if (decimal_ != 0) d.decimal = decimal_;
  return d;
}

// Cell i as a number; the first cell with a decimal mark decides one not known yet.
std::optional<double> CsvReader::number(std::size_t i) {
  const std::string_view cell = cells_[i];
  if (decimal_ == 0) {
    decimal_ = cell.find(',') != std::string_view::npos ? ',' : cell.find('.') != std::string_view::npos ? '.' : 0;
    decimal_line_ = line_no_;
  }
  return parse_double(cell, decimal_ == 0 ? '.' : decimal_);
}

// Why cell i is no number, when it holds the other decimal mark: "" or " (the decimal mark is ...)".
std::string CsvReader::mark_hint(std::size_t i) const {
  if (decimal_ == 0 || cells_[i].find(decimal_ == '.' ? ',' : '.') == std::string_view::npos) return "";
  if (decimal_forced_) return fmt::format(" (the decimal mark is forced to '{}')", decimal_);
  return fmt::format(" (the decimal mark is '{}', as detected at line {})", decimal_, decimal_line_);
}

CsvReader::CsvReader(const std::string& path, const CsvColumns& columns)
    : path_(path), skip_empty_(columns.skip_empty) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(fmt::format("{}: is a directory", path));
  file_.reset(path == "-" ? stdin : std::fopen(path.c_str(), "rb"));
  if (file_ == nullptr) throw Error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  if (!read_line()) throw Error(fmt::format("{}: file is empty (expected a header row, then rows t,u)", path));
  if (line_.rfind("\xEF\xBB\xBF", 0) == 0) line_.erase(0, 3);  // a UTF-8 byte-order mark
  set_dialect(columns.dialect);
  split(line_, delimiter_, cells_);
  if (std::all_of(cells_.begin(), cells_.end(), any_number))
    throw Error(
        fmt::format("{}:1:1: expected a header row (e.g. t,u) before the data, got '{}'", path, printable(line_)));
  fields_ = cells_.size();
  std::vector<std::string> header;
  for (std::string_view c : cells_) header.push_back(header_name(c));
  std::vector<bool> taken(fields_, false);
  const auto by_name = [&](const std::string& name) {
    const auto i = static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    if (i == fields_) {
      std::string list;
      for (const std::string& h : header) list += (list.empty() ? "" : ", ") + h;
      throw Error(fmt::format("{}:1: no column '{}' (the header has: {})", path, printable(name), printable(list)));
    }
    if (std::count(header.begin(), header.end(), name) > 1)
      throw Error(fmt::format("{}:1: column '{}' is ambiguous: the header has it {} times", path, printable(name),
                              std::count(header.begin(), header.end(), name)));
    if (taken[i] && i == time_index_)
      throw Error(fmt::format("{}:1: column '{}' is the time column{}", path, printable(name),
                              columns.time ? "" : " (the first, when no time column is named)"));
    if (taken[i]) throw Error(fmt::format("{}:1: column '{}' is asked for twice", path, printable(name)));
    taken[i] = true;
    return i;
  };
  const auto next_free = [&] {
    std::size_t i = 0;
    while (i < fields_ && taken[i]) ++i;
    if (i == fields_)
      throw Error(fmt::format("{}:1: expected at least {} columns ({}), the header has {}", path,
                              1 + columns.values.size(), columns.values.size() == 1 ? "t,u" : "time and values",
                              fields_));
    taken[i] = true;
    return i;
  };
  // The time column first (by name, else the first), then the named columns, so that position
  // fills the rest: a value column named like the time column is refused (it used to be read as
  // the value, the time then coming silently from another column).
  time_index_ = columns.time ? by_name(*columns.time) : next_free();
  value_index_.assign(columns.values.size(), 0);
  for (std::size_t k = 0; k < columns.values.size(); ++k)
    if (columns.values[k]) value_index_[k] = by_name(*columns.values[k]);
  for (std::size_t k = 0; k < columns.values.size(); ++k)
    if (!columns.values[k]) value_index_[k] = next_free();
  names_ = {header[time_index_]};
  for (std::size_t i : value_index_) names_.push_back(header[i]);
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
  double u = 0.0;
  double t = 0.0;
  if (!next(t, std::span<double>(&u, value_index_.empty() ? 0 : 1))) return false;
  row = {t, u};
  return true;
}

bool CsvReader::next(double& t_out, std::span<double> values) {
  while (read_row()) {
    const auto column = [this](std::size_t i) {  // 1-based column of field i
      return static_cast<std::size_t>(cells_[i].data() - line_.data()) + 1;
    };
    const auto t = number(time_index_);
    if (!t)
      throw Error(fmt::format("{}:{}:{}: expected a finite number for {}, got '{}'{}", path_, line_no_,
                              column(time_index_),
                              fields_ == 2 && time_index_ == 0 ? "t" : "the time " + printable(names_[0]),
                              printable(cells_[time_index_]), mark_hint(time_index_)));
    if (seen_t_ && !(*t > last_t_))
      throw Error(fmt::format("{}:{}:{}: t={} is not after the previous row's t={} (t must strictly increase)", path_,
                              line_no_, column(time_index_), *t, last_t_));
    seen_t_ = true;
    last_t_ = *t;
    const auto blank = [this](std::size_t i) { return cells_[i].find_first_not_of(" \t") == std::string_view::npos; };
    if (skip_empty_ &&
        std::any_of(value_index_.begin(), value_index_.begin() + static_cast<std::ptrdiff_t>(values.size()), blank))
      continue;  // a row of another rate's samples
    for (std::size_t k = 0; k < values.size(); ++k) {
      const std::size_t i = value_index_[k];
      const auto v = number(i);
      if (!v)
        throw Error(fmt::format("{}:{}:{}: expected a finite number for {}, got '{}'{}", path_, line_no_, column(i),
                                fields_ == 2 && i == 1 ? "u" : printable(names_[k + 1]), printable(cells_[i]),
                                mark_hint(i)));
      values[k] = *v;
    }
    ++rows_;
    t_out = *t;
    return true;
  }
  if (rows_ == 0) throw Error(fmt::format("{}: no data rows after the header (expected rows t,u)", path_));
  return false;
}

// The next non-blank line, split into fields (as many as the header's); false at end of file.
bool CsvReader::read_row() {
  do {
    if (!read_line()) return false;
  } while (line_.find_first_not_of(" \t") == std::string::npos);  // skip blank lines
  split(line_, delimiter_, cells_);
  if (cells_.size() != fields_)
    throw Error(fmt::format("{}:{}:1: expected {} columns as in the header ({}), got {}", path_, line_no_, fields_,
                            fields_ == 2 ? "t,u" : "one per name", cells_.size()));
  return true;
}

std::vector<Sample> read_samples(const std::string& path, const CsvColumns& columns) {
  if (columns.values.size() != 1) throw Error("read_samples reads one value column");
  CsvReader reader(path, columns);
  std::vector<Sample> rows;
  Sample s;
  while (reader.next(s)) rows.push_back(s);
  return rows;
}

CsvLog read_log(const std::string& path, const CsvColumns& columns, std::size_t max_rows) {
  CsvReader reader(path, columns);
  CsvLog log;
  log.names = reader.names();
  log.values.resize(reader.value_columns());
  std::vector<double> row(reader.value_columns());
  double t = 0.0;
  while (reader.next(t, row)) {
    require_within("in", path, static_cast<double>(log.t.size() + 1), "rows or more (a log is read whole)", "max_rows",
                   max_rows);
    log.t.push_back(t);
    for (std::size_t k = 0; k < row.size(); ++k) log.values[k].push_back(row[k]);
  }
  return log;
}

CsvWriter::CsvWriter(const std::string& path, std::string_view header) : out_(path) {
  out_.write(header);
  out_.write("\n");
}

void CsvWriter::row(const double* values, std::size_t n) {
  line_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i]))
      throw Error(
          fmt::format("{}: row {} would hold a non-finite value (the computation overflowed)", out_.path(), rows_ + 1));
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
