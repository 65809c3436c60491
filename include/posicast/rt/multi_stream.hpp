#pragma once
// Many axes at once: N channels sharing one configuration (a shaper, a drive, a plant) or each
// with its own (one shaper, one chain per channel), their samples interleaved [sample][channel]
// (sample k of channel c at in[k * N + c]), the work vectorized across channels. Channel c gives
// the same bits as a single-channel ShaperStream, ChainStream (its step(u)) or PlantStream fed
// channel c's samples alone: the same operations in the same order, lane by lane
// (tests/rt/test_multi_stream.cpp). NaN aside: where the single stream gives a NaN so does the
// multi stream, but when two NaNs (or +inf and -inf) meet in one sum, which NaN survives (its
// sign and payload) follows the operand order the vectorized code happens to use.
// Contract: dt in s, > 0; channels >= 1. Construction allocates (history, state, scratch);
// step(), process() and reset() are noexcept and allocation-free, O(channels * taps) per
// sample. One object per thread: no internal locking.
#include <cstddef>
#include <span>
#include <vector>

#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper_stream.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

class PipelineMulti;

class ShaperStreamMulti {
 public:
  // Status::bad_channels for 0 channels, else as ShaperStream::make (bad_dt, history_too_long,
  // counting the history of every channel).
  static Expected<ShaperStreamMulti> make(const Shaper& shaper, double dt, std::size_t channels,
                                          GridPlacement placement = GridPlacement::split);
#if defined(__cpp_exceptions)
  ShaperStreamMulti(const Shaper& shaper, double dt, std::size_t channels,
                    GridPlacement placement = GridPlacement::split)
      : ShaperStreamMulti(make(shaper, dt, channels, placement).value()) {}
#endif
  // One shaper per channel (channels() = shapers.size()): channel c is ShaperStream(shapers[c],
  // dt, placement), run as that stream runs, channel by channel over tiles of 32 rows (the shared
  // path above loads whole rows); shapers that all realize to the same taps take the shared path. Status::bad_channels
  // for none, else as ShaperStream::make for the first that fails (history_too_long counting every channel's history at
  // the longest delay).
  static Expected<ShaperStreamMulti> make(std::span<const Shaper> shapers, double dt,
                                          GridPlacement placement = GridPlacement::split);
  // One sample of every channel: in[c] -> out[c], c < channels(). in and out may be the same.
  void step(const double* in, double* out) noexcept;
  // `samples` samples of every channel, interleaved; in and out may be the same buffer.
  void process(const double* in, double* out, std::size_t samples) noexcept;
  void reset() noexcept;

  std::size_t channels() const noexcept { return channels_; }
  // Channel c's taps (c < channels()).
  const ShaperStream::Taps& taps(std::size_t c = 0) const noexcept { return own_.empty() ? taps_ : own_[c]; }
  std::size_t delay_samples() const noexcept { return max_delay_; }  // the longest over the channels

 private:
  friend class PipelineMulti;  // runs the shared taps fused with the drive and the plant
  ShaperStreamMulti(ShaperStream::Taps taps, std::size_t channels);
  explicit ShaperStreamMulti(std::vector<ShaperStream::Taps> own);
  static std::size_t max_delay_of(const ShaperStream::Taps& t) noexcept { return t.delay.empty() ? 0 : t.delay.back(); }

  ShaperStream::Taps taps_;              // the shared taps (own_ empty)
  std::vector<ShaperStream::Taps> own_;  // or each channel's
  std::size_t channels_;
  std::size_t max_delay_;
  std::size_t rows_;  // a power of two above the longest delay
  // Shared taps: rows_ x channels_, the last rows_ samples of every channel. Each channel's own:
  // channel c's mirrored history at [2 rows_ c, 2 rows_ (c + 1)), as ShaperStream keeps it.
  std::vector<double> history_;
  std::vector<double> scratch_;     // 2 x channels_: the even and odd partial sums (shared taps)
  std::vector<const double*> row_;  // per tap, the history row it reads this sample (shared taps)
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
  // One chain per channel (channels() = chains.size()): channel c is ChainStream(chains[c], dt).
  // Chains planned to the same stages (the same kinds of block in the same order; any
  // parameters) run vectorized with per-channel parameters; chains of different stages run as
  // one ChainStream per channel over the interleaved samples. Status::bad_channels for none,
  // else as ChainStream::make.
  static Expected<ChainStreamMulti> make(std::span<const Chain> chains, double dt);
  void step(const double* in, double* out) noexcept;  // in and out may be the same
  void process(const double* in, double* out, std::size_t samples) noexcept;
  void reset() noexcept;
  std::size_t channels() const noexcept { return channels_; }
  double dt() const noexcept { return dt_; }
  // Whether the channels run vectorized (one plan, shared or per-channel parameters) rather than
  // as one ChainStream each.
  bool vectorized() const noexcept { return lanes_.empty(); }

  // An OddMap per channel, structure of arrays.
  struct OddMaps {
    std::vector<double> z, a, hi;
    OddMap operator[](std::size_t c) const noexcept { return {z[c], a[c], hi[c]}; }
    void push_back(const OddMap& m) { z.push_back(m.z), a.push_back(m.a), hi.push_back(m.hi); }
  };
  // One stage of ChainStream's plan, applied across channels: its parameters shared (odd, sign,
  // width) or per channel (the vectors, channels() long, else empty).
  struct Op {
    // map_slew: an odd map then a rate limiter, both shared (the paper's drive), fused into one
    // pass when the plan is made.
    enum class Kind : unsigned char { odd_map, sign_map, slew, play, map_slew };
    Kind kind = Kind::odd_map;
    OddMap odd;
    SignMap sign;
    double width = 0.0;          // slew, map_slew: rate * dt; play: the backlash b
    std::size_t state = 0;       // slew, play, map_slew: the row of state_ holding each channel's output
    OddMaps odds, pos, neg;      // per channel: odd_map's maps; sign_map's two sides
    std::vector<double> widths;  // per channel: slew's or play's width
    bool shared() const noexcept { return odds.z.empty() && pos.z.empty() && widths.empty(); }
  };

 private:
  friend class PipelineMulti;
  ChainStreamMulti(std::vector<Op> ops, std::size_t states, std::size_t channels, double dt);
  ChainStreamMulti(std::vector<ChainStream> lanes, double dt);
  static std::vector<Op> ops_of(const ChainStream& one, std::size_t& states);
  static void fuse_map_slew(std::vector<Op>& ops);  // each shared odd_map + slew into one map_slew
  std::vector<Op> ops_;
  std::size_t channels_;
  std::vector<double> state_;       // one row of channels_ per stateful op
  std::vector<ChainStream> lanes_;  // chains of different stages: one stream per channel
  double dt_;
};

class PlantStreamMulti {
 public:
  static Expected<PlantStreamMulti> make(const SecondOrderPlant& plant, double dt, std::size_t channels);
  // Returns y(t_k) of every channel into out, then advances each with in[c] held (PlantStream::step).
  void step(const double* in, double* out) noexcept;
  void process(const double* in, double* out, std::size_t samples) noexcept;
  void reset() noexcept;
  std::size_t channels() const noexcept { return channels_; }
  double dt() const noexcept { return dt_; }

 private:
  friend class PipelineMulti;
  PlantStreamMulti(const PlantStream::Recurrence& k, std::size_t channels, double dt);
  PlantStream::Recurrence k_;
  std::size_t channels_;
  double dt_;
  std::vector<double> z1_, z2_;  // PlantStream's state (z1, z2) of every channel
};

}  // namespace posicast
