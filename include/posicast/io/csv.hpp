#pragma once
// Streaming CSV of sampled commands: a header row, then rows "t,u" with t strictly increasing.
// Numbers are parsed with fast_float and written with fmt (shortest round-trip form).
// Errors name file:line:column.
// Contract: a reader or writer per thread; memory O(one block of 64 KiB), whatever the file's size.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "posicast/io/output.hpp"

namespace posicast {

// Parses a whole string as a finite double; nullopt for anything else (text, nan, inf, "").
std::optional<double> parse_double(std::string_view text);

struct Sample {
  double t = 0.0;
  double u = 0.0;
};

class CsvReader {
 public:
  // Opens the file ("-": standard input) and reads the header. Throws Error if it is missing,
  // empty or has no header. The input is read once, front to back (a FIFO works).
  explicit CsvReader(const std::string& path);
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  // Next row; false at end of file. Throws Error naming file:line:column on a malformed row.
  bool next(Sample& row);
  std::size_t line() const noexcept { return line_no_; }  // of the last row read
  const std::string& path() const noexcept { return path_; }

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
  double last_t_ = 0.0;
  bool read_line();
};

// Reads every row (at least one). Throws as CsvReader does.
std::vector<Sample> read_samples(const std::string& path);

// CSV rows to an Output (io/output.hpp: "-" for stdout, FIFOs and devices written directly,
// files replaced atomically on commit()). Without commit() nothing replaces the named file.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, std::string_view header);

  void row(const double* values, std::size_t n);  // throws Error on a non-finite value
  void text_row(std::string_view line);  // one pre-formatted line, without the newline
  void commit() { out_.commit(); }
  std::size_t rows_written() const noexcept { return rows_; }

 private:
  Output out_;
  std::string line_;
  std::size_t rows_ = 0;
};

}  // namespace posicast
