#pragma once
// Many axes at once: N channels sharing one configuration (a shaper, a drive, a plant), their
// samples interleaved [sample][channel] (sample k of channel c at in[k * N + c]), the work
// vectorized across channels. Channel c gives the same bits as a single-channel ShaperStream,
// ChainStream (its step(u)) or PlantStream fed channel c's samples alone: the same operations
// in the same order, lane by lane (tests/rt/test_multi_stream.cpp).
// Contract: dt in s, > 0; channels >= 1. Construction allocates (history, state, scratch);
// step(), process() and reset() are noexcept and allocation-free, O(channels * taps) per
// sample. One object per thread: no internal locking.
#include <cstddef>
#include <vector>

#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper_stream.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

class ShaperStreamMulti {
 public:
  // Status::bad_channels for 0 channels, else as ShaperStream::make (bad_dt, history_too_long,
  // counting the history of every channel).
  static Expected<ShaperStreamMulti> make(const Shaper& shaper, double dt, std::size_t channels,
                                          GridPlacement placement = GridPlacement::split);
#if defined(__cpp_exceptions)
  ShaperStreamMulti(const Shaper& shaper, double dt, std::size_t channels, GridPlacement placement = GridPlacement::split)
      : ShaperStreamMulti(make(shaper, dt, channels, placement).value()) {}
#endif
  // One sample of every channel: in[c] -> out[c], c < channels(). in and out may be the same.
  void step(const double* in, double* out) noexcept;
  // `samples` samples of every channel, interleaved; in and out may be the same buffer.
  void process(const double* in, double* out, std::size_t samples) noexcept;
  void reset() noexcept;

  std::size_t channels() const noexcept { return channels_; }
  const ShaperStream::Taps& taps() const noexcept { return taps_; }
  std::size_t delay_samples() const noexcept { return taps_.delay.empty() ? 0 : taps_.delay.back(); }

 private:
  ShaperStreamMulti(ShaperStream::Taps taps, std::size_t channels);
  ShaperStream::Taps taps_;
  std::size_t channels_;
  std::size_t rows_;             // a power of two above the longest delay
  std::vector<double> history_;  // rows_ x channels_: the last rows_ samples of every channel
  std::vector<double> scratch_;  // 2 x channels_: the even and odd partial sums
  std::vector<const double*> row_;  // per tap, the history row it reads this sample
  std::size_t head_ = 0;
};

class ChainStreamMulti {
 public:
  // Status::bad_channels, or as ChainStream::make.
  static Expected<ChainStreamMulti> make(const Chain& chain, double dt, std::size_t channels);
#if defined(__cpp_exceptions)
  ChainStreamMulti(const Chain& chain, double dt, std::size_t channels)
      : ChainStreamMulti(make(chain, dt, channels).value()) {}
#endif
  void step(const double* in, double* out) noexcept;  // in and out may be the same
  void process(const double* in, double* out, std::size_t samples) noexcept;
  void reset() noexcept;
  std::size_t channels() const noexcept { return channels_; }

  // One stage of ChainStream's plan, applied across channels.
  struct Op {
    enum class Kind : unsigned char { odd_map, sign_map, slew, play };
    Kind kind = Kind::odd_map;
    OddMap odd;
    SignMap sign;
    double width = 0.0;     // slew: rate * dt; play: the backlash b
    std::size_t state = 0;  // slew, play: the row of state_ holding each channel's output
  };

 private:
  ChainStreamMulti(std::vector<Op> ops, std::size_t states, std::size_t channels);
  std::vector<Op> ops_;
  std::size_t channels_;
  std::vector<double> state_;  // one row of channels_ per stateful op
};

class PlantStreamMulti {
 public:
  static Expected<PlantStreamMulti> make(const SecondOrderPlant& plant, double dt, std::size_t channels);
  // Returns y(t_k) of every channel into out, then advances each with in[c] held (PlantStream::step).
  void step(const double* in, double* out) noexcept;
  void process(const double* in, double* out, std::size_t samples) noexcept;
  void reset() noexcept;
  std::size_t channels() const noexcept { return channels_; }

 private:
  PlantStreamMulti(const PlantStream::Coefficients& k, std::size_t channels);
  PlantStream::Coefficients k_;
  std::size_t channels_;
  std::vector<double> x1_, x2_;
};

}  // namespace posicast
