#include "posicast/rt/chain_stream.hpp"

#include <cstdint>
#include <limits>
#include <type_traits>
#include <variant>

#include "multi_clones.hpp"
#include "posicast/rt/detail/compat.hpp"
#include "slew8.hpp"

namespace posicast {

OddMap OddMap::fuse(std::span<const OddMap> run) noexcept {
  OddMap m;
  for (const OddMap& f : run) m = m.then(f);
  // In floating point then()'s threshold z2 - a1 can sit an ulp from where t + a1 <= z2 switches,
  // and past an inverse dead-zone an ulp of input is a jump of d_m. So place z exactly: the maps
  // in sequence give 0 on [0, z*] and nowhere above (each is monotone), and z* is found by
  // bisection on the bit patterns of the non-negative doubles, which are ordered like the values.
  const auto zero = [&](double t) {
    for (const OddMap& f : run) t = f(t);
    return t == 0.0;
  };
  const double inf = std::numeric_limits<double>::infinity();
  if (zero(inf)) {
    m.z = inf;
    return m;
  }
  std::uint64_t lo = 0;                                     // zero(0) holds: every map keeps 0
  std::uint64_t up = detail::bit_cast<std::uint64_t>(inf);  // zero(inf) does not
  while (up - lo > 1) {
    const std::uint64_t mid = lo + (up - lo) / 2;
    (zero(detail::bit_cast<double>(mid)) ? lo : up) = mid;
  }
  m.z = detail::bit_cast<double>(lo);
  return m;
}

OddMap OddMap::then(const OddMap& next) const noexcept {
  // For t > z this map gives u = min(t + a, hi) > 0; next zeroes u <= next.z, i.e. t + a <= next.z
  // (or every t if hi <= next.z), and otherwise gives min(u + next.a, next.hi).
  const double inf = std::numeric_limits<double>::infinity();
  // Dead-zones whose widths add up past DBL_MAX make the sum of offsets -inf, and inf + -inf would
  // turn the one input they pass (+-inf) into NaN: a finite offset that large maps inf to inf, as
  // the blocks in sequence do (and the threshold is then DBL_MAX or more).
  const double offset = std::max(a + next.a, -std::numeric_limits<double>::max());
  return {hi <= next.z ? inf : std::max(z, next.z - a), offset, std::min(hi + next.a, next.hi)};
}

SignMap SignMap::fuse(std::span<const SignMap> run) {
  // Every map keeps signs and maps 0 to 0, so on x > 0 the run is the run of the positive sides
  // and on x < 0 the run of the negative sides: each is an odd map's half, fused as OddMap::fuse.
  std::vector<OddMap> pos;
  std::vector<OddMap> neg;
  pos.reserve(run.size());
  neg.reserve(run.size());
  for (const SignMap& m : run) {
    pos.push_back(m.pos);
    neg.push_back(m.neg);
  }
  return {OddMap::fuse(pos), OddMap::fuse(neg)};
}

Expected<ChainStream> ChainStream::make(const Chain& chain, double dt) {
  if (!valid::positive(dt)) return {Status::bad_dt, dt};
  return ChainStream(plan(chain, dt));
}

namespace {
bool odd_chain(const Chain& chain) noexcept {
  for (const Block& b : chain.blocks())
    if (std::holds_alternative<AsymmetricDeadZone>(b) || std::holds_alternative<Backlash>(b)) return false;
  return true;
}
}  // namespace

ChainStream::Plan ChainStream::plan(const Chain& chain, double dt) {
  Plan p;
  if (!odd_chain(chain)) {  // every block on the general stages, each run of static blocks one SignMap
    std::vector<SignMap> run;
    for (const Block& b : chain.blocks()) {
      std::visit(
          [&](const auto& blk) {
            using T = std::decay_t<decltype(blk)>;
            if constexpr (std::is_same_v<T, RateLimiter> || std::is_same_v<T, Backlash>) {
              General g;
              g.map = SignMap::fuse(run);
              if constexpr (std::is_same_v<T, RateLimiter>) {
                g.kind = General::Kind::slew;
                g.width = blk.rate() * dt;
              } else {
                g.kind = General::Kind::play;
                g.width = blk.b();
              }
              p.blocks.push_back({SignMap{}, -1, static_cast<std::ptrdiff_t>(p.general.size())});
              p.general.push_back(g);
              run.clear();
            } else if constexpr (std::is_same_v<T, AsymmetricDeadZone>) {
              run.push_back(SignMap::of(blk));
              p.blocks.push_back({run.back()});
            } else {
              run.push_back(SignMap::of(OddMap::of(blk)));
              p.blocks.push_back({run.back()});
            }
          },
          b);
    }
    if (const SignMap m = SignMap::fuse(run); !m.identity()) p.general.push_back({m});
    p.has_tail = !p.general.empty();
    return p;
  }
  std::vector<OddMap> run;  // the static blocks since the last rate limiter
  for (const Block& b : chain.blocks()) {
    std::visit(
        [&](const auto& blk) {
          using T = std::decay_t<decltype(blk)>;
          if constexpr (std::is_same_v<T, RateLimiter>) {
            const Slew s{blk.rate() * dt};
            const OddMap m = OddMap::fuse(run);
            if (!p.has_slew) {
              p.head = m;
              p.has_head = !m.identity();
              p.slew = s;
              p.has_slew = true;
            } else {
              p.rest.push_back({m, s});
            }
            p.blocks.push_back({SignMap{}, static_cast<std::ptrdiff_t>(p.rest.size())});
            run.clear();
          } else if constexpr (std::is_same_v<T, AsymmetricDeadZone> || std::is_same_v<T, Backlash>) {
            // not reached: such a chain is planned on the general stages above
          } else {
            run.push_back(OddMap::of(blk));
            p.blocks.push_back({SignMap::of(run.back())});
          }
        },
        b);
  }
  const OddMap m = OddMap::fuse(run);
  if (!p.has_slew) {
    p.head = m;
    p.has_head = !m.identity();
  } else {
    p.tail = m;
    p.has_tail = !m.identity();
  }
  return p;
}

double ChainStream::step(double u, double* stage_out) noexcept {
  if (stage_out == nullptr) return step(u);
  for (std::size_t i = 0; i < p_.blocks.size(); ++i) {
    const BlockStep& b = p_.blocks[i];
    if (b.general >= 0) u = p_.general[static_cast<std::size_t>(b.general)].hold(u);
    else u = b.slew < 0 ? b.map(u) : slew_of(b.slew)(u);
    stage_out[i] = u;
  }
  return u;
}

namespace {
constexpr std::size_t kChunk = 512;  // the samples one pass of a stage covers: 4 KiB, in L1
constexpr std::size_t kRun = 16;     // the samples one at-rest check covers

// A static map over a chunk; vectorized (the map has no state), the same operations as step().
template <class Map>
POSICAST_MULTI_CLONES void map_chunk(const Map m, const double* in, double* out, std::size_t n) noexcept {
  for (std::size_t k = 0; k < n; ++k) out[k] = m(in[k]);
}

#if defined(__GNUC__)
using V4 = double __attribute__((vector_size(32)));     // GCC/Clang vector extension: one AVX2 register, two SSE2
using M4 = long long __attribute__((vector_size(32)));  // a comparison's lanes: -1 or 0
// Vectors only inside the functions below, never passed or returned (their ABI differs between
// the clones' targets).
#define POSICAST_LOAD4(v, p) __builtin_memcpy(&(v), (p), sizeof(V4))
#define POSICAST_ALL4(m) (((m)[0] & (m)[1] & (m)[2] & (m)[3]) != 0)
#endif

// Whether a rate limiter of step s at output y leaves x[0..kRun) as it is: each sample within s of
// the one before (y before the first; a NaN sample or bound fails, and goes sample by sample).
// Then the clamp returns its operand at every sample: step()'s bits. (y is not reloaded from
// x[-1]: a load across the outputs just stored would wait for them.)
[[gnu::always_inline]] inline bool slew_rests(const double* x, double y, double s) noexcept {
#if defined(__GNUC__)
  M4 ok = ~M4{};
  for (std::size_t j = 0; j < kRun; j += 4) {
    V4 v, prev;
    POSICAST_LOAD4(v, x + j);
    if (j == 0) prev = V4{y, x[0], x[1], x[2]};
    else POSICAST_LOAD4(prev, x + j - 1);
    ok &= (v >= prev - s) & (v <= prev + s);
  }
  return POSICAST_ALL4(ok);
#else
  bool ok = true;
  for (std::size_t j = 0; j < kRun; ++j) {
    const double prev = j == 0 ? y : x[j - 1];
    ok &= (x[j] >= prev - s) & (x[j] <= prev + s);
  }
  return ok;
#endif
}

// Whether a backlash of play b at output y leaves y where it is over x[0..kRun): every sample NaN
// (held) or within b of y.
[[gnu::always_inline]] inline bool play_rests(const double* x, double y, double b) noexcept {
#if defined(__GNUC__)
  M4 ok = ~M4{};
  for (std::size_t j = 0; j < kRun; j += 4) {
    V4 v;
    POSICAST_LOAD4(v, x + j);
    ok &= (v != v) | (~(y < v - b) & ~(v + b < y));
  }
  return POSICAST_ALL4(ok);
#else
  bool ok = true;
  for (std::size_t j = 0; j < kRun; ++j) ok &= (x[j] != x[j]) | (!(y < x[j] - b) & !(x[j] + b < y));
  return ok;
#endif
}

// Whether a rate limiter of step s (finite, > 0) at output y ramps through all of x[0..kRun), and
// then its outputs in place: every sample moves it by a full step one way, as step() would, and
// the run's outputs are then y + i d (d = fl(y +- s) - y: within a binade the steps round alike).
// The candidates are checked against the clamp's own operations, fl(Y_{i-1} +- s) == Y_i and the
// branch it takes (NaN samples fail), so a run that passes has step()'s values, and its bits: with
// s finite and > 0 neither side computes a -0. Else x is untouched.
[[gnu::always_inline]] inline bool slew_ramps(double* x, double y, double s) noexcept {
  const bool up = y < x[0];
  const double d = (up ? y + s : y - s) - y;
#if defined(__GNUC__)
  const V4 lane = V4{0.0, 1.0, 2.0, 3.0};
  M4 ok = ~M4{};
  for (std::size_t j = 0; j < kRun; j += 4) {
    const V4 i = lane + static_cast<double>(j);
    const V4 prev = y + i * d, next = y + (i + 1.0) * d;  // Y_{i-1} (y in the first lane), Y_i
    V4 v;
    POSICAST_LOAD4(v, x + j);
    ok &= up ? (prev + s == next) & (next < v) & ~(v < prev - s) : (prev - s == next) & (v < next);
  }
  if (!POSICAST_ALL4(ok)) return false;
  for (std::size_t j = 0; j < kRun; j += 4) {  // from registers: a wide reload of narrow stores waits for them
    const V4 next = y + (lane + static_cast<double>(j + 1)) * d;
    __builtin_memcpy(x + j, &next, sizeof next);
  }
  return true;
#else
  double next[kRun];
  for (std::size_t j = 0; j < kRun; ++j) {
    const double prev = y + static_cast<double>(j) * d;
    next[j] = y + static_cast<double>(j + 1) * d;
    const bool ok =
        up ? (prev + s == next[j]) & (next[j] < x[j]) & !(x[j] < prev - s) : (prev - s == next[j]) & (x[j] < next[j]);
    if (!ok) return false;
  }
  std::copy(next, next + kRun, x);
  return true;
#endif
}

// A rate limiter of step s over x[0..n) in place, y its output: runs at rest pass unchanged, the
// full-step ramps are written from a vectorized check, the others go sample by sample.
POSICAST_MULTI_CLONES void slew_chunk(double& y_out, double s, double* x, std::size_t n) noexcept {
  double y = y_out;
  const auto one = [&](double& v) { slew::one(y, s, v); };
  // The ramps' check needs a finite step > 0 (slew_ramps).
  const bool may_ramp = s > 0.0 && s < std::numeric_limits<double>::infinity();
  std::size_t k = 0;
  if (n > 0) one(x[k++]);
  for (; k + kRun <= n; k += kRun) {
    if (slew_rests(x + k, y, s) || (may_ramp && slew_ramps(x + k, y, s))) {
      y = x[k + kRun - 1];
      continue;
    }
    for (std::size_t j = 0; j < kRun; ++j) one(x[k + j]);
  }
  for (; k < n; ++k) one(x[k]);
  y_out = y;
}

#if defined(POSICAST_SLEW_AVX512)
// slew_chunk on AVX-512 (slew8.hpp): the same three cases, each decided exactly as there, and the
// runs that ramp then rest or rest then ramp too, so the same bits.
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq")
void slew_chunk_avx512(double& y_out, double s, double* x, std::size_t n) noexcept {
  slew::Slew8 limiter(y_out, s);
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    bool moved = false;
    const slew::V8 o = limiter.run(slew::load8(x + k), x + k, moved);
    if (moved) slew::store8(x + k, o);
  }
  double y = limiter.y();
  for (; k < n; ++k) slew::one(y, s, x[k]);
  y_out = y;
}
#pragma GCC pop_options
#endif

// A backlash of play b over x[0..n) in place, y its output: runs at rest are y throughout.
POSICAST_MULTI_CLONES void play_chunk(double& y_out, double b, double* x, std::size_t n) noexcept {
  double y = y_out;
  const auto one = [&](double& v) {
    if (v == v) y = std::min(std::max(y, v - b), v + b);
    v = y;
  };
  std::size_t k = 0;
  for (; k + kRun <= n; k += kRun) {
    if (play_rests(x + k, y, b)) {
      std::fill(x + k, x + k + kRun, y);
      continue;
    }
    for (std::size_t j = 0; j < kRun; ++j) one(x[k + j]);
  }
  for (; k < n; ++k) one(x[k]);
  y_out = y;
}

void copy_chunk(const double* in, double* out, std::size_t n) noexcept {
  if (in != out) std::copy(in, in + n, out);
}

// A rate limiter over a chunk: the AVX-512 form where the CPU has it, else the clones.
void slew_run(double& y, double s, double* x, std::size_t n) noexcept {
#if defined(POSICAST_SLEW_AVX512)
  if (slew::avx512()) return slew_chunk_avx512(y, s, x, n);
#endif
  slew_chunk(y, s, x, n);
}
}  // namespace

