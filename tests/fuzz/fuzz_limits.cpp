// fuzz_limits: every size limit of the library (analysis/limits.hpp) holds before the work it
// bounds. Each input picks a request and a small limit (so that a run stays fast) and checks:
//  - a refusal is a LimitError or posicast::Error, and a LimitError comes before the work: the
//    call has then allocated at most 64 KiB (whatever the size the request implied, 10^18 rows);
//  - an accepted request stays within its limit (rows, ratios, impulses), and the bytes it
//    allocated in all (counted by tests/counting_new.hpp, a bound of its peak) stay within the
//    limit times the bytes per unit stated beside it (64 KiB a row: the work of each), plus 8 MiB;
//  - a move is refused or every number it reports is finite (no inf or NaN in any output).
// Sweeps, sensitivity curves, multi-mode ZV products (Shaper::max_impulses), exact shaping,
// range designs, rest-to-rest moves.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "counting_new.hpp"
#include "fuzz_support.hpp"
#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/limits.hpp"
#include "posicast/analysis/move.hpp"
#include "posicast/analysis/range_design.hpp"
#include "posicast/analysis/sensitivity.hpp"
#include "posicast/analysis/sweep.hpp"

using namespace posicast;
using posicast::fuzz::Bytes;

namespace {
constexpr std::size_t kRefusal = 64 * 1024;  // what a refusal may allocate (its message and the estimate)
constexpr std::size_t kPerUnit = 64 * 1024, kFixed = 8u << 20;

// Runs f, counting the bytes it allocates; a LimitError must come before the work.
template <class F>
void bounded(const char* what, std::size_t limit, F f) {
  const std::size_t before = test::bytes_allocated();
  try {
    const std::size_t units = f();
    FUZZ_CHECK(units <= limit, "%s: %zu units past the limit %zu", what, units, limit);
    const std::size_t used = test::bytes_allocated() - before;
    FUZZ_CHECK(used <= limit * kPerUnit + kFixed, "%s: %zu bytes for a limit of %zu", what, used, limit);
  } catch (const LimitError& e) {
    const std::size_t used = test::bytes_allocated() - before;
    FUZZ_CHECK(used <= kRefusal, "%s: refused after %zu bytes: %s", what, used, e.what());
  } catch (const Error&) {}
}

void fuzz_sweep(Bytes& in) {
  const Figure figure = figures()[in.u8() % figures().size()];
  const int points = static_cast<int>(in.u32() % 2'000'000'000u);
  const std::size_t limit = 1 + in.u8() % 40;
  bounded("sweep", limit, [&] { return sweep(figure, points, limit).rows.size(); });
}

void fuzz_sensitivity(Bytes& in) {
  const Mode m(in.log_in(0.1, 100.0), in.in(0.0, 0.5));
  const double from = in.in(0.05, 1.0), to = from + in.in(0.0, 3.0);
  const std::size_t points = in.u64(), limit = 1 + in.u16() % 2000;
  bounded("sensitivity", limit,
          [&] { return sensitivity_curve(zv_shaper(m), m, from, to, points, limit).ratio.size(); });
}

void fuzz_product(Bytes& in) {
  ShaperSpec spec(ShaperType::zv);
  const int modes = 1 + in.u8() % 24;
  for (int i = 0; i < modes; ++i) spec.modes.push_back(Mode(in.log_in(0.1, 1000.0)));
  bounded("product", Shaper::max_impulses, [&] {
    const Expected<Shaper> s = design_shaper(spec, spec.modes.front());
    FUZZ_CHECK(s || s.status() == Status::too_many_impulses, "product: %s", message(s.status()));
    return s ? s->impulses().size() : 0;
  });
}

void fuzz_shape(Bytes& in) {
  std::vector<Impulse> impulses;
  const int n = 1 + in.u8() % 64;
  for (int i = 0; i < n; ++i) impulses.push_back({in.in(0.0, 10.0), in.in(-1.0, 1.0)});
  const Expected<Shaper> s = Shaper::make(impulses);
  if (!s) return;
  std::vector<Knot> k;
  const int knots = 1 + in.u8() % 64;
  for (int i = 0; i < knots; ++i) k.push_back({static_cast<double>(i), in.in(-1.0, 1.0)});
  const PiecewiseLinear command(std::move(k));
  bounded("shape", limits::shaped_knots, [&] { return shape(command, *s).knots().size(); });
}

void fuzz_range(Bytes& in) {
  const double lo = in.log_in(1e-9, 1e9), hi = lo * in.log_in(1.0001, 1e6);
  const ShaperType families[] = {ShaperType::zv};
  const double zeta = in.in(0.0, 0.5), vtol = in.in(0.01, 0.9);
  const std::size_t limit = 1 + in.u16() * 2;  // impulse terms of V, at most 131071
  bounded("range", limit, [&] {
    design_for_range(lo, hi, zeta, vtol, families, limit);
    return std::size_t{0};
  });
}

void fuzz_move(Bytes& in) {
  Move move;
  const Expected<Mode> mode = Mode::make(in.any(), in.in(0.0, 0.5));
  if (!mode) return;
  move.mode = *mode;
  const PointToPoint p2p{in.any(), in.any(), std::nullopt};
  try {
    const MoveOutcome m = rest_to_rest(move, p2p);
    for (const double v : {m.whole.r.magnitude(), m.start.magnitude(), m.stop.magnitude(), m.travelled,
                           m.position_error, m.duration, m.sway_amplitude.value_or(0.0), m.whole.simulated})
      FUZZ_CHECK(std::isfinite(v), "move of %g at %g, %g rad/s: a non-finite %g", p2p.distance, p2p.speed,
                 move.mode.wn(), v);
  } catch (const Error&) {}
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  switch (in.u8() % 6) {
    case 0: fuzz_sweep(in); break;
    case 1: fuzz_sensitivity(in); break;
    case 2: fuzz_product(in); break;
    case 3: fuzz_shape(in); break;
    case 4: fuzz_range(in); break;
    default: fuzz_move(in); break;
  }
  return 0;
}
