#pragma once
// The whole chain over blocks of samples: shaper -> drive (a Chain) -> plant, a tile of the block
// at a time. The shaper reads its delayed taps from the block itself (history only across block
// edges: ShaperStream::process); where the CPU has AVX-512 and the drive is of the paper's parts
// (maps and one rate limiter) the shaper and drive run in one pass, 8 samples through every stage
// in registers, else stage by stage (ChainStream::process): step()'s bits either way. The plant
// runs by segments joined in long double (PlantBlock: within 1e-12 of PlantStream, not its bits),
// a tile's joins under the next tile's pass.
// Contract: dt in s, > 0. Construction allocates (the shaper's history, the drive's plan, the
// plant's tables, a tile of scratch); process(), shape_and_drive() and reset() are noexcept and
// allocation-free.
// One object per thread: no internal locking.
#include <cstddef>
#include <utility>
#include <vector>

#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/plant_block.hpp"
#include "posicast/rt/shaper_stream.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

class ChainBlock {
 public:
  static constexpr std::size_t kTile =
      PlantBlock::kSegments * PlantBlock::kSegmentLength;  // samples a stage covers: 32 KiB
  // As ShaperStream::make, ChainStream::make and PlantBlock::make, in that order.
  static Expected<ChainBlock> make(const Shaper& shaper, const Chain& drive, const SecondOrderPlant& plant, double dt,
                                   GridPlacement placement = GridPlacement::split);
#if defined(__cpp_exceptions)
  ChainBlock(const Shaper& shaper, const Chain& drive, const SecondOrderPlant& plant, double dt,
             GridPlacement placement = GridPlacement::split)
      : ChainBlock(make(shaper, drive, plant, dt, placement).value()) {}  // throws Error
#endif
  // out[k] = the plant's y(t_k) for the command in[k], k < n: the chain ShaperStream::step ->
  // ChainStream::step -> PlantStream::step would give, to PlantBlock's accuracy; any n (the state
  // carries across calls). in and out are the same buffer or do not overlap; the shaper reads its
  // delayed taps from in only when they differ.
  void process(const double* in, double* out, std::size_t n) noexcept;
  // The shaper and the drive alone over a block, as process() feeds the plant: out[k] =
  // ChainStream::step(ShaperStream::step(in[k])), step()'s bits; the same state as process() (a
  // call of either carries on from the other's last sample but for the plant's state). in and out
  // as for process().
  void shape_and_drive(const double* in, double* out, std::size_t n) noexcept;
  void reset() noexcept;
  // process() streams its output past the cache (non-temporal stores) from this many samples on
  // (8 MiB: an output that size is past the cache before it is read again).
  static constexpr std::size_t kStreamFrom = std::size_t{1} << 20;

 private:
  enum class Plant : unsigned char { stored, streamed, none };  // what run() does with each driven tile
  void run(const double* in, double* out, std::size_t n, Plant plant) noexcept;
  // The tile [in, in + m) shaped and driven into x in one pass (every tap of the shaper in in, a
  // drive of the paper's parts, AVX-512); false where that does not apply (nothing written).
  // end: the end of the command, for the next tile's prefetch; joins: the plant has a tile in
  // flight, whose joins the pass runs as it goes.
  bool shape_and_drive_tile(const double* in, double* x, std::size_t m, const double* end, bool joins) noexcept;
  ChainBlock(ShaperStream&& s, ChainStream&& c, PlantBlock&& p)
      : shaper_(std::move(s)), drive_(std::move(c)), plant_(std::move(p)), scratch_(kTile + 7) {}
  ShaperStream shaper_;
  ChainStream drive_;
  PlantBlock plant_;
  std::vector<double> scratch_;  // a tile of the shaped, then driven, command, from its first 64-byte boundary
};

}  // namespace posicast
