#pragma once
// A chain of actuator blocks sample by sample.
// Contract: dt in s, > 0; one sample in, one out, the input held over [t_k, t_k + dt).
// Construction allocates (a plan of the chain); step() and reset() are noexcept and
// allocation-free, O(blocks) per sample. One stream per thread: no internal locking.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "posicast/rt/actuator.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

// An odd, monotone static map: f(x) = sgn(x) g(|x|), g(t) = 0 for t <= z, else min(t + a, hi),
// with z + a >= 0 so that g >= 0. A dead-zone (z = d, a = -d), an inverse dead-zone (a = d_m,
// eq. 25) and a saturation (hi = limit) are each one, equal to the block at every input (NaN
// included; a zero comes out as +0), and so is any run of them (fuse()), up to the rounding of the
// sums of their offsets.
struct OddMap {
  double z = 0.0;
  double a = 0.0;
  double hi = std::numeric_limits<double>::infinity();

  double operator()(double x) const noexcept {
    const double t = std::abs(x);
    // copysign takes |g|, so a g rounded just below zero cannot flip the sign; the zero of the
    // threshold is chosen last, so it is +0 for negative x too, and a NaN passes through
    // (branch vs blend: docs/performance.md).
    const double y = std::copysign(std::min(t + a, hi), x);
    return t <= z ? 0.0 : y;
  }
  // This map, then next, in closed form (docs/theory.md): exact but for rounding, which can move
  // the threshold by an ulp.
  OddMap then(const OddMap& next) const noexcept;
  // A run of maps applied in order, as one map: then() with the threshold put exactly where the
  // maps in sequence stop giving zero, so the fused map is zero exactly where they are.
  static OddMap fuse(std::span<const OddMap> run) noexcept;
  bool identity() const noexcept { return z == 0.0 && a == 0.0 && hi == std::numeric_limits<double>::infinity(); }
  // The map of a static block (DeadZone, InverseDeadZone or Saturation).
  static OddMap of(const DeadZone& b) noexcept { return {b.d(), -b.d()}; }
  static OddMap of(const InverseDeadZone& b) noexcept { return {0.0, b.d_m()}; }
  static OddMap of(const Saturation& b) noexcept { return {0.0, 0.0, b.limit()}; }
};

// A monotone static map that keeps the sign of its input but need not be odd: the OddMap pos on
// x >= 0 (and NaN), the OddMap neg (read on |x|) on x < 0. The asymmetric dead-zone is one, and
// every block that keeps signs composes side by side, so a run of static blocks with one or more
// asymmetric ones is one SignMap (fuse(): each side fused in closed form as OddMap::fuse does).
struct SignMap {
  OddMap pos;
  OddMap neg;

  double operator()(double x) const noexcept { return x < 0.0 ? neg(x) : pos(x); }
  static SignMap fuse(std::span<const SignMap> run);  // allocates: used when a chain is planned
  bool identity() const noexcept { return pos.identity() && neg.identity(); }
  static SignMap of(const OddMap& m) noexcept { return {m, m}; }
  static SignMap of(const AsymmetricDeadZone& b) noexcept { return {{b.d_pos(), -b.d_pos()}, {b.d_neg(), -b.d_neg()}}; }
};

// The chain at step dt. A rate limiter moves at most rate*dt per sample, which is the exact
// continuous limiter sampled at t_{k+1} for an input held over [t_k, t_{k+1}). step(u) applies
// every run of static blocks as one OddMap (docs/performance.md: why); step(u, stage_out)
// applies the blocks one by one. The two agree to rounding (a few ulps where runs are fused: the
// fused maps are zero exactly where the blocks are, so no jump of an inverse dead-zone moves).
// A backlash is applied per sample as y = clamp(y, x - b, x + b), the exact play operator at the
// samples of any input that is monotone between samples (a held one, a linear one, a held one
// through one rate limiter). A chain of the paper's blocks (odd static maps and rate limiters)
// runs on the fused path of OddMaps and Slews; a chain with an asymmetric dead-zone or a backlash
// runs entirely on a second list of stages (a SignMap, then a rate limiter, a backlash or
// nothing), reached only from the tail branch, so the paper's chains pay nothing for it.
class ChainStream {
 public:
  static Expected<ChainStream> make(const Chain& chain, double dt);  // Status::bad_dt
#if defined(__cpp_exceptions)
  ChainStream(const Chain& chain, double dt) : ChainStream(make(chain, dt).value()) {}  // throws Error
#endif

