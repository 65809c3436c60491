#pragma once
// A small table of results (numbers, text or empty cells): what sweeps and experiments return.
// Its CSV output is io/table_csv.hpp. Plain data: every row as long as `columns`.
#include <string>
#include <variant>
#include <vector>

namespace posicast {

using Cell = std::variant<std::monostate, double, std::string>;  // monostate: an empty field

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
  void add(std::vector<Cell> row) { rows.push_back(std::move(row)); }
};

}  // namespace posicast
