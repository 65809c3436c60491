#include "posicast/chain_stream.hpp"

#include <type_traits>
#include <variant>

#include "posicast/error.hpp"

namespace posicast {

OddMap OddMap::then(const OddMap& next) const noexcept {
  // For t > z this map gives u = min(t + a, hi) > 0; next zeroes u <= next.z, i.e. t + a <= next.z
  // (or every t if hi <= next.z), and otherwise gives min(u + next.a, next.hi).
  const double inf = std::numeric_limits<double>::infinity();
  return {hi <= next.z ? inf : std::max(z, next.z - a), a + next.a, std::min(hi + next.a, next.hi)};
}

ChainStream::Plan ChainStream::plan(const Chain& chain, double dt) {
  require(check::positive(dt), "dt");
  Plan p;
  OddMap run;  // the static blocks since the last rate limiter (identity if none)
  for (const Block& b : chain.blocks()) {
    std::visit(
        [&](const auto& blk) {
          using T = std::decay_t<decltype(blk)>;
          if constexpr (std::is_same_v<T, RateLimiter>) {
            const Slew s{blk.rate * dt};
            if (!p.has_slew) {
              p.head = run;
              p.has_head = !run.identity();
              p.slew = s;
              p.has_slew = true;
            } else {
              p.rest.push_back({run, s});
            }
            p.blocks.push_back({OddMap{}, static_cast<std::ptrdiff_t>(p.rest.size())});
            run = OddMap{};
          } else {
            const OddMap m = OddMap::of(blk);
            run = run.then(m);
            p.blocks.push_back({m, -1});
          }
        },
        b);
  }
  if (!p.has_slew) {
    p.head = run;
    p.has_head = !run.identity();
  } else {
    p.tail = run;
    p.has_tail = !run.identity();
  }
  return p;
}

double ChainStream::step(double u, double* stage_out) noexcept {
  if (stage_out == nullptr) return step(u);
  for (std::size_t i = 0; i < p_.blocks.size(); ++i) {
    const BlockStep& b = p_.blocks[i];
    u = b.slew < 0 ? b.map(u) : slew_of(b.slew)(u);
    stage_out[i] = u;
  }
  return u;
}

void ChainStream::reset() noexcept {
  p_.slew.y = 0.0;
  for (Stage& s : p_.rest) s.slew.y = 0.0;
}

}  // namespace posicast
