#pragma once
// The rate limiter's sample by sample clamp, and its AVX-512 form 8 samples a step (Slew8), shared
// by ChainStream::process (chain_stream.cpp) and ChainBlock's fused pass (chain_block.cpp).
// Private to posicast/rt. Every function noexcept and allocation-free.
#include <cstddef>
#include <limits>

namespace posicast::slew {

// One sample v of a rate limiter of step s at output y, in place: min(max(v, y - s), y + s) as the
// branches it takes (the same results, NaN bounds included): predicted along a ramp, so a ramping
// sample waits on y + s alone, not on the clamp too.
[[gnu::always_inline]] inline void one(double& y, double s, double& v) noexcept {
  if (v != v) {
  } else if (v < y - s) {
    y = y - s;
  } else if (y + s < v) {
    y = y + s;
  } else {
    y = v;
  }
  v = y;
}

}  // namespace posicast::slew

#if defined(__x86_64__) && defined(__GNUC__) && __GNUC__ >= 12 && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define POSICAST_SLEW_AVX512 1
// The limiter on AVX-512, 8 samples a step with the compares into a mask (the vector extension's
// 8-lane reduction compiled to lane extracts and was slower than 4 lanes), each case decided
// exactly as the clamp would, so step()'s bits. The previous output rides in lane 7 of `last`
// (the run before, or y broadcast), and valignq shifts it in front of the run: at rest the
// loop-carried chain is that one shuffle per 8 samples. GCC's vector extension and its AVX-512
// compare builtin (the real-time core includes no intrinsics header). A pragma, not an attribute:
// the callers' functions take the same target (their pragma), so these inline into them.
namespace posicast::slew {
// Whether this CPU runs the code below (AVX-512 F, and DQ for the 8-bit mask test).
inline bool avx512() noexcept { return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"); }
}  // namespace posicast::slew
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq")
namespace posicast::slew {
using V8 = double __attribute__((vector_size(64)));
using V8u = double __attribute__((vector_size(64), aligned(alignof(double))));  // for loads and stores
using M8 = long long __attribute__((vector_size(64)));                          // a lane mask: -1 or 0
// vcmppd's predicates (ordered and quiet, or unordered: true for NaN) and the current rounding.
constexpr int kEqOq = 0x00, kLtOq = 0x11, kLeOq = 0x12, kNleUq = 0x16, kNgeUq = 0x19, kGeOq = 0x1d;
constexpr int kCurrentRounding = 4;
#define POSICAST_MASK8(a, b, p) \
  static_cast<unsigned>(__builtin_ia32_cmppd512_mask((a), (b), (p), 0xFF, posicast::slew::kCurrentRounding))

[[gnu::always_inline]] inline V8 load8(const double* p) noexcept { return *reinterpret_cast<const V8u*>(p); }
[[gnu::always_inline]] inline void store8(double* p, V8 v) noexcept { *reinterpret_cast<V8u*>(p) = v; }
// x in every lane (V8{} + x would turn a -0 into +0).
[[gnu::always_inline]] inline V8 splat(double x) noexcept { return V8{x, x, x, x, x, x, x, x}; }
// [w7, v0 .. v6]: each sample's previous output, w the run before (one valignq: GCC writes the
// shuffle as a vpermt2pd, which waits on its index too).
[[gnu::always_inline]] inline V8 before(V8 v, V8 w) noexcept {
  return reinterpret_cast<V8>(__builtin_ia32_alignq512_mask(reinterpret_cast<M8>(v), reinterpret_cast<M8>(w), 7,
                                                            reinterpret_cast<M8>(v), 0xFF));
}
[[gnu::always_inline]] inline V8 lane7(V8 w) noexcept { return __builtin_shufflevector(w, w, 7, 7, 7, 7, 7, 7, 7, 7); }
// a in the lanes of `lanes` (bit i: lane i), b in the others.
[[gnu::always_inline]] inline V8 blend(unsigned lanes, V8 a, V8 b) noexcept {
  const M8 bit = {1, 2, 4, 8, 16, 32, 64, 128};
  const M8 in = (bit & static_cast<long long>(lanes)) != 0;
  return reinterpret_cast<V8>((in & reinterpret_cast<M8>(a)) | (~in & reinterpret_cast<M8>(b)));
}

class Slew8 {
 public:
  Slew8(double y, double s) noexcept
      : s_(s),
        sv_(splat(s)),
        may_ramp_(s > 0.0 && s < std::numeric_limits<double>::infinity()),
        negative_(s < 0.0),
        last_(splat(y)) {}
  double y() const noexcept { return last_[7]; }
  // The limiter's outputs for the 8 samples v, x where they are (or may be) stored: v itself when
  // each is within s of the one before (moved false; x untouched), else the outputs (moved true; x
  // then holds v or the outputs).
  // Whether two runs in turn, v0 then v1, are each equal sample by sample to the output before
  // (run()'s first test, one branch for 16 samples); then they are the outputs.
  [[gnu::always_inline]] bool rest2(V8 v0, V8 v1) noexcept {
    if (ramping_ || negative_) return false;
    const auto same =
        __builtin_ia32_kandqi(POSICAST_MASK8(v0, before(v0, last_), kEqOq), POSICAST_MASK8(v1, before(v1, v0), kEqOq));
    if (!__builtin_ia32_kortestcqi(same, 0)) return false;
    last_ = v1;
    return true;
  }
  [[gnu::always_inline]] V8 run(V8 v, double* x, bool& moved) noexcept {
    if (ramping_) {  // a ramp under way most often goes on: its candidates first
      moved = true;
      const V8 c = lane7(last_) + steps_;
      const unsigned r = ramps(up_, before(c, last_), c, v);
      if (r == 0xFF) {
        last_ = c;
        return c;
      }
      if (ramp_then_rest(c, v, r)) return last_;
      ramping_ = false;
    }
    const V8 p = before(v, last_);
    // Each sample equal to the one before (a held command: most runs at rest): with s >= 0 the
    // clamp returns it (p - s <= p <= p + s), one compare for the run.
    if (!negative_ && __builtin_ia32_kortestcqi(POSICAST_MASK8(v, p, kEqOq), 0)) [[likely]] {
      moved = false;
      last_ = v;
      return v;
    }
    // The samples below p - s, above p + s or NaN, tested at once (kortestb of the two masks:
    // no move of a mask to a general register on the path at rest).
    const auto below = __builtin_ia32_cmppd512_mask(v, p - sv_, kNgeUq, 0xFF, kCurrentRounding);
    const auto above = __builtin_ia32_cmppd512_mask(v, p + sv_, kNleUq, 0xFF, kCurrentRounding);
    moved = __builtin_ia32_kortestzqi(below, above) == 0;
    if (!moved) [[likely]] {  // the clamp returns each sample
      last_ = v;
      return v;
    }
    return move(v, x, rests(p, v));
  }

