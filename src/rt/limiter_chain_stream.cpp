#include "posicast/rt/limiter_chain_stream.hpp"

namespace posicast {

Expected<LimiterChainStream> LimiterChainStream::make(const Chain& chain, double dt) {
  if (!valid::positive(dt)) return {Status::bad_dt, dt};
  const ChainStream::Plan p = ChainStream::plan(chain, dt);
  // An asymmetric dead-zone or a backlash puts the whole chain on the general stages; a second
  // limiter is a further stage.
  if (!p.has_slew || !p.rest.empty() || !p.general.empty()) return Status::not_a_limiter_chain;
  return LimiterChainStream(p.head, p.has_head, p.slew, p.tail, p.has_tail);
}

void LimiterChainStream::process(const double* in, double* out, std::size_t n) noexcept {
  LimiterChainStream s = *this;  // a local copy: nothing out may alias, so it stays in registers
  for (std::size_t k = 0; k < n; ++k) out[k] = s.step(in[k]);
  slew_ = s.slew_;
}

}  // namespace posicast
