#include "posicast/rt/pipeline_multi.hpp"

#include <algorithm>
#include <utility>

#include "multi_clones.hpp"

namespace posicast {

namespace {
struct Fused {
  double lead;
  const std::size_t* d;
  const double* g;
  OddMap map;
  double width;
  double* y;  // the limiter's state, a row of channels
  PlantStream::Recurrence k;
  double* z1;
  double* z2;
};

// One row: ShaperStreamMulti's shared taps (N delayed), the map, the limiter (Slew) and the plant
// (Plant) on each element in turn: per element the operations of the three streams' passes.
// The restrict parameters (kept when inlined) are what lets the compiler vectorize across
// channels without checking every pair of arrays for overlap: the history rows, the limiter's
// and the plant's state are the streams' own arrays, never the caller's in or out.
template <std::size_t N, bool Slew, bool Plant>
[[gnu::always_inline]] inline void fused_row(const double* in, double* out, std::size_t ch, double* __restrict now,
                                             const double* __restrict r0, const double* __restrict r1,
                                             const double* __restrict r2, const double* __restrict r3,
                                             double* __restrict y, double* __restrict z1, double* __restrict z2,
                                             const double* g, double lead, const OddMap map, double width,
                                             const PlantStream::Recurrence k) noexcept {
  const double t0 = g[0], t1 = g[1], t2 = N > 2 ? g[2] : 0.0, t3 = N > 3 ? g[3] : 0.0;
  for (std::size_t c = 0; c < ch; ++c) {
    const double x = in[c];
    now[c] = x;
    double even = t0 * r0[c];
    double odd = t1 * r1[c];
    if constexpr (N == 4) {
      even += t2 * r2[c];
      odd += t3 * r3[c];
    } else if constexpr (N == 3) {
      even += t2 * r2[c];
    }
    double v = map(lead * x + (even + odd));
    if constexpr (Slew) {
      const double moved = std::min(std::max(v, y[c] - width), y[c] + width);
      y[c] = v == v ? moved : y[c];
      v = y[c];
    }
    if constexpr (Plant) v = k.advance(z1[c], z2[c], v);
    out[c] = v;
  }
}

template <std::size_t N, bool Slew, bool Plant>
POSICAST_MULTI_CLONES void fused_rows(const double* in, double* out, std::size_t ch, std::size_t samples,
                                      double* history, std::size_t& head, std::size_t mask, const Fused& f) noexcept {
  static_assert(N >= 2 && N <= 4, "2 to 4 delayed taps");
  std::size_t h = head;
  for (std::size_t s = 0; s < samples; ++s, in += ch, out += ch, h = (h + 1) & mask) {
    const auto row = [&](std::size_t i) { return history + ((h - f.d[i < N ? i : 0]) & mask) * ch; };
    // The row at head is never in, out or a delayed row (delays are in [1, mask]); r2 and r3 are
    // read only for N > 2 and N > 3.
    fused_row<N, Slew, Plant>(in, out, ch, history + h * ch, row(0), row(1), row(2), row(3), f.y, f.z1, f.z2, f.g,
                              f.lead, f.map, f.width, f.k);
  }
  head = h;
}

using Kernel = void (*)(const double*, double*, std::size_t, std::size_t, double*, std::size_t&, std::size_t,
                        const Fused&) noexcept;
template <std::size_t N>
Kernel kernel_for(bool slew, bool plant) noexcept {
  if (slew) return plant ? &fused_rows<N, true, true> : &fused_rows<N, true, false>;
  return plant ? &fused_rows<N, false, true> : &fused_rows<N, false, false>;
}
}  // namespace

Expected<PipelineMulti> PipelineMulti::make(ShaperStreamMulti shaper, ChainStreamMulti drive,
                                            std::optional<PlantStreamMulti> plant) {
  const std::size_t ch = shaper.channels();
  if (drive.channels() != ch) return {Status::channel_mismatch, static_cast<double>(drive.channels())};
  if (plant && plant->channels() != ch) return {Status::channel_mismatch, static_cast<double>(plant->channels())};
  // the same step, to the bit: a drive or plant made at another dt would limit rates and
  // integrate at the wrong step
  const double dt = shaper.taps().dt;
  if (drive.dt() != dt) return {Status::bad_dt, drive.dt()};
  if (plant && plant->dt() != dt) return {Status::bad_dt, plant->dt()};
  return PipelineMulti(std::move(shaper), std::move(drive), std::move(plant));
}

PipelineMulti::PipelineMulti(ShaperStreamMulti shaper, ChainStreamMulti drive, std::optional<PlantStreamMulti> plant)
    : shaper_(std::move(shaper)), drive_(std::move(drive)), plant_(std::move(plant)) {
  using Kind = ChainStreamMulti::Op::Kind;
  const std::vector<ChainStreamMulti::Op>& ops = drive_.ops_;
  const std::size_t n = shaper_.taps_.sum_delay.size();
  // The drives the kernels know: nothing, a shared map, a shared limiter, or both (map_slew).
  fused_ = shaper_.own_.empty() && n >= 2 && n <= 4 && drive_.vectorized() && ops.size() <= 1 &&
           (ops.empty() || (ops[0].shared() && ops[0].kind != Kind::sign_map && ops[0].kind != Kind::play));
  if (!fused_ || ops.empty()) return;
  if (ops[0].kind != Kind::slew) map_ = ops[0].odd;  // odd_map or map_slew
  if (ops[0].kind != Kind::odd_map) {                // slew or map_slew
    has_slew_ = true;
    width_ = ops[0].width;
    slew_state_ = ops[0].state;
  }
}

void PipelineMulti::process(const double* in, double* out, std::size_t samples) noexcept {
  const std::size_t ch = channels();
  if (!fused_) {  // the stages in turn, a tile of rows at a time
    for (std::size_t k = 0; k < samples; k += kTile) {
      const std::size_t m = std::min(kTile, samples - k);
      double* x = out + k * ch;
      shaper_.process(in + k * ch, x, m);
      drive_.process(x, x, m);
      if (plant_) plant_->process(x, x, m);
    }
    return;
  }
  const ShaperStream::Taps& t = shaper_.taps_;
  const PlantStream::Recurrence k = plant_ ? plant_->k_ : PlantStream::Recurrence{};
  const Fused f{t.lead,
                t.sum_delay.data(),
                t.sum_gain.data(),
                map_,
                width_,
                drive_.state_.data() + slew_state_ * ch,
                k,
                plant_ ? plant_->z1_.data() : nullptr,
                plant_ ? plant_->z2_.data() : nullptr};
  const std::size_t n = t.sum_delay.size();
  const Kernel run = n == 2   ? kernel_for<2>(has_slew_, plant_.has_value())
                     : n == 3 ? kernel_for<3>(has_slew_, plant_.has_value())
                              : kernel_for<4>(has_slew_, plant_.has_value());
  run(in, out, ch, samples, shaper_.history_.data(), shaper_.head_, shaper_.rows_ - 1, f);
}

void PipelineMulti::reset() noexcept {
  shaper_.reset();
  drive_.reset();
  if (plant_) plant_->reset();
}

}  // namespace posicast
