// posicast-soak: many samples (10^9 by default) through ShaperStream -> ChainStream -> PlantStream
// with a random reconfiguration every ~10^5 samples (a segment: new mode, shaper, placement, dt,
// chain, plant and command, fixed seed), each segment checked at every sample against the exact
// path of the analysis layer:
//
//   command  = PiecewiseLinear::from_samples(t, u, Interp::hold)          t_k = k dt
//   shaped   = shape(command, stream.realized())    vs ShaperStream (process() in random chunks)
//              at t_k + dt/2 (the grid shaper's output is a staircase: no sampling error)
//   driven   = exact_output(chain, from_samples(t, shaped_k, hold))   vs ChainStream::step
//              (shaped_k the shaper stream's samples, the chain stream's input: the same input on
//              both paths, so an inverse dead-zone sees no rounding of the shapers' sums as a side
//              of 0) at t_k + dt/2 without a rate limiter; with one, at t_k + dt: the sampled limiter
//              is the exact continuous one for the held input, one step later (chain_stream.hpp).
//              So a chain has at most one rate limiter (a second one would see the samples of a
//              ramp, not the ramp) and any static blocks before and after it. A sample that lands
//              on a jump of the exact output (an inverse dead-zone after the limiter, where the
//              ramp crosses 0) is not compared: the two sides of a jump are both right there; nor
//              one where an inverse dead-zone's input is within rounding of 0 (1e-9 of the scale)
//              and on different sides of it on the two paths (after the limiter: within rounding
//              of 0 at all, a ramp may turn there): both are right to rounding, and the dead-zone
//              turns that into d_m or 2 d_m. Before the limiter that parts the limiter's states,
//              so the chain comparison of that segment stops there (counted).
//   plant    = response(plant, from_samples(t, driven_k, hold), t)   vs PlantStream::step
//              with driven_k the exact path's samples (the stream's own at the skipped jumps):
//              PlantStream is the exact zero-order-hold response, so again no sampling error.
//
// Each comparison is |stream - exact| <= tol * scale, scale = the segment's largest magnitude at
// that stage (at least 1e-300): tol = 1e-9. What remains is rounding: the rate limiter adds dt
// rate to its output once per sample, which over 10^5 samples gives up to ~1e-11 relative
// (measured worst errors: printed at the end, and in tests/fuzz/README.md).
//
// Usage: posicast-soak [SAMPLES [SEGMENT]]   (defaults 1e9 and 1e5; the seed is fixed)
// Prints samples, segments, worst error per stage, skipped samples and time; exits 1 on a
// violation, printing the segment's configuration.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "posicast/analysis/exact_chain.hpp"
#include "posicast/analysis/exact_plant.hpp"
#include "posicast/analysis/piecewise_linear.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/mode.hpp"
#include "posicast/rt/plant.hpp"
#include "posicast/rt/shaper.hpp"
#include "posicast/rt/shaper_stream.hpp"

using namespace posicast;

namespace {

constexpr double kTol = 1e-9;

std::mt19937_64 rng(20101005);
double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
double log_uniform(double lo, double hi) { return lo * std::pow(hi / lo, uniform(0.0, 1.0)); }
int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }

struct Segment {
  Mode mode = Mode(1.0);
  Shaper shaper;
  GridPlacement placement = GridPlacement::split;
  double dt = 0.01;
  Chain chain;
  bool limiter = false;
  PlantKind plant = PlantKind::crane_payload;
  std::string text;  // for a report
};

Block static_block(double amplitude) {
  switch (pick(3)) {
    case 0: return DeadZone(uniform(0.0, 0.5) * amplitude);
    case 1: return InverseDeadZone(uniform(0.0, 0.5) * amplitude);
    default: return Saturation(uniform(0.2, 1.5) * amplitude);
  }
}

