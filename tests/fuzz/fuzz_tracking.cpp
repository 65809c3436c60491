// Fuzz target: TrackingShaperStream (rt/tracking_shaper_stream.hpp) fed a varying natural
// frequency. From the bytes: a family, zeta, dt, the range [wn_min, wn_max], then a command
// (held runs of values) and a frequency for every sample (held, a random walk, jumps, values
// outside the range and NaN). Properties, each from the header's contract:
//   - make() refuses or builds, never crashes; step() allocates nothing;
//   - every output is finite for finite moderate inputs, whatever wn is (1 in 40 held values is
//     NaN, inf, huge or raw bits: from there on only the run, the count and reset() are checked);
//   - clamped_samples() counts exactly the frequencies that were NaN or outside the range;
//   - a command held (bit for bit) for the whole history gives exactly gain * u;
//   - for families of non-negative amplitudes and gain 1 the output stays within the range of the
//     inputs so far (rest, 0, included), to rounding: 16 eps (taps + 2) max|u|;
//   - reset() returns to rest: the same inputs give the same bits as the first run.
// Seeds: tests/fuzz/corpus/fuzz_tracking (make_corpus.py).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "counting_new.hpp"
#include "fuzz_support.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/tracking_shaper_stream.hpp"

using namespace posicast;
using posicast::fuzz::Bytes;
using posicast::fuzz::same_bits;

namespace {
constexpr std::size_t kMaxSamples = 3000;
// A stream is run only if history_samples() * (taps() + 1) <= kMaxWork: a frequency that jumps
// across its range walks each tap's delay over up to the whole history in one step (the stream's
// documented worst case), and an SI of 25 taps on 10^4 samples of history, its frequency clamped
// in and out every tenth sample, took more than libFuzzer's 10 s under ASan. Larger streams are
// built, not run.
constexpr std::size_t kMaxWork = std::size_t{1} << 16;
posicast::fuzz::Margin range_margin("tracking range");
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::span<const ShaperType> families = designable_shaper_types();
  const ShaperType family = families[in.u8() % families.size()];
  const bool wild = in.u8() >= 224;  // raw parameters: only "refuse or build, never crash"
  const double zeta = wild ? in.any() : in.in(0.0, 0.6);
  const double dt = wild ? in.any() : in.log_in(1e-4, 0.05);
  const double wn_min = wild ? in.any() : std::max(in.log_in(0.05, 50.0), 2e-3 / dt);
  const double wn_max = wild ? in.any() : wn_min * in.log_in(1.0, 8.0);
  ShaperDesign design;
  design.order = in.u8() % 4;
  // si: the band of frequency ratios 1 -+ half. Up to 0.1: wider bands cost the designer seconds
  // under ASan (its LP search; fuzz_design covers them).
  const double half = 0.02 + 0.08 * (in.u8() / 255.0);
  design.band_low = 1.0 - half;
  design.band_high = 1.0 + half;
  const Expected<TrackingShaperStream> made = TrackingShaperStream::make(family, zeta, dt, wn_min, wn_max, design);
  if (posicast::fuzz::verbose())
    std::fprintf(stderr, "family %d zeta %.17g dt %.17g wn [%.17g, %.17g]: %s\n", static_cast<int>(family), zeta, dt,
                 wn_min, wn_max, made ? "built" : message(made.status()));
  if (!made || made->history_samples() * (made->taps() + 1) > kMaxWork) return 0;
  TrackingShaperStream s = *made;
  FUZZ_CHECK(s.clamped_samples() == 0 && s.wn_min() == wn_min && s.wn_max() == wn_max, "fresh stream");

