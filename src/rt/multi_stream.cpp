#include "posicast/rt/multi_stream.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

// The channel loops are written so that the compiler vectorizes them; on x86 the hot ones are
// cloned for AVX2 and AVX-512 and chosen at run time. None of those targets has FMA, so no
// a * b + c is fused and every lane rounds as the single-channel streams do.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define POSICAST_MULTI_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define POSICAST_MULTI_CLONES
#endif

namespace posicast {

namespace {
// out[c] = lead in[c] + r[c] with r summed as detail::delayed_sum sums (even positions in order,
// odd positions in order, then even + odd), lane by lane. rows[i]: the history row of tap i.
POSICAST_MULTI_CLONES
void shaper_sample(const double* in, double* out, std::size_t ch, double lead, const double* const* rows,
                   const double* g, std::size_t n, double* even, double* odd) noexcept {
  if (n == 0) {
    for (std::size_t c = 0; c < ch; ++c) out[c] = lead * in[c] + 0.0;
    return;
  }
  if (n == 1) {
    for (std::size_t c = 0; c < ch; ++c) out[c] = lead * in[c] + g[0] * rows[0][c];
    return;
  }
  if (n == 2) {  // a ZV: no partial sums through memory
    for (std::size_t c = 0; c < ch; ++c) out[c] = lead * in[c] + (g[0] * rows[0][c] + g[1] * rows[1][c]);
    return;
  }
  for (std::size_t c = 0; c < ch; ++c) even[c] = g[0] * rows[0][c];
  for (std::size_t c = 0; c < ch; ++c) odd[c] = g[1] * rows[1][c];
  for (std::size_t i = 2; i < n; ++i) {
    double* acc = i % 2 == 0 ? even : odd;
    const double* r = rows[i];
    for (std::size_t c = 0; c < ch; ++c) acc[c] += g[i] * r[c];
  }
  for (std::size_t c = 0; c < ch; ++c) out[c] = lead * in[c] + (even[c] + odd[c]);
}

// One op over `rows` samples of every channel (v: rows x ch, in place; y: the op's state). The
// ops are causal streams of their own, so a buffer can go through them one op at a time.
POSICAST_MULTI_CLONES
void apply(const ChainStreamMulti::Op& op, double* v, double* y, std::size_t ch, std::size_t rows) noexcept {
  using Kind = ChainStreamMulti::Op::Kind;
  const std::size_t n = ch * rows;
  switch (op.kind) {
    case Kind::odd_map:
      for (std::size_t i = 0; i < n; ++i) v[i] = op.odd(v[i]);
      return;
    case Kind::sign_map:
      for (std::size_t i = 0; i < n; ++i) v[i] = op.sign(v[i]);
      return;
    case Kind::slew:  // ChainStream's Slew and General::hold: a NaN sample holds y
      for (std::size_t r = 0; r < rows; ++r, v += ch)
        for (std::size_t c = 0; c < ch; ++c) {
          const double x = v[c];
          const double moved = std::min(std::max(x, y[c] - op.width), y[c] + op.width);
          y[c] = x == x ? moved : y[c];
          v[c] = y[c];
        }
      return;
    case Kind::play:
      for (std::size_t r = 0; r < rows; ++r, v += ch)
        for (std::size_t c = 0; c < ch; ++c) {
          const double x = v[c];
          const double moved = std::min(std::max(y[c], x - op.width), x + op.width);
          y[c] = x == x ? moved : y[c];
          v[c] = y[c];
        }
      return;
  }
}

POSICAST_MULTI_CLONES
void plant_rows(const PlantStream::Coefficients& k, double* x1, double* x2, const double* in, double* out,
                std::size_t ch, std::size_t rows) noexcept {
  for (std::size_t r = 0; r < rows; ++r, in += ch, out += ch)
    for (std::size_t c = 0; c < ch; ++c) {  // PlantStream::step, lane by lane
      const double u = in[c];
      const double y = k.c[0] * x1[c] + k.c[1] * x2[c];
      const double a = (x1[c] + k.d[0][0] * x1[c]) + (k.d[0][1] * x2[c] + k.gamma[0] * u);
      const double b = (x2[c] + k.d[1][1] * x2[c]) + (k.d[1][0] * x1[c] + k.gamma[1] * u);
      x1[c] = a;
      x2[c] = b;
      out[c] = y;
    }
}
}  // namespace

// --- ShaperStreamMulti ---

Expected<ShaperStreamMulti> ShaperStreamMulti::make(const Shaper& shaper, double dt, std::size_t channels,
                                                    GridPlacement placement) {
  if (channels == 0) return {Status::bad_channels, 0.0};
  Expected<ShaperStream::Taps> taps = ShaperStream::realize(shaper, dt, placement);
  if (!taps) return {taps.status(), taps.got()};
  const std::size_t max_delay = taps->delay.empty() ? 0 : taps->delay.back();
  const std::size_t rows = std::bit_ceil(max_delay + 1);
  if (rows > ShaperStream::max_history_bytes / sizeof(double) / channels)
    return {Status::history_too_long, static_cast<double>(rows) * static_cast<double>(channels) * sizeof(double)};
  return ShaperStreamMulti(*std::move(taps), channels);
}

ShaperStreamMulti::ShaperStreamMulti(ShaperStream::Taps taps, std::size_t channels)
    : taps_(std::move(taps)),
      channels_(channels),
      rows_(std::bit_ceil(delay_samples() + 1)),
      history_(rows_ * channels, 0.0),
      scratch_(2 * channels, 0.0),
      row_(taps_.sum_delay.size(), nullptr) {}

void ShaperStreamMulti::step(const double* in, double* out) noexcept {
  const std::size_t ch = channels_;
  double* now = history_.data() + head_ * ch;
  std::copy(in, in + ch, now);
  const std::size_t n = taps_.sum_delay.size();
  for (std::size_t i = 0; i < n; ++i)
    row_[i] = history_.data() + ((head_ - taps_.sum_delay[i]) & (rows_ - 1)) * ch;
  shaper_sample(now, out, ch, taps_.lead, row_.data(), taps_.sum_gain.data(), n, scratch_.data(), scratch_.data() + ch);
  head_ = (head_ + 1) & (rows_ - 1);
}

void ShaperStreamMulti::process(const double* in, double* out, std::size_t samples) noexcept {
  for (std::size_t k = 0; k < samples; ++k) step(in + k * channels_, out + k * channels_);
}

void ShaperStreamMulti::reset() noexcept {
  std::fill(history_.begin(), history_.end(), 0.0);
  head_ = 0;
}

// --- ChainStreamMulti ---

Expected<ChainStreamMulti> ChainStreamMulti::make(const Chain& chain, double dt, std::size_t channels) {
  if (channels == 0) return {Status::bad_channels, 0.0};
  const Expected<ChainStream> one = ChainStream::make(chain, dt);  // checks dt and plans the chain
  if (!one) return {one.status(), one.got()};
  // That stream's plan, stage by stage, in step(u)'s order.
  const ChainStream::Plan& p = one->p_;
  std::vector<Op> ops;
  std::size_t states = 0;
  const auto odd = [&ops](const OddMap& m) { ops.push_back({Op::Kind::odd_map, m, {}, 0.0, 0}); };
  const auto held = [&ops, &states](Op::Kind kind, double width) { ops.push_back({kind, {}, {}, width, states++}); };
  if (p.has_head) odd(p.head);
  if (p.has_slew) {
    held(Op::Kind::slew, p.slew.max_step);
    for (const ChainStream::Stage& s : p.rest) {
      odd(s.map);
      held(Op::Kind::slew, s.slew.max_step);
    }
  }
  if (p.has_tail) {
    if (p.general.empty()) {
      odd(p.tail);
    } else {
      for (const ChainStream::General& g : p.general) {
        ops.push_back({Op::Kind::sign_map, {}, g.map, 0.0, 0});
        if (g.kind == ChainStream::General::Kind::slew) held(Op::Kind::slew, g.width);
        if (g.kind == ChainStream::General::Kind::play) held(Op::Kind::play, g.width);
      }
    }
  }
  return ChainStreamMulti(std::move(ops), states, channels);
}

ChainStreamMulti::ChainStreamMulti(std::vector<Op> ops, std::size_t states, std::size_t channels)
    : ops_(std::move(ops)), channels_(channels), state_(states * channels, 0.0) {}

void ChainStreamMulti::step(const double* in, double* out) noexcept { process(in, out, 1); }

void ChainStreamMulti::process(const double* in, double* out, std::size_t samples) noexcept {
  if (in != out) std::copy(in, in + samples * channels_, out);
  for (const Op& op : ops_) apply(op, out, state_.data() + op.state * channels_, channels_, samples);
}

void ChainStreamMulti::reset() noexcept { std::fill(state_.begin(), state_.end(), 0.0); }

// --- PlantStreamMulti ---

Expected<PlantStreamMulti> PlantStreamMulti::make(const SecondOrderPlant& plant, double dt, std::size_t channels) {
  if (channels == 0) return {Status::bad_channels, 0.0};
  const Expected<PlantStream::Coefficients> k = PlantStream::coefficients(plant, dt);
  if (!k) return {k.status(), k.got()};
  return PlantStreamMulti(*k, channels);
}

PlantStreamMulti::PlantStreamMulti(const PlantStream::Coefficients& k, std::size_t channels)
    : k_(k), channels_(channels), x1_(channels, 0.0), x2_(channels, 0.0) {}

void PlantStreamMulti::step(const double* in, double* out) noexcept { process(in, out, 1); }

void PlantStreamMulti::process(const double* in, double* out, std::size_t samples) noexcept {
  plant_rows(k_, x1_.data(), x2_.data(), in, out, channels_, samples);
}

void PlantStreamMulti::reset() noexcept {
  std::fill(x1_.begin(), x1_.end(), 0.0);
  std::fill(x2_.begin(), x2_.end(), 0.0);
}

}  // namespace posicast
