#pragma once
// Shaper -> drive -> plant on many axes in one pass: the three multi-channel streams
// (rt/multi_stream.hpp) composed, each sample row of every channel taken through all of them
// before the next, so the shaper's memory traffic and the drive's and the plant's arithmetic
// overlap instead of following one another in passes over the buffer.
// Channel c gives the same bits as the three streams in sequence (and so as the single-channel
// ShaperStream -> ChainStream -> PlantStream): the same operations per element, in the same order
// (a NaN's sign and payload aside, as rt/multi_stream.hpp says).
// Fused when the shaper's taps are shared with 2 to 4 delayed taps (a ZV, a ZVD, most
// two-impulse-per-edge shapers split on the grid) and the drive is shared and at most a static
// map then a rate limiter (the paper's drives); otherwise the stages run in turn over tiles of
// kTile rows. Contract as rt/multi_stream.hpp: construction moves the streams in; process(),
// step() and reset() are noexcept and allocation-free. One object per thread.
#include <cstddef>
#include <optional>

#include "posicast/rt/multi_stream.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

class PipelineMulti {
 public:
  // The streams must have the same number of channels (Status::channel_mismatch otherwise, the
  // other's count as the value) and the same dt (Status::bad_dt, the other's dt); without a
  // plant, out is the drive's output.
  static Expected<PipelineMulti> make(ShaperStreamMulti shaper, ChainStreamMulti drive,
                                      std::optional<PlantStreamMulti> plant = std::nullopt);
  // `samples` rows of every channel, interleaved [sample][channel]; in and out may be the same.
  void process(const double* in, double* out, std::size_t samples) noexcept;
  void step(const double* in, double* out) noexcept { process(in, out, 1); }
  void reset() noexcept;
  std::size_t channels() const noexcept { return shaper_.channels(); }
  // Whether process() runs the fused pass (else the stages in turn).
  bool fused() const noexcept { return fused_; }

  static constexpr std::size_t kTile = 64;  // rows per stage in turn when not fused (32 KiB of 64 channels)

 private:
  PipelineMulti(ShaperStreamMulti shaper, ChainStreamMulti drive, std::optional<PlantStreamMulti> plant);
  ShaperStreamMulti shaper_;
  ChainStreamMulti drive_;
  std::optional<PlantStreamMulti> plant_;
  bool fused_ = false;
  // The fused pass's drive: map, then (if has_slew_) the limiter of width width_ with state slew_.
  OddMap map_{-std::numeric_limits<double>::infinity(), 0.0};  // the identity, bit for bit (NaN and -0 included)
  bool has_slew_ = false;
  double width_ = 0.0;
  std::size_t slew_state_ = 0;
};

}  // namespace posicast