 private:
  // The candidates' check: a full step s up (fl(p + s) = c, the clamp's upper branch) or down at
  // each sample, p each sample's previous output.
  [[gnu::always_inline]] unsigned ramps(bool up, V8 p, V8 c, V8 v) const noexcept {
    return up ? POSICAST_MASK8(p + sv_, c, kEqOq) & POSICAST_MASK8(c, v, kLtOq) & ~POSICAST_MASK8(v, p - sv_, kLtOq) &
                    0xFFu
              : POSICAST_MASK8(p - sv_, c, kEqOq) & POSICAST_MASK8(v, c, kLtOq);
  }
  [[gnu::always_inline]] unsigned rests(V8 p, V8 v) const noexcept {
    return POSICAST_MASK8(v, p - sv_, kGeOq) & POSICAST_MASK8(v, p + sv_, kLeOq);
  }
  // A ramp's candidates c pass in the lanes of r below some lane p > 0 and not at p: whether the
  // samples from p on are at rest after it (each within s of the output before), and then the run's
  // outputs c below p, v from p (in last_).
  [[gnu::always_inline]] bool ramp_then_rest(V8 c, V8 v, unsigned r) noexcept {
    const unsigned lo = (~r & (r + 1)) - 1;  // the lanes below the first that fails
    if (lo == 0) return false;
    const V8 o = blend(lo, c, v);
    if ((rests(before(o, last_), v) | lo) != 0xFF) return false;
    last_ = o;
    ramping_ = false;
    return true;
  }
  // The samples below lane q (q > 0: the lanes of rest below the first that fails) at rest: whether
  // a full-step ramp from v[q - 1] takes the rest of the run, and then the outputs in last_.
  [[gnu::always_inline]] bool rest_then_ramp(V8 v, unsigned rest) noexcept {
    const unsigned lo = (~rest & (rest + 1)) - 1;
    if (lo == 0) return false;
    const int q = __builtin_popcount(lo);
    const double y = v[q - 1];
    const bool up = y < v[q];
    const double d = (up ? y + s_ : y - s_) - y;
    const V8 lane1 = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
    const V8 o = blend(lo, v, y + (lane1 - static_cast<double>(q)) * d);
    if ((ramps(up, before(o, last_), o, v) | lo) != 0xFF) return false;
    last_ = o;
    up_ = up;
    steps_ = lane1 * d;
    ramping_ = true;
    return true;
  }
  [[gnu::always_inline]] V8 move(V8 v, double* x, unsigned rest) noexcept {
    const V8 yv = lane7(last_);
    if (may_ramp_) {
      // The candidates y + (i + 1) d, d = fl(y +- s) - y from this y (run() tried the ramp's d
      // if one was under way: a ramp along a binade keeps it), only taken where they pass the
      // check (a ramp that ends in the run, then rests, or one that starts after a rest, too).
      const double y = yv[0];
      up_ = y < v[0];
      const V8 lane1 = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
      steps_ = lane1 * ((up_ ? y + s_ : y - s_) - y);
      const V8 c = yv + steps_;
      const unsigned r = ramps(up_, before(c, last_), c, v);
      if (r == 0xFF) {
        last_ = c;
        ramping_ = true;
        return c;
      }
      if (ramp_then_rest(c, v, r) || rest_then_ramp(v, rest)) return last_;
    }
    ramping_ = false;  // sample by sample
    double y = yv[0];
    store8(x, v);
    for (std::size_t j = 0; j < 8; ++j) one(y, s_, x[j]);
    last_ = splat(y);  // the loop-carried path does not wait on a reload of the narrow stores
    return load8(x);
  }

  double s_;
  V8 sv_;
  bool may_ramp_;
  bool negative_;    // s < 0: a sample equal to the one before is not at rest
  V8 last_;          // the previous outputs: the last in lane 7
  V8 steps_ = V8{};  // (i + 1) d of the ramp under way
  bool ramping_ = false, up_ = false;
};
}  // namespace posicast::slew
#pragma GCC pop_options
#endif