Segment configure(double amplitude) {
  Segment s;
  s.dt = log_uniform(1e-4, 1e-2);
  const double wn = std::min(log_uniform(0.2, 60.0), 0.3 / s.dt);  // wn dt <= 0.3
  s.mode = Mode(wn, pick(4) == 0 ? 0.0 : uniform(0.0, 0.3));
  const auto types = designable_shaper_types();
  const int kind = pick(static_cast<int>(types.size()) + 2);
  if (kind < static_cast<int>(types.size())) {
    ShaperDesign d;  // si needs a band: one around the mode
    d.band_low = uniform(0.6, 0.95);
    d.band_high = uniform(1.05, 1.5);
    const Expected<Shaper> designed = design_shaper(types[static_cast<std::size_t>(kind)], s.mode, d);
    s.shaper = designed ? *designed : zv_shaper(s.mode);  // a family that has no shaper here: ZV
  } else if (kind == static_cast<int>(types.size())) {
    s.shaper = convolve(zv_shaper(s.mode), zv_shaper(s.mode));  // ZV * ZV
  } else {
    std::vector<Impulse> imp;
    const int n = 1 + pick(4);
    for (int i = 0; i < n; ++i) imp.push_back({i == 0 ? 0.0 : uniform(0.0, 2.0) * s.mode.period(), uniform(-0.5, 1.0)});
    s.shaper = Shaper(imp);
  }
  s.placement = pick(2) ? GridPlacement::split : GridPlacement::nearest;
  const double rate = log_uniform(0.05, 50.0) * amplitude;  // per second
  if (pick(3) == 0) {
    Drive d;
    if (pick(2)) d.inverse = uniform(0.0, 0.4) * amplitude;
    if (pick(2)) d.deadzone = uniform(0.0, 0.4) * amplitude;
    if (pick(3)) d.rate_limit = rate;
    s.chain = drive_chain(d);
  } else {
    for (int i = pick(3); i > 0; --i) s.chain.then(static_block(amplitude));
    if (pick(3)) s.chain.then(RateLimiter(rate));
    for (int i = pick(3); i > 0; --i) s.chain.then(static_block(amplitude));
  }
  for (const Block& b : s.chain.blocks()) s.limiter = s.limiter || std::holds_alternative<RateLimiter>(b);
  s.plant = pick(2) ? PlantKind::crane_payload : PlantKind::oscillator;

  char buf[512];
  std::snprintf(buf, sizeof buf,
                "wn %.17g zeta %.17g dt %.17g shaper %s (%zu impulses, duration %.6g) placement %s plant %s chain",
                s.mode.wn(), s.mode.zeta(), s.dt, std::string(shaper_type_name(s.shaper.type())).c_str(),
                s.shaper.impulses().size(), s.shaper.duration(),
                s.placement == GridPlacement::split ? "split" : "nearest",
                s.plant == PlantKind::oscillator ? "oscillator" : "crane");
  s.text = buf;
  for (const Block& b : s.chain.blocks()) {
    const double p = block_parameter(b);
    std::snprintf(buf, sizeof buf, " %s(%.17g)", std::string(block_name(b)).c_str(), p);
    s.text += buf;
  }
  return s;
}

// A command: held levels (most), sampled ramps, and bursts that change every sample.
void command(std::vector<double>& u, double amplitude) {
  double level = 0.0;
  std::size_t k = 0;
  const std::size_t n = u.size();
  while (k < n) {
    const int kind = pick(10);
    if (kind < 7) {  // hold
      const std::size_t len = 1 + static_cast<std::size_t>(pick(4000));
      level = pick(8) == 0 ? 0.0 : uniform(-amplitude, amplitude);
      for (std::size_t j = 0; j < len && k < n; ++j) u[k++] = level;
    } else if (kind < 9) {  // ramp to a new level
      const std::size_t len = 10 + static_cast<std::size_t>(pick(2000));
      const double target = uniform(-amplitude, amplitude);
      for (std::size_t j = 0; j < len && k < n; ++j)
        u[k++] = level + (target - level) * static_cast<double>(j + 1) / static_cast<double>(len);
      level = target;
    } else {  // burst
      const std::size_t len = 1 + static_cast<std::size_t>(pick(200));
      for (std::size_t j = 0; j < len && k < n; ++j) u[k++] = level = uniform(-amplitude, amplitude);
    }
  }
}

struct Worst {
  double shaper = 0.0, chain = 0.0, plant = 0.0;  // relative to the stage's scale
};

