#pragma once
// A Table as CSV, written atomically (a temporary file renamed into place).
#include <string>

#include "posicast/analysis/table.hpp"

namespace posicast {

// Numbers in shortest round-trip form; throws Error for a non-finite number or a ragged row.
void write_csv(const Table& table, const std::string& path);

}  // namespace posicast
