#pragma once
// What the fuzz targets share: reading typed values from the fuzzer's bytes, front to back (so a
// seed is easy to write by hand: tests/fuzz/make_corpus.py writes the checked-in ones), and a
// check that reports a violated property and aborts (libFuzzer then saves the input as crash-*).
//
// The byte layout is part of the seeds: change it and regenerate the corpora (make_corpus.py).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace posicast::fuzz {

// Fails the run: prints what was violated and aborts. printf-style, so that it allocates nothing
// (fuzz_streams counts allocations).
#define FUZZ_CHECK(cond, ...)                                                                  \
  do {                                                                                         \
    if (!(cond)) {                                                                             \
      std::fprintf(stderr, "\nFUZZ CHECK FAILED at %s:%d: %s\n  ", __FILE__, __LINE__, #cond); \
      std::fprintf(stderr, __VA_ARGS__);                                                       \
      std::fprintf(stderr, "\n");                                                              \
      std::abort();                                                                            \
    }                                                                                          \
  } while (0)

// FUZZ_VERBOSE=1 in the environment: the targets print what they decoded (for reproducers).
inline bool verbose() noexcept {
  static const bool v = std::getenv("FUZZ_VERBOSE") != nullptr;
  return v;
}

// The largest err/tol a check met (err/tol <= 1 always holds, else the check failed), printed at
// exit when FUZZ_STATS is set: how close to its tolerance a check came, e.g. over a corpus with
// FUZZ_STATS=1 ./fuzz_streams -runs=0 corpus/. Only records, never allocates.
class Margin {
 public:
  explicit Margin(const char* name) noexcept : name_(name) {}
  ~Margin() {
    if (std::getenv("FUZZ_STATS") != nullptr) std::fprintf(stderr, "margin %s: worst err/tol %.3g\n", name_, worst_);
  }
  void record(double err, double tol) noexcept {
    if (tol > 0.0 && err / tol > worst_) worst_ = err / tol;
  }

 private:
  const char* name_;
  double worst_ = 0.0;
};

// The same bits, or both NaN (any payload): the "bit for bit" of the streams.
inline bool same_bits(double a, double b) noexcept {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Reads the input front to back; past its end every read gives 0 (so any prefix is an input).
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) noexcept : p_(data), n_(size) {}
  std::size_t left() const noexcept { return n_; }
  const std::uint8_t* data() const noexcept { return p_; }

  std::uint8_t u8() noexcept {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  std::uint16_t u16() noexcept { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() noexcept { return u16() | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() noexcept { return u32() | (static_cast<std::uint64_t>(u32()) << 32); }
  bool flag() noexcept { return (u8() & 1) != 0; }

  // Any double, NaN and infinities included: 8 bytes, little-endian IEEE 754.
  double raw() noexcept { return std::bit_cast<double>(u64()); }
  // 2 bytes: lo + (hi - lo) min(k, 65534)/65534: both ends (0 -> lo, 65534 -> hi) and the middle
  // (32767: 0 exactly for a symmetric range) are reachable.
  double in(double lo, double hi) noexcept { return lo + (hi - lo) * (std::min<unsigned>(u16(), 65534) / 65534.0); }
  // 2 bytes, log-uniform on [lo, hi] (lo > 0).
  double log_in(double lo, double hi) noexcept { return lo * std::pow(hi / lo, u16() / 65535.0); }

  // A double from a table of edge cases, a moderate range or raw bits: 1 byte, then 0, 2 or 8.
  //   0..31: the edge case table below; 32..159: in(-10, 10); 160..223: log_in(1e-12, 1e12) with a
  //   sign; 224..255: raw().
  double any() noexcept {
    const std::uint8_t sel = u8();
    if (sel < 32) return edge(sel);
    if (sel < 160) return in(-10.0, 10.0);
    if (sel < 224) return ((sel & 1) ? -1.0 : 1.0) * log_in(1e-12, 1e12);
    return raw();
  }
  static double edge(unsigned i) noexcept {
    using L = std::numeric_limits<double>;
    const double table[32] = {0.0,
                              -0.0,
                              1.0,
                              -1.0,
                              L::quiet_NaN(),
                              L::infinity(),
                              -L::infinity(),
                              L::max(),
                              -L::max(),
                              L::min(),
                              L::denorm_min(),
                              -L::denorm_min(),
                              1e-9,
                              std::nextafter(1e-9, 0.0),
                              1e9,
                              std::nextafter(1e9, 2e9),
                              0.996,
                              0.9999,
                              std::nextafter(1.0, 0.0),
                              0.5,
                              1e-300,
                              1e300,
                              1e150,
                              std::nextafter(1e150, 1e300),  // just past valid::max_width
                              L::epsilon(),
                              6.283185307179586,
                              0.25,
                              0.01,
                              1e-3,
                              100.0,
                              1e-9 / 6.283185307179586,
                              1e9 / 6.283185307179586};
    return table[i % 32];
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace posicast::fuzz
