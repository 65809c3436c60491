#include "posicast/io/table_csv.hpp"

#include <cmath>

#include <fmt/format.h>

#include "posicast/analysis/check.hpp"
#include "posicast/io/csv.hpp"

namespace posicast {

void write_csv(const Table& table, const std::string& path) {
  CsvWriter out(path, fmt::format("{}", fmt::join(table.columns, ",")));
  std::string line;
  for (const auto& row : table.rows) {
    if (row.size() != table.columns.size())
      throw Error(fmt::format("{}: row of {} cells for {} columns", path, row.size(), table.columns.size()));
    line.clear();
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) line.push_back(',');
      if (const double* v = std::get_if<double>(&row[i])) {
        if (!std::isfinite(*v)) throw Error(fmt::format("{}: refusing to write a non-finite value", path));
        fmt::format_to(std::back_inserter(line), "{}", *v);
      } else if (const std::string* s = std::get_if<std::string>(&row[i])) {
        line += *s;
      }
    }
    out.text_row(line);
  }
  out.commit();
}

}  // namespace posicast
