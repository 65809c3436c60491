#pragma once
// A buffer's first 64-byte boundary: the scratch tiles the block paths keep are allocated a line's
// worth (7 doubles) longer and used from there, so that their 64-byte rows do not straddle
// two cache lines (each such load or store costs two). Private to posicast/rt.
#include <cstddef>
#include <cstdint>

namespace posicast::cache_line {

inline double* aligned(double* p) noexcept {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  return p + (64 - a % 64) % 64 / sizeof(double);  // p is 8-byte aligned (a vector of doubles)
}

}  // namespace posicast::cache_line
