#pragma once
// The plant over whole blocks: PlantStream's response (the same exact ZOH recurrence, its
// coefficients) computed in independent segments instead of one sample-long chain. A tile of
// kSegments x kSegmentLength samples runs the recurrence from rest in each segment, the
// segments side by side (vectorized across them); the state at each segment's start then
// follows in long double as z <- A^L z + (the previous segment's state from rest), A the
// recurrence's transition, and every output adds the free response of that start state, the
// first row of A^j (precomputed in long double) times it. So the chain of dependent operations
// is one per segment, not one per sample, and the state between segments and between calls
// carries 64 bits of mantissa (x86; where long double is double it carries 53).
// Accuracy (tests/rt/test_chain_block.cpp, 10^7 samples of the bench's command through the
// bench's chain): within 1e-12 of the maximum |y| of PlantStream's outputs and of the exact
// ZOH response; not the same bits (a sum in another order). Blocks shorter than a tile's few
// segments run PlantStream's recurrence sample by sample (the state rounded to double once);
// a block of one sample at a time is PlantStream's bits.
// Contract: dt in s, > 0. Construction allocates (the powers of A, a tile of scratch);
// process() and reset() are noexcept and allocation-free. One object per thread.
#include <cstddef>
#include <utility>
#include <vector>

#include "posicast/rt/plant.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

class PlantBlock {
 public:
  static constexpr std::size_t kSegments = 16;        // side by side: two AVX-512 vectors (two chains), four AVX2
  static constexpr std::size_t kSegmentLength = 256;  // a tile of 4096 samples, 32 KiB (128: 10 % slower in ChainBlock)
  static Expected<PlantBlock> make(const SecondOrderPlant& plant, double dt);  // Status::bad_dt
#if defined(__cpp_exceptions)
  PlantBlock(const SecondOrderPlant& plant, double dt) : PlantBlock(make(plant, dt).value()) {}  // throws Error
#endif
  // out[k] = y(t_k), the state advanced over [t_k, t_k + dt) with in[k] held, k < n, as n calls of
  // PlantStream::step would (to the accuracy above); in and out may be the same buffer. With
  // stream_out, the tiles of out that start 64-byte aligned are written with non-temporal stores
  // where the CPU has AVX-512 (the same values): for outputs far larger than the cache, which
  // then skip the read for ownership; the stores are fenced before process() returns.
  void process(const double* in, double* out, std::size_t n, bool stream_out = false) noexcept;
  // process() of one whole tile (kSegments x kSegmentLength samples) in three parts, for a caller
  // that runs other work in between (ChainBlock hides the joins under the next tile's drive):
  // start() runs the segments from rest over in (in may be overwritten after it), each join()
  // carries the state across the next of the tile's segments (kSegments of them; extra calls do
  // nothing), finish() does the joins left and writes the tile's outputs to out (with stream_out,
  // as process() does; end_streaming() then orders them). The same values as process() over that
  // tile. One tile at a time: process() and start() only after finish().
  void start(const double* in) noexcept { begin(in, kSegmentLength); }
  void join() noexcept {
    if (joined_ == kSegments) return;
    // z <- A^length z + (the segment's state from rest), in long double: the next segment's start.
    const long double* p = t_.power.data() + 4 * length_;
    const std::size_t s = joined_++;
    a1_[s] = static_cast<double>(z1_);
    a2_[s] = static_cast<double>(z2_);
    const long double n1 = (p[0] * z1_ + p[1] * z2_) + end1_[s];
    z2_ = (p[2] * z1_ + p[3] * z2_) + end2_[s];
    z1_ = n1;
  }
  void finish(double* out, bool stream_out) noexcept;
  static void end_streaming() noexcept;  // the streamed rows ordered before the caller's next stores
  void reset() noexcept { z1_ = z2_ = 0.0L; }
  // The companion-form state after the last sample, as PlantStream::state() recovers it (its
  // conditioning: there).
  PlantState state() const noexcept {
    const auto z1 = static_cast<double>(z1_), z2 = static_cast<double>(z2_);
    const auto& m = t_.k.to_x;
    return {m[0][0] * z1 + m[0][1] * z2, m[1][0] * z1 + m[1][1] * z2};
  }

 private:
  struct Tables {
    PlantStream::Recurrence k;
    std::vector<long double> power;  // A^j, j = 0 .. kSegmentLength, row-major, 4 entries each
    std::vector<double> free;        // the first row of A^j, j < kSegmentLength, 2 entries each
  };
  static Tables tables(const PlantStream::Recurrence& k);
  explicit PlantBlock(Tables&& t) : t_(std::move(t)), rest_(kSegments * kSegmentLength + 7) {}
  void tile(const double* in, double* out, std::size_t length,
            bool stream_out) noexcept;                        // kSegments segments of length
  void begin(const double* in, std::size_t length) noexcept;  // start() of segments of length
  void sample_by_sample(const double* in, double* out, std::size_t n) noexcept;

  Tables t_;
  std::vector<double> rest_;  // a tile's z1 from rest, [sample][segment], from its first 64-byte boundary
  long double z1_ = 0.0L, z2_ = 0.0L;
  // The tile in flight (begin() to finish()): its segments' length, its segments' end states from
  // rest, how many joins are done and the start states they gave.
  std::size_t length_ = 0, joined_ = kSegments;
  double end1_[kSegments] = {}, end2_[kSegments] = {}, a1_[kSegments] = {}, a2_[kSegments] = {};
};

}  // namespace posicast