  // The samples and frequencies, decoded before anything runs (the run allocates nothing).
  const std::size_t n = in.u16() % (kMaxSamples + 1);
  std::vector<double> u(n), wn(n), y(n);
  std::size_t expect_clamped = 0;
  {
    double value = 0.0, w = wn_min + (wn_max - wn_min) * in.in(0.0, 1.0);
    std::size_t hold = 0;
    const std::uint8_t wn_style = in.u8() % 4;  // held, walk, jumps, mixed with outliers
    for (std::size_t k = 0; k < n; ++k) {
      if (hold == 0) {
        hold = 1 + in.u8() * 8;
        const std::uint8_t v = in.u8();
        value = v < 16 ? 0.0 : v < 250 ? in.in(-2.0, 2.0) : in.any();  // 1 in 40: NaN, inf, huge, raw bits
      }
      --hold;
      u[k] = value;
      if (wn_style == 1) w = std::clamp(w * (1.0 + in.in(-0.01, 0.01)), wn_min, wn_max);
      if (wn_style == 2 && in.u8() < 8) w = wn_min + (wn_max - wn_min) * in.in(0.0, 1.0);
      double fed = w;
      if (wn_style == 3) {
        const std::uint8_t o = in.u8();
        if (o < 8) fed = std::numeric_limits<double>::quiet_NaN();
        else if (o < 16) fed = wn_max * in.in(1.0, 4.0);
        else if (o < 24) fed = wn_min * in.in(0.0, 1.0);
      }
      wn[k] = fed;
      if (std::isnan(fed) || fed < wn_min || fed > wn_max) ++expect_clamped;
    }
  }

  const Shaper& unit = s.unit();
  const double gain = unit.gain();
  bool non_negative = std::abs(gain - 1.0) <= 1e-12;
  for (const Impulse& i : unit.impulses()) non_negative = non_negative && i.a >= 0.0;
  const std::size_t history = s.history_samples();

  const long before = posicast::test::allocations();
  double lo = 0.0, hi = 0.0, peak = 0.0;  // the inputs' range so far, rest (0) included
  bool tame = true;                       // every input so far finite and moderate: the value checks apply
  std::size_t run = 0;                    // samples the command has been held, bit for bit
  for (std::size_t k = 0; k < n; ++k) {
    y[k] = s.step(u[k], wn[k]);
    run = k > 0 && same_bits(u[k], u[k - 1]) ? run + 1 : 1;
    lo = std::min(lo, u[k]);
    hi = std::max(hi, u[k]);
    peak = std::max(peak, std::abs(u[k]));
    tame = tame && std::abs(u[k]) <= 1e6;  // false for NaN too
    if (!tame) continue;                   // a NaN or inf propagates, a huge value can overflow: nothing more to check
    FUZZ_CHECK(std::isfinite(y[k]), "sample %zu: y = %.17g for u = %.17g, wn = %.17g", k, y[k], u[k], wn[k]);
    if (run > history)
      FUZZ_CHECK(y[k] == gain * u[k], "sample %zu: held %zu samples (history %zu) at %.17g: y = %.17g, gain u = %.17g",
                 k, run, history, u[k], y[k], gain * u[k]);
    if (non_negative) {
      const double tol = 16 * std::numeric_limits<double>::epsilon() * static_cast<double>(s.taps() + 2) * peak;
      const double out = std::max(lo - y[k], y[k] - hi);
      range_margin.record(out, tol);
      FUZZ_CHECK(out <= tol, "sample %zu: y = %.17g outside the inputs' range [%.17g, %.17g] by %.3g > %.3g", k, y[k],
                 lo, hi, out, tol);
    }
  }
  FUZZ_CHECK(posicast::test::allocations() == before, "step() allocated %ld times",
             posicast::test::allocations() - before);
  FUZZ_CHECK(s.clamped_samples() == expect_clamped, "clamped_samples() = %zu, %zu frequencies were NaN or outside",
             s.clamped_samples(), expect_clamped);

  s.reset();
  FUZZ_CHECK(s.clamped_samples() == 0, "reset() keeps %zu clamped samples", s.clamped_samples());
  for (std::size_t k = 0; k < std::min<std::size_t>(n, 300); ++k) {
    const double again = s.step(u[k], wn[k]);
    FUZZ_CHECK(same_bits(again, y[k]), "sample %zu after reset(): %.17g, first run %.17g", k, again, y[k]);
  }
  return 0;
}
