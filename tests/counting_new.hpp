#pragma once
// Replaces the global operator new/delete (every form, aligned ones included, so that each new
// pairs with this file's delete: ASan checks the pairing) with ones that count the allocations
// of the calling thread: test::allocations(), and the bytes they asked for: test::bytes_allocated(). Proves "no
// allocation after construction" for the real-time path (tests/rt/test_stream.cpp, tests/fuzz/fuzz_streams.cpp:
// libFuzzer's own threads do not count). Include it in exactly one translation unit of a binary: the definitions below
// are the program's replacements, not inline functions.
#include <algorithm>
#include <cstdlib>
#include <new>

namespace posicast::test {
inline thread_local long allocation_count = 0;
inline thread_local std::size_t allocated_bytes = 0;  // requested in all, a bound of the peak
inline long allocations() noexcept { return allocation_count; }
inline std::size_t bytes_allocated() noexcept { return allocated_bytes; }
}  // namespace posicast::test

namespace {
void* counted(std::size_t n) noexcept {
  ++posicast::test::allocation_count;
  posicast::test::allocated_bytes += n;
  return std::malloc(n == 0 ? 1 : n);
}
void* counted_or_throw(std::size_t n) {
  if (void* p = counted(n)) return p;
  throw std::bad_alloc();
}
void* counted_aligned(std::size_t n, std::align_val_t al) noexcept {
  ++posicast::test::allocation_count;
  posicast::test::allocated_bytes += n;
  const std::size_t a = static_cast<std::size_t>(al);
  return std::aligned_alloc(a, (std::max<std::size_t>(n, 1) + a - 1) / a * a);
}
void* counted_aligned_or_throw(std::size_t n, std::align_val_t al) {
  if (void* p = counted_aligned(n, al)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted_or_throw(n); }
void* operator new[](std::size_t n) { return counted_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned_or_throw(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned_or_throw(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return counted_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_aligned(n, a);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
