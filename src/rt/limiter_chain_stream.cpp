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
  ChainStream::run_paper(head_, has_head_, slew_, true, tail_, has_tail_, in, out, n);  // ChainStream::process's loops
}

}  // namespace posicast
