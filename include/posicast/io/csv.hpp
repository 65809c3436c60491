#pragma once
// Streaming CSV of sampled logs: a header row naming the columns, then rows with as many fields,
// the time column strictly increasing. The columns read are chosen by header name (CsvColumns)
// or by position: by default the first column is the time and the next ones the values; the
// other columns may hold anything (only the columns read must be finite numbers).
// Numbers are parsed with fast_float and written with fmt (shortest round-trip form).
// Errors name file:line:column.
// Dialects (read only; the writer always writes ',' and '.'): fields separated by ',', ';' or a
// tab, numbers with a decimal point or a decimal comma, as machines export logs (a European PLC:
// "time;sway" then "0,01;0,5"). Unless forced (CsvDialect), the reader detects them:
//   - the separator from the header: a tab if it holds one, else ';' if it holds one, else ',';
//   - the decimal mark: '.' when the separator is ',' (a comma file's commas separate fields, so
//     "0,5" there is two fields, never a decimal comma); otherwise the mark of the first number
//     read (header excluded) that has one: ',' or '.'; numbers without a mark ("12", "1e-3") read
//     the same either way. A later number with the other mark is refused (file:line:column).
// A number with a decimal comma reads to the same double as the text with '.' (bit-identical).
// Header names may be quoted ("time";"sway"): the quotes are removed ("" stands for "); a quoted
// name cannot hold the separator. A UTF-8 byte-order mark and CR LF or CR line ends are accepted.
// Contract: a reader or writer per thread; memory O(one block of 64 KiB), whatever the file's size.
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "posicast/analysis/limits.hpp"
#include "posicast/io/output.hpp"

namespace posicast {

// Parses a whole string as a finite double; nullopt for anything else (text, nan, inf, "").
// With decimal ',' the decimal mark is a comma ("0,5"), and "0.5" is refused.
std::optional<double> parse_double(std::string_view text, char decimal = '.');

struct Sample {
  double t = 0.0;
  double u = 0.0;
};

// The separator and decimal mark, each detected (nullopt) or forced. A forced separator the header
// does not hold, or a number with the other decimal mark, is refused naming file:line:column and
// what was expected.
struct CsvDialect {
  std::optional<char> delimiter;  // ',', ';' or '\t'
  std::optional<char> decimal;    // '.' or ','; a decimal comma with the ',' separator is refused
};

// Which columns to read: the time column and the value columns, each by its header name, or
// (nullopt) by position: the time the first column, each unnamed value the next column not yet
// taken, in order. Default: time and one value, the first two columns.
struct CsvColumns {
  std::optional<std::string> time;
  std::vector<std::optional<std::string>> values{std::nullopt};
  // A multi-rate log (a camera at 30 Hz in a 100 Hz log) leaves cells empty: with skip_empty a
  // row with a blank value cell is skipped rather than refused (its time must still be a number
  // and increase); text in a value cell is still an error.
  bool skip_empty = false;
  CsvDialect dialect{};
};

class CsvReader {
 public:
  // Opens the file ("-": standard input) and reads the header. Throws Error if it is missing,
  // empty, has no header (a first row of numbers only), too few columns, or no column of a name
  // asked for (the message lists the header's). The input is read once, front to back (a FIFO works).
  explicit CsvReader(const std::string& path, const CsvColumns& columns = {});
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  // Next row (t and the first value column); false at end of file. Throws Error naming
  // file:line:column on a malformed row.
  bool next(Sample& row);
  // Next row: t and every value column, in the order asked (values.size() == value_columns()).
  bool next(double& t, std::span<double> values);
  std::size_t value_columns() const noexcept { return value_index_.size(); }
  // The header names of the time and value columns read.
  const std::vector<std::string>& names() const noexcept { return names_; }
  std::size_t line() const noexcept { return line_no_; }  // of the last row read
  const std::string& path() const noexcept { return path_; }
  // The separator, and the decimal mark once known (nullopt while no number read had one).
  CsvDialect dialect() const noexcept;

 private:
  std::string path_;
  struct Closer {  // closes what it opened, never stdin
    void operator()(std::FILE* f) const noexcept;
  };
  // Owned from the moment it is opened, so a constructor that throws (an empty file, no header)
  // still closes it.
  std::unique_ptr<std::FILE, Closer> file_;
  std::string line_;
  std::vector<char> buffer_ = std::vector<char>(1 << 16);  // read in blocks, split lines in memory
  std::size_t pos_ = 0;
  std::size_t len_ = 0;
  bool skip_lf_ = false;  // the last line ended with CR: a LF right after it belongs to it
  std::size_t line_no_ = 0;
  std::size_t rows_ = 0;
  std::size_t fields_ = 0;  // of the header: every row has as many
  std::size_t time_index_ = 0;
  std::vector<std::size_t> value_index_;
  std::vector<std::string> names_;       // time first
  std::vector<std::string_view> cells_;  // the current row's fields
  bool skip_empty_ = false;
  char delimiter_ = ',';
  char decimal_ = 0;  // 0: not yet known
  bool decimal_forced_ = false;
  std::size_t decimal_line_ = 0;  // where it was detected
  void set_dialect(const CsvDialect& dialect);
  std::optional<double> number(std::size_t i);
  std::string mark_hint(std::size_t i) const;
  bool seen_t_ = false;  // a row's time was read (last_t_ holds it)
  double last_t_ = 0.0;
  bool read_line();
  bool read_row();
};

// Reads every row (at least one) of the time and the one value column. Throws as CsvReader does.
std::vector<Sample> read_samples(const std::string& path, const CsvColumns& columns = {});

// A whole log: the time column and the value columns asked for, as parallel arrays.
struct CsvLog {
  std::vector<double> t;
  std::vector<std::vector<double>> values;  // one per value column, each as long as t
  std::vector<std::string> names;           // the time column's name, then the values'
};
// Throws LimitError naming in (the path) and max_rows past max_rows rows, before reading more.
CsvLog read_log(const std::string& path, const CsvColumns& columns, std::size_t max_rows = limits::log_rows);

// CSV rows to an Output (io/output.hpp: "-" for stdout, FIFOs and devices written directly,
// files replaced atomically on commit()). Without commit() nothing replaces the named file.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, std::string_view header);

  void row(const double* values, std::size_t n);  // throws Error on a non-finite value
  void text_row(std::string_view line);           // one pre-formatted line, without the newline
  void commit() { out_.commit(); }
  std::size_t rows_written() const noexcept { return rows_; }

 private:
  Output out_;
  std::string line_;
  std::size_t rows_ = 0;
};

}  // namespace posicast