  POSICAST_SAMPLE_INLINE double step(double u) noexcept {  // it runs once per sample
    if (p_.has_head) u = p_.head(u);
    if (p_.has_slew) {
      u = p_.slew(u);
      for (Stage& s : p_.rest) u = s(u);
    }
    if (p_.has_tail) {
      if (p_.general.empty()) return p_.tail(u);
      for (General& g : p_.general) u = g(u);
    }
    return u;
  }
  // Like step, and writes the output of every block into stage_out[0..size()) (if not null).
  double step(double u, double* stage_out) noexcept;
  // step(u) over a whole buffer, the same bits; in and out may be the same buffer. Stage by stage
  // over chunks of 512 samples: the static maps vectorized, and a rate limiter or a backlash
  // passes each run that leaves it at rest at copy speed (a vectorized check that the clamp would
  // return its operand: runs of 8 with AVX-512 mask compares where the CPU has them, for the rate
  // limiter; else runs of 16 with 4-wide compares), every other run sample by sample.
  void process(const double* in, double* out, std::size_t n) noexcept;
  // step(u, stage_out) over a whole buffer, the same bits: block i's output for sample k into
  // stage_out[i][k] (i < size(); a null stage_out[i] is not written), the chain's into out[k]; in
  // and out may be the same buffer. Block by block over chunks, each at the speed process() runs it.
  void process(const double* in, double* out, std::size_t n, double* const* stage_out) noexcept;
  void reset() noexcept;
  std::size_t size() const noexcept { return p_.blocks.size(); }

 private:
  struct Slew {
    double max_step = std::numeric_limits<double>::infinity();
    double y = 0.0;
    double operator()(double x) noexcept {
      // clamp(x, y - step, y + step): the two bounds do not wait on each other, so a sample
      // waits on the previous one for less time than y += clamp(x - y, ...) would take. A NaN
      // sample holds the output: the limit holds whatever comes in, and y never turns NaN.
      if (x == x) [[likely]]
        y = std::min(std::max(x, y - max_step), y + max_step);
      return y;
    }
  };
  struct Stage {  // a run of static blocks, then a rate limiter
    OddMap map;
    Slew slew;
    double operator()(double x) noexcept { return slew(map(x)); }
  };
  struct General {  // a chain with an asymmetric dead-zone or a backlash: a run of static blocks, then
    enum class Kind : unsigned char { none, slew, play };
    SignMap map;
    Kind kind = Kind::none;           // what follows the static blocks: nothing, a rate limiter or a backlash
    double width = 0.0;               // the limiter's rate*dt, or the backlash's b
    double y = 0.0;                   // the limiter's or the backlash's output
    double hold(double x) noexcept {  // the stateful block alone; a NaN sample holds y
      if (kind == Kind::none) return x;
      if (x == x)
        y = kind == Kind::slew ? std::min(std::max(x, y - width), y + width)
                               : std::min(std::max(y, x - width), x + width);
      return y;
    }
    double operator()(double x) noexcept { return hold(map(x)); }
  };
  struct BlockStep {  // one block, for step(u, stage_out)
    SignMap map;
    std::ptrdiff_t slew = -1;     // -1: static; 0: the first limiter; i: rest[i - 1]
    std::ptrdiff_t general = -1;  // >= 0: the stateful block of general[i]
  };
  struct Plan {
    OddMap head;              // the static blocks before the first rate limiter (all of them if none)
    Slew slew;                // the first rate limiter
    std::vector<Stage> rest;  // the others, each with the static blocks before it
    OddMap tail;              // the static blocks after the last rate limiter
    bool has_head = false, has_slew = false, has_tail = false;
    std::vector<General> general;  // a chain with non-odd or backlash blocks: all of it (has_tail)
    std::vector<BlockStep> blocks;
  };
  static Plan plan(const Chain& chain, double dt);  // dt already checked
  // process() of a chain of the paper's parts (static maps around at most one limiter): the head
  // map, the limiter and the tail map over each chunk in turn, each only if present.
  static void run_paper(const OddMap& head, bool has_head, Slew& slew, bool has_slew, const OddMap& tail, bool has_tail,
                        const double* in, double* out, std::size_t n) noexcept;
  friend class ChainStreamMulti;    // applies the same plan across channels (rt/multi_stream.hpp)
  friend class LimiterChainStream;  // the plan of a chain with one limiter, fixed (rt/limiter_chain_stream.hpp)
  friend class ChainBlock;          // runs a plan of the paper's parts fused with its shaper (rt/chain_block.hpp)
  // Moves from the plan rather than building in place, so no address of the stream reaches
  // compiled code (docs/performance.md).
  explicit ChainStream(Plan&& p) noexcept : p_(std::move(p)) {}
  Slew& slew_of(std::ptrdiff_t i) noexcept { return i == 0 ? p_.slew : p_.rest[static_cast<std::size_t>(i - 1)].slew; }

  Plan p_;
};

}  // namespace posicast
