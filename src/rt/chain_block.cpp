#include "posicast/rt/chain_block.hpp"

#include <algorithm>
#include <cstdint>

namespace posicast {

Expected<ChainBlock> ChainBlock::make(const Shaper& shaper, const Chain& drive, const SecondOrderPlant& plant,
                                      double dt, GridPlacement placement) {
  Expected<ShaperStream> s = ShaperStream::make(shaper, dt, placement);
  if (!s) return {s.status(), s.got()};
  Expected<ChainStream> c = ChainStream::make(drive, dt);
  if (!c) return {c.status(), c.got()};
  Expected<PlantBlock> p = PlantBlock::make(plant, dt);
  if (!p) return {p.status(), p.got()};
  return ChainBlock(*std::move(s), *std::move(c), *std::move(p));
}

void ChainBlock::process(const double* in, double* out, std::size_t n) noexcept {
  // An output past the cache is streamed (PlantBlock's non-temporal rows: no read for ownership of
  // the output's lines), from its first 64-byte boundary on; the samples before it go first as a
  // block of their own.
  const auto address = reinterpret_cast<std::uintptr_t>(out);
  if (n < kStreamFrom || in == out || address % sizeof(double) != 0) return run(in, out, n, false);
  const std::size_t head = (64 - address % 64) % 64 / sizeof(double);
  run(in, out, head, false);
  run(in + head, out + head, n - head, true);
}

void ChainBlock::run(const double* in, double* out, std::size_t n, bool stream_out) noexcept {
  double* x = scratch_.data();
  const auto drive_and_plant = [&](std::size_t k, std::size_t m) noexcept {
    // The next tile's command is fetched while this one is driven, so the shaper's pass over it
    // runs from cache (the hardware prefetcher alone left it waiting on memory: 2.12 -> 1.92 ns),
    // a part of it before each part of the drive (all of it at once stalled the drive while the
    // misses queued: 1.55 -> 1.40 ns).
    constexpr std::size_t part = 256;
    for (std::size_t c = 0; c < m; c += part) {
#if defined(__GNUC__)
      for (std::size_t j = k + m + c; j < std::min(n, k + m + c + part); j += 8) __builtin_prefetch(in + j);
#endif
      drive_.process(x + c, x + c, std::min(part, m - c));
    }
    plant_.process(x, out + k, m, stream_out);
  };
  if (in != out) return shaper_.process_tiles(in, n, x, kTile, drive_and_plant);
  for (std::size_t k = 0; k < n; k += kTile) {  // each tile's input is gone once its output is written
    const std::size_t m = std::min(kTile, n - k);
    shaper_.process(in + k, x, m);
    drive_and_plant(k, m);
  }
}

void ChainBlock::reset() noexcept {
  shaper_.reset();
  drive_.reset();
  plant_.reset();
}

}  // namespace posicast