// Stage by stage over a chunk: each stage sees the samples the one before gave, in order, as in
// step(), so the chunk gets step()'s bits.
void ChainStream::run_paper(const OddMap& h, bool has_head, Slew& slew, bool has_slew, const OddMap& t, bool has_tail,
                            const double* in, double* out, std::size_t n) noexcept {
  for (std::size_t c = 0; c < n; c += kChunk) {
    const std::size_t m = std::min(kChunk, n - c);
    double* x = out + c;
    if (has_head) map_chunk(h, in + c, x, m);
    else copy_chunk(in + c, x, m);
    if (has_slew) slew_run(slew.y, slew.max_step, x, m);
    if (has_tail) map_chunk(t, x, x, m);
  }
}

void ChainStream::process(const double* in, double* out, std::size_t n) noexcept {
  if (p_.rest.empty() && p_.general.empty())
    return run_paper(p_.head, p_.has_head, p_.slew, p_.has_slew, p_.tail, p_.has_tail, in, out, n);
  for (std::size_t c = 0; c < n; c += kChunk) {
    const std::size_t m = std::min(kChunk, n - c);
    double* x = out + c;
    if (!p_.general.empty()) {  // the general stages: all of the chain
      copy_chunk(in + c, x, m);
      for (General& g : p_.general) {
        map_chunk(g.map, x, x, m);
        if (g.kind == General::Kind::slew) slew_run(g.y, g.width, x, m);
        else if (g.kind == General::Kind::play) play_chunk(g.y, g.width, x, m);
      }
      continue;
    }
    if (p_.has_head) map_chunk(p_.head, in + c, x, m);
    else copy_chunk(in + c, x, m);
    slew_run(p_.slew.y, p_.slew.max_step, x, m);  // rest is not empty: there is a first limiter
    for (Stage& s : p_.rest) {
      map_chunk(s.map, x, x, m);
      slew_run(s.slew.y, s.slew.max_step, x, m);
    }
    if (p_.has_tail) map_chunk(p_.tail, x, x, m);
  }
}

void ChainStream::process(const double* in, double* out, std::size_t n, double* const* stage_out) noexcept {
  for (std::size_t c = 0; c < n; c += kChunk) {
    const std::size_t m = std::min(kChunk, n - c);
    double* x = out + c;
    copy_chunk(in + c, x, m);
    for (std::size_t i = 0; i < p_.blocks.size(); ++i) {
      const BlockStep& b = p_.blocks[i];
      if (b.general >= 0) {
        General& g = p_.general[static_cast<std::size_t>(b.general)];
        if (g.kind == General::Kind::slew) slew_run(g.y, g.width, x, m);
        else play_chunk(g.y, g.width, x, m);  // a General of a block is a limiter or a backlash
      } else if (b.slew < 0) {
        map_chunk(b.map, x, x, m);
      } else {
        Slew& s = slew_of(b.slew);
        slew_run(s.y, s.max_step, x, m);
      }
      if (stage_out[i] != nullptr) std::copy(x, x + m, stage_out[i] + c);
    }
  }
}

void ChainStream::reset() noexcept {
  p_.slew.y = 0.0;
  for (Stage& s : p_.rest) s.slew.y = 0.0;
  for (General& g : p_.general) g.y = 0.0;
}

}  // namespace posicast
