#include "posicast/rt/tracking_shaper_stream.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

namespace posicast {

namespace {
constexpr double kPhaseUnits = 72057594037927936.0;  // 2^56 phase units per rad
constexpr double kMaxPhase = 240.0;  // rad: with one increment (<= pi), differences stay below 2^64 units

std::uint64_t phase_units(double rad) noexcept { return static_cast<std::uint64_t>(rad * kPhaseUnits + 0.5); }
}  // namespace

Expected<TrackingShaperStream> TrackingShaperStream::make(const Shaper& unit, double dt, double wn_min, double wn_max) {
  if (!valid::positive(dt)) return {Status::bad_dt, dt};
  if (!valid::natural_frequency(wn_min)) return {Status::bad_wn, wn_min};
  if (!valid::natural_frequency(wn_max) || wn_max < wn_min) return {Status::bad_wn, wn_max};
  if (!(wn_max * dt <= 3.141592653589793)) return {Status::bad_dt, dt};  // below Nyquist
  const double psi_max = unit.duration();
  if (psi_max > kMaxPhase) return {Status::history_too_long, psi_max};
  // The longest delay, psi_max/(wn_min dt) samples, plus the interpolation's neighbour and the
  // rounding of the increments, inside a power of two.
  const double longest = psi_max / (wn_min * dt) + 3.0;
  const double bytes_per_slot = sizeof(double) + sizeof(std::uint64_t);
  if (!(longest * bytes_per_slot <= static_cast<double>(max_history_bytes) / 2)) return {Status::history_too_long, dt};
  if (phase_units(wn_min * dt) < 1024) return {Status::history_too_long, dt};  // increments resolved to 1e-3
  const std::size_t size = std::bit_ceil(static_cast<std::size_t>(longest) + 1);
  return TrackingShaperStream(unit, dt, wn_min, wn_max, size);
}

Expected<TrackingShaperStream> TrackingShaperStream::make(ShaperType family, double zeta, double dt, double wn_min,
                                                          double wn_max, const ShaperDesign& design) {
  const Expected<Mode> mode = Mode::make(1.0, zeta);
  if (!mode) return {mode.status(), mode.got()};
  const Expected<Shaper> unit = design_shaper(family, *mode, design);
  if (!unit) return {unit.status(), unit.got()};
  return make(*unit, dt, wn_min, wn_max);
}

TrackingShaperStream::TrackingShaperStream(Shaper unit, double dt, double wn_min, double wn_max, std::size_t size)
    : unit_(std::move(unit)),
      dt_(dt),
      wn_min_(wn_min),
      wn_max_(wn_max),
      gain_(unit_.gain()),
      scale_(dt * kPhaseUnits),
      size_(size),
      u_(size, 0.0),
      phase_(size, 0) {
  for (const Impulse& p : unit_.impulses())
    if (p.t > 0.0) {
      psi_.push_back(phase_units(p.t));
      amp_.push_back(p.a);
    }
  lo_.assign(psi_.size(), 0);
  delay_.assign(psi_.size(), 0.0);
  last_wn_ = wn_max;
}

double TrackingShaperStream::step(double u, double wn) noexcept {
  if (std::isnan(wn) || wn < wn_min_ || wn > wn_max_) {
    ++clamped_;
    wn = std::isnan(wn) ? last_wn_ : std::clamp(wn, wn_min_, wn_max_);
  }
  last_wn_ = wn;
  const std::uint64_t q = static_cast<std::uint64_t>(wn * scale_ + 0.5);  // this sample's phase, exactly once
  const std::uint64_t now = phase_[head_] + q;
  head_ = (head_ + 1) & (size_ - 1);
  phase_[head_] = now;
  u_[head_] = u;
  // After reset() every phase is 0, so the slot before the first sample reads now - q: the
  // past at the first sample's frequency.
  seen_ = std::min(seen_ + 1, size_ - 1);
  // Offsets 0 .. seen_ hold a phase; inputs at offsets >= seen_ are the rest before the start.
  const auto since = [this, now](std::size_t offset) { return now - back(offset); };  // exact, wraps
  double y = gain_ * u;
  for (std::size_t i = 0; i < psi_.size(); ++i) {
    const std::uint64_t psi = psi_[i];
    std::size_t lo = std::min(lo_[i], seen_);
    while (lo < seen_ && since(lo + 1) <= psi) ++lo;  // since(lo) <= psi < since(lo + 1)
    while (lo > 0 && since(lo) > psi) --lo;
    lo_[i] = lo;
    if (lo == seen_) {  // before the first sample: the input was 0
      delay_[i] = static_cast<double>(lo) * dt_;
      y -= amp_[i] * u;
      continue;
    }
    const std::uint64_t a = since(lo);
    const double f = static_cast<double>(psi - a) / static_cast<double>(since(lo + 1) - a);  // in [0, 1)
    delay_[i] = (static_cast<double>(lo) + f) * dt_;
    const double x = input(lo) + f * (input(lo + 1) - input(lo));  // exactly input(lo) when held
    y += amp_[i] * (x - u);
  }
  return y;
}

void TrackingShaperStream::reset() noexcept {
  std::fill(u_.begin(), u_.end(), 0.0);
  std::fill(phase_.begin(), phase_.end(), std::uint64_t{0});
  std::fill(lo_.begin(), lo_.end(), std::size_t{0});
  std::fill(delay_.begin(), delay_.end(), 0.0);
  head_ = 0;
  seen_ = 0;
  clamped_ = 0;
  last_wn_ = wn_max_;
}

}  // namespace posicast