double peak(const std::vector<double>& v) {
  double m = 1e-300;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

[[noreturn]] void fail(const Segment& s, std::uint64_t seg, const char* stage, std::size_t k, double got, double want,
                       double scale) {
  std::fprintf(
      stderr,
      "posicast-soak: FAILED in segment %llu at sample %zu, %s: stream %.17g, exact %.17g, |diff| %.3g > %.1g * %.3g\n"
      "  %s\n",
      static_cast<unsigned long long>(seg), k, stage, got, want, std::abs(got - want), kTol, scale, s.text.c_str());
  std::exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t total = argc > 1 ? static_cast<std::uint64_t>(std::strtod(argv[1], nullptr)) : 1000000000ULL;
  const std::uint64_t seg_len = argc > 2 ? static_cast<std::uint64_t>(std::strtod(argv[2], nullptr)) : 100000ULL;
  if (total == 0 || seg_len < 100) {
    std::fprintf(stderr, "usage: posicast-soak [SAMPLES [SEGMENT >= 100]]\n");
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  Worst worst;
  std::uint64_t done = 0, segments = 0, skipped = 0, parted_segments = 0;
  std::vector<double> t, u, shaped, driven, y, plant_in, ex;
  while (done < total) {
    const std::uint64_t len = std::min<std::uint64_t>(
        total - done, seg_len / 2 + static_cast<std::uint64_t>(pick(static_cast<int>(seg_len))));
    const std::size_t n = static_cast<std::size_t>(len);
    const double amplitude = log_uniform(1e-2, 1e2);
    const Segment s = configure(amplitude);
    t.resize(n);
    u.resize(n);
    shaped.resize(n);
    driven.resize(n);
    y.resize(n);
    plant_in.resize(n);
    ex.resize(n);
    for (std::size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k) * s.dt;
    command(u, amplitude);

    // The streams, from rest.
    ShaperStream shaper(s.shaper, s.dt, s.placement);
    ChainStream chain(s.chain, s.dt);
    const SecondOrderPlant g = plant_for(s.plant, s.mode);
    PlantStream plant(g, s.dt);
    for (std::size_t k0 = 0; k0 < n;) {
      const std::size_t c = std::min<std::size_t>(n - k0, 1 + static_cast<std::size_t>(pick(8192)));
      shaper.process(u.data() + k0, shaped.data() + k0, c);
      k0 += c;
    }
    for (std::size_t k = 0; k < n; ++k) driven[k] = chain.step(shaped[k]);
    for (std::size_t k = 0; k < n; ++k) y[k] = plant.step(driven[k]);

    // The exact path.
    const PiecewiseLinear cmd = PiecewiseLinear::from_samples(t, u, Interp::hold);
    const PiecewiseLinear sh = shape(cmd, shaper.realized());
    // The chain's exact path takes the samples the chain stream takes: the stream shaper's output,
    // held (sh to rounding, checked above). Fed sh itself, it parted from the stream wherever the
    // two shapers' sums left 0 and +-1e-17 (a um_zv's exact 0 between its pulses, a held 0
    // after a level): an inverse dead-zone turns that into 0 and +-d_m, and the comparison of
    // the segment stopped there (13 segments and ~1e6 samples at 1e8, issue 23).
    const PiecewiseLinear chain_in = PiecewiseLinear::from_samples(t, shaped, Interp::hold);
    const PiecewiseLinear dr = exact_output(s.chain, chain_in);
    double scale = peak(u) * [&] {
      double m = 0.0;
      for (const Impulse& p : shaper.realized().impulses()) m += std::abs(p.a);
      return m;
    }();
    for (std::size_t k = 0; k < n; ++k) ex[k] = sh(t[k] + 0.5 * s.dt);
    scale = std::max(scale, peak(ex));
    for (std::size_t k = 0; k < n; ++k) {
      const double e = std::abs(shaped[k] - ex[k]) / scale;
      if (!(e <= kTol)) fail(s, segments, "shaper", k, shaped[k], ex[k], scale);
      worst.shaper = std::max(worst.shaper, e);
    }
    const double off = s.limiter ? s.dt : 0.5 * s.dt;
    for (std::size_t k = 0; k < n; ++k) ex[k] = dr(t[k] + off);
    double cscale = std::max({scale, peak(ex), peak(driven)});
    // An inverse dead-zone jumps by 2 d_m at 0: where its input is within rounding of 0 on both
    // paths but not of the same sign (or zeroness), the two are both right and differ by d_m. Its
    // input on each path: the blocks one by one (a second stream) and the exact stages.
    std::vector<std::size_t> inverse;  // indices of the inverse dead-zones
    std::vector<bool> after;           // ... and whether each follows the rate limiter
    bool seen_limiter = false;
    for (std::size_t i = 0; i < s.chain.blocks().size(); ++i) {
      const Block& b = s.chain.blocks()[i];
      seen_limiter = seen_limiter || std::holds_alternative<RateLimiter>(b);
      if (std::holds_alternative<InverseDeadZone>(b)) {
        inverse.push_back(i);
        after.push_back(seen_limiter);
      }
    }
    const std::vector<PiecewiseLinear> exact_stages =
        inverse.empty() ? std::vector<PiecewiseLinear>{} : stages(s.chain, chain_in);
    ChainStream staged(s.chain, s.dt);
    std::vector<double> so(s.chain.blocks().size());
    bool parted = false;  // by an inverse dead-zone before the limiter: the limiter's states differ
    for (std::size_t k = 0; k < n; ++k) {
      const double te = t[k] + off;
      const double h = 1e-6 * s.dt;
      plant_in[k] = ex[k];
      if (!inverse.empty()) staged.step(shaped[k], so.data());
      bool ambiguous = parted;
      for (std::size_t j = 0; j < inverse.size() && !ambiguous; ++j) {
        const std::size_t i = inverse[j];
        const double at = t[k] + (after[j] ? s.dt : 0.5 * s.dt);
        const double xe = i == 0 ? chain_in(at) : exact_stages[i - 1](at);
        const double xs = i == 0 ? shaped[k] : so[i - 1];
        // Near 0 but not 0 on both paths: the signs may differ by rounding, or a limiter's ramp
        // turns within an ulp of time of 0 there, and the excursion to the other side, narrower
        // than an ulp of t, is not in the piecewise-linear signal. Exactly 0 on both: the block
        // gives 0, which a piecewise-linear signal cannot hold at a single instant (its value
        // there is the limit, +-d_m) where a ramp only touches 0.
        // Before the limiter the input is a staircase (no ramp to turn): only sides that differ
        // are ambiguous there. Values within rounding of 0 on the same side (a held 0 after a
        // level, left as -8.7e-19 by both paths' sums alike) give the same output on both, and
        // stopping the segment's comparison at them was most of the skipped samples (issue 23).
        const bool both_zero = xe == 0.0 && xs == 0.0;
        const bool tiny = std::max(std::abs(xe), std::abs(xs)) <= kTol * cscale;
        const auto side = [](double x) { return (x > 0.0) - (x < 0.0); };
        const bool split = after[j] ? !both_zero && tiny : tiny && side(xe) != side(xs);
        if (split || (both_zero && exact_stages[i](at) != 0.0)) {
          ambiguous = true;
          if (!after[j]) parted = true, ++parted_segments;
        }
      }
      if (ambiguous || (s.limiter && std::abs(dr(te - h) - dr(te + h)) > 1e-6 * cscale)) {  // on a jump
        plant_in[k] = driven[k];
        ++skipped;
        continue;
      }
      const double e = std::abs(driven[k] - ex[k]) / cscale;
      if (!(e <= kTol)) {
        // Each block's output on both paths at this sample, for the report.
        ChainStream again(s.chain, s.dt);
        std::vector<double> st(s.chain.blocks().size());
        for (std::size_t j = 0; j <= k; ++j) again.step(shaped[j], st.data());
        const std::vector<PiecewiseLinear> es = stages(s.chain, chain_in);
        std::fprintf(stderr, "  shaped: stream %.17g, exact %.17g\n", shaped[k], sh(t[k] + 0.5 * s.dt));
        for (std::size_t i = 0; i < st.size(); ++i)
          std::fprintf(stderr, "  block %zu %s: stream %.17g, exact at t_k + dt %.17g, at t_k + dt/2 %.17g\n", i,
                       std::string(block_name(s.chain.blocks()[i])).c_str(), st[i], es[i](t[k] + s.dt),
                       es[i](t[k] + 0.5 * s.dt));
        fail(s, segments, "chain", k, driven[k], ex[k], cscale);
      }
      worst.chain = std::max(worst.chain, e);
    }
    const std::vector<double> want = response(g, PiecewiseLinear::from_samples(t, plant_in, Interp::hold), t);
    const double pscale = std::max({peak(want), peak(plant_in), peak(y)});
    for (std::size_t k = 0; k < n; ++k) {
      const double e = std::abs(y[k] - want[k]) / pscale;
      if (!(e <= kTol)) fail(s, segments, "plant", k, y[k], want[k], pscale);
      worst.plant = std::max(worst.plant, e);
    }
    done += len;
    ++segments;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("posicast-soak: %llu samples in %llu segments, all within %.0e of the exact path\n",
              static_cast<unsigned long long>(done), static_cast<unsigned long long>(segments), kTol);
  std::printf("  worst |stream - exact| / scale: shaper %.3g, chain %.3g, plant %.3g\n", worst.shaper, worst.chain,
              worst.plant);
  std::printf(
      "  chain samples not compared (on a jump of the exact output, or an inverse dead-zone's input within\n"
      "  rounding of 0): %llu; segments whose chain comparison stopped there (before the limiter): %llu\n",
      static_cast<unsigned long long>(skipped), static_cast<unsigned long long>(parted_segments));
  std::printf("  time %.1f s (%.1f ns per sample)\n", secs, 1e9 * secs / static_cast<double>(done));
  return 0;
}
