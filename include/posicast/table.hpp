#pragma once
// A small table of results (numbers, text or empty cells) and its CSV output, written atomically.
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

// Numbers in shortest round-trip form; throws Error for a non-finite number or a ragged row.
void write_csv(const Table& table, const std::string& path);

}  // namespace posicast
