// posicast-bench: Google Benchmark cases for the real-time blocks and the analysis, each reporting
// items (samples, or grid points) per second. bench/compare runs them beside numpy, scipy and
// Octave on the same workload; docs/performance.md has the numbers.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "posicast/posicast.hpp"

namespace {
using namespace posicast;

constexpr std::size_t kSamples = 10'000'000;  // 10^7 samples at 1 kHz: 2.8 hours of command
constexpr double kDt = 1e-3;

const Mode& mode() {
  static const Mode m = Mode::from_hz(0.5, 0.05);
  return m;
}

// The command: raw float64 samples from the file named by POSICAST_BENCH_DATA (bench/compare
// passes the peers' data this way), else a random piecewise-constant command of 10^7 samples,
// levels in [-1, 1], each held 1..2000 samples.
std::vector<double> load(const char* path) {
  std::vector<double> v;
  if (std::FILE* f = std::fopen(path, "rb")) {
    double buf[4096];
    for (std::size_t n; (n = std::fread(buf, sizeof(double), 4096, f)) > 0;) v.insert(v.end(), buf, buf + n);
    std::fclose(f);
  }
  if (v.empty()) {
    std::fprintf(stderr, "posicast-bench: POSICAST_BENCH_DATA=%s holds no float64 samples\n", path);
    std::exit(2);
  }
  return v;
}

const std::vector<double>& command() {
  static const std::vector<double> u = [] {
    if (const char* path = std::getenv("POSICAST_BENCH_DATA")) return load(path);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> level(-1.0, 1.0);
    std::uniform_int_distribution<std::size_t> hold(1, 2000);
    std::vector<double> v;
    v.reserve(kSamples);
    while (v.size() < kSamples) v.insert(v.end(), std::min(hold(rng), kSamples - v.size()), level(rng));
    return v;
  }();
  return u;
}

const Chain& drive() {
  static const Chain c = drive_chain({.inverse = 0.1, .deadzone = 0.12, .rate_limit = 3.0});
  return c;
}

void bm_ZvStream(benchmark::State& state) {
  const auto& u = command();
  for (auto _ : state) {
    ShaperStream s(zv_shaper(mode()), kDt);
    double sink = 0.0;
    for (double x : u) sink += s.step(x);
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

void bm_ZvBlock(benchmark::State& state) {
  const auto& u = command();
  std::vector<double> y(u.size());
  for (auto _ : state) {
    ShaperStream s(zv_shaper(mode()), kDt);
    s.process(u.data(), y.data(), u.size());
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

void bm_RValue(benchmark::State& state) {
  const auto& u = command();
  double r = 0.0;
  for (auto _ : state) {
    r = r_value_uniform(0.0, kDt, u, Interp::hold, mode()).magnitude();
    benchmark::DoNotOptimize(r);
  }
  state.counters["abs_R"] = r;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// shaper -> inverse dead-zone -> dead-zone -> rate limiter -> plant, one call each per sample.
void bm_ChainStream(benchmark::State& state) {
  const auto& u = command();
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(mode());
  for (auto _ : state) {
    ShaperStream s(zv_shaper(mode()), kDt);
    ChainStream c(drive(), kDt);
    PlantStream p(g, kDt);
    double sink = 0.0;
    for (double x : u) sink += p.step(c.step(s.step(x)));
    benchmark::DoNotOptimize(sink);
    state.counters["sum_y"] = sink;  // bench/compare checks it against the scipy pipeline
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
  // Latency of one sample through the chain, each timed on its own (10^6 samples), and the cost
  // of the clock itself, which every one of those numbers includes.
  using clock = std::chrono::steady_clock;
  ShaperStream s(zv_shaper(mode()), kDt);
  ChainStream c(drive(), kDt);
  PlantStream p(g, kDt);
  std::vector<double> ns(1'000'000);
  double sink = 0.0;
  for (std::size_t k = 0; k < ns.size(); ++k) {
    const auto t0 = clock::now();
    sink += p.step(c.step(s.step(u[k])));
    const auto t1 = clock::now();
    ns[k] = std::chrono::duration<double, std::nano>(t1 - t0).count();
  }
  benchmark::DoNotOptimize(sink);
  std::vector<double> empty(100'000);
  for (double& e : empty) {
    const auto t0 = clock::now();
    const auto t1 = clock::now();
    e = std::chrono::duration<double, std::nano>(t1 - t0).count();
  }
  std::sort(ns.begin(), ns.end());
  std::sort(empty.begin(), empty.end());
  state.counters["p50_ns"] = ns[ns.size() / 2];
  state.counters["p999_ns"] = ns[ns.size() * 999 / 1000];
  state.counters["max_ns"] = ns.back();
  state.counters["clock_ns"] = empty[empty.size() / 2];
}

// The same chain with its structure fixed: the ZV's two delayed taps at compile time
// (FixedShaperStream<2>) and the drive as static maps around one limiter (LimiterChainStream), so
// the per-sample code has no dispatch on the form of the taps or on which stages exist.
void bm_FixedChainStream(benchmark::State& state) {
  const auto& u = command();
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(mode());
  if (!FixedShaperStream<2>::make(zv_shaper(mode()), kDt)) {
    state.SkipWithError("the ZV was expected to split onto two delayed taps");
    return;
  }
  for (auto _ : state) {
    FixedShaperStream<2> s(zv_shaper(mode()), kDt);
    LimiterChainStream c(drive(), kDt);
    PlantStream p(g, kDt);
    double sink = 0.0;
    for (double x : u) sink += p.step(c.step(s.step(x)));
    benchmark::DoNotOptimize(sink);
    state.counters["sum_y"] = sink;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// The ChainStream case's chain and samples over the whole block (ChainBlock::process: the shaper
// reading its taps from the command, the drive's limiter at copy speed where it is at rest, the
// plant by segments), into an output array of 10^7 samples as a block API gives it; sum_y is
// summed from that array after the timing.
void bm_ChainBlock(benchmark::State& state) {
  const auto& u = command();
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(mode());
  std::vector<double> y(u.size());
  for (auto _ : state) {
    ChainBlock c(zv_shaper(mode()), drive(), g, kDt);
    c.process(u.data(), y.data(), u.size());
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  double sum = 0.0;
  for (double v : y) sum += v;
  state.counters["sum_y"] = sum;  // bench/compare checks it against the scipy pipeline
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// Streaming and block forms of the longer shapers (issue 10: a 5-impulse shaper at no more than
// 2x the ZV cost per sample; its block form within 2x of the memory floor).
Shaper designed(ShaperType type, unsigned order = 0) {
  ShaperDesign d;
  d.order = order;
  const Expected<Shaper> s = design_shaper(type, mode(), d);
  return s ? *s : zv_shaper(mode());
}
const Shaper& two_mode_zv() {  // hook and payload: ZV at 0.5 Hz * ZV at 1.3 Hz (4 impulses)
  static const Shaper s = convolve(zv_shaper(mode()), zv_shaper(Mode::from_hz(1.3, 0.02)));
  return s;
}

void bm_ShaperStream(benchmark::State& state, Shaper shaper) {
  const auto& u = command();
  for (auto _ : state) {
    ShaperStream s(shaper, kDt);
    double sink = 0.0;
    for (double x : u) sink += s.step(x);
    benchmark::DoNotOptimize(sink);
  }
  state.counters["impulses"] = static_cast<double>(shaper.impulses().size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

void bm_ShaperBlock(benchmark::State& state, Shaper shaper) {
  const auto& u = command();
  std::vector<double> y(u.size());
  for (auto _ : state) {
    ShaperStream s(shaper, kDt);
    s.process(u.data(), y.data(), u.size());
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.counters["impulses"] = static_cast<double>(shaper.impulses().size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// The design of one shaper (items: designs), e.g. the EI family solved by Newton.
void bm_Design(benchmark::State& state, ShaperType type) {
  std::size_t k = 0;
  for (auto _ : state) {
    const Mode m = Mode::from_hz(0.5 + 1e-3 * static_cast<double>(k++ % 100), 0.05);
    Expected<Shaper> s = design_shaper(type, m);
    if (!s) state.SkipWithError("the family has no shaper here");
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// The SI design (items: designs) on a band of ratios, mode 0.5 Hz (varied by 0.1% per design),
// zeta 0.05: the bench band 0.8:1.2 at vtol 0.05 (issue 27's target: <= 10 ms) and a 3:1 band
// at vtol 0.01 (<= 100 ms). bench/si_compare runs scipy's linprog on the same problem.
void bm_SiDesign(benchmark::State& state, double lo, double hi, double vtol) {
  std::size_t k = 0;
  for (auto _ : state) {
    const Mode m = Mode::from_hz(0.5 + 1e-3 * static_cast<double>(k++ % 100), 0.05);
    Expected<Shaper> s = design_si(m, vtol, lo, hi);
    if (!s) state.SkipWithError("no SI shaper");
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// The UM-SI design (items: designs), mode 0.5 Hz (varied by 0.1% per design) at zeta: the bench
// band 0.8:1.2 at zeta 0.05, the explorer's design box (--freq-range 0.2:0.3: the band 1/sqrt(1.5)
// to sqrt(1.5) at zeta 0) and 0.9:1.1, all at vtol 0.05 (issue 28's target: <= 10 ms).
void bm_UmSiDesign(benchmark::State& state, double lo, double hi, double zeta) {
  std::size_t k = 0;
  for (auto _ : state) {
    const Mode m = Mode::from_hz(0.5 + 1e-3 * static_cast<double>(k++ % 100), zeta);
    Expected<Shaper> s = design_um_si(m, 0.05, lo, hi);
    if (!s) state.SkipWithError("no UM-SI shaper");
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// The explorer's log box (issue 28: `posicast design --freq-range 0.17725557169846168:0.2166457
// --zeta 0.011997456338248988 --deadzone 0.045007177769484055 --rate-limit 0.47420486379442867
// --step 0.3 --compensate`): the 19 um_si designs its box walk asks, in its order (items: designs):
// V_tol 0.05 at the first band, then 0.003125 and 0.0011 at nine bands each, 13 of them refused
// (no UM family covers the band). Issue 28's target: <= 10 ms for the 19.
void bm_UmSiLogWalk(benchmark::State& state) {
  const Mode m(0x1.3b34ccb2f7058p+0, 0x1.8921f54dd1df8p-7);
  const double bands[9][2] = {
      {0x1.cf1f15a3754f6p-1, 0x1.1b04c63856e92p+0}, {0x1.b83bdfb25558dp-1, 0x1.29bb8ee6901f6p+0},
      {0x1.a27a39f05345fp-1, 0x1.39362ce38749dp+0}, {0x1.8dcbd4efe8b8p-1, 0x1.497ece9723906p+0},
      {0x1.7a23164fa78afp-1, 0x1.5aa029eac517ep+0}, {0x1.67730fc7b1e8ep-1, 0x1.6ca58354c2124p+0},
      {0x1.55af76a8652abp-1, 0x1.7f9ab541a7006p+0}, {0x1.44cc9bc49f62ep-1, 0x1.938c37e01a0f9p+0},
      {0x1.34bf63c24e34fp-1, 0x1.a8872954825dbp+0}};
  for (auto _ : state) {
    int solved = 0;
    solved += design_um_si(m, 0x1.999999999999ap-5, bands[0][0], bands[0][1]) ? 1 : 0;
    for (const double vtol : {0x1.999999999999ap-9, 0x1.21a1851ff630bp-10})
      for (const auto& b : bands) solved += design_um_si(m, vtol, b[0], b[1]) ? 1 : 0;
    if (solved != 6) state.SkipWithError("not the log box's six UM-SI designs");
    benchmark::DoNotOptimize(solved);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(19 * state.iterations()));
}

// Issue 27 item 2, over the paper's crane box (items: designs): rope 4-8 m, zeta 0-0.02, dead-zone
// 0.05-0.1 of a 0.5 m/s step, rate limit 0.4 m/s^2. BoxDesign: posicast design --compensate, every
// family (<= 200 ms), on `threads` threads (0: every hardware thread); Advise: advise_over_box of a
// ZVD designed at 6 m (posicast advise over the same box, <= 50 ms).
UncertainBox crane_box() {
  UncertainBox b;
  b.wn = {pendulum_wn(8.0), pendulum_wn(4.0)};
  b.zeta = {0.0, 0.02};
  b.deadzone = {0.05, 0.1};
  b.drive.rate_limit = 0.4;
  b.command = PiecewiseLinear::step(0.5);
  return b;
}

void bm_BoxDesign(benchmark::State& state, unsigned threads) {
  BoxOptions o;
  o.compensate = true;
  o.threads = threads;
  for (auto _ : state) benchmark::DoNotOptimize(design_for_box(crane_box(), o));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void bm_Advise(benchmark::State& state, unsigned threads) {
  const Shaper zvd = designed_shaper(ShaperType::zvd, Mode(pendulum_wn(6.0)));
  for (auto _ : state) benchmark::DoNotOptimize(advise_over_box(zvd, crane_box(), threads));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// A resonance test's analysis (identify/resonance.hpp) on a 4.16e5-row log in memory: Klipper's
// default sweep through a virtual axis of modes at 42 and 61 Hz (sim/resonance_test.hpp), Welch,
// the modal fit and the six shapers' table (items: rows). bench/compare_resonance runs scipy's
// welch + curve_fit on the same rows.
struct RawLog {
  std::vector<double> t, y;
};
const RawLog& raw_log() {
  static const RawLog log = [] {
    RawLog l;
    simulate_resonance_test(sweep_segments({}), 1.0 / 3200.0, {{42.0, 0.05, 1.0}, {61.0, 0.04, 0.5}}, 200.0, 3,
                            [&](double t, double, double y) {
                              l.t.push_back(t);
                              l.y.push_back(y);
                            });
    return l;
  }();
  return log;
}

void bm_Resonance(benchmark::State& state, bool shapers) {
  const RawLog& log = raw_log();
  ResonanceOptions o{};
  o.shapers = shapers;
  for (auto _ : state) {
    const WelchSpectrum s = welch(log.t, log.y);
    const ResonanceFit fit = fit_resonance(s, s.psd[0], o);
    benchmark::DoNotOptimize(fit.modes.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * log.t.size()));
}

// The Fig. 9a surface from the numeric R-value of the actual chain on a 201 x 201 grid.
void bm_Fig9Sweep(benchmark::State& state) {
  std::size_t points = 0;
  for (auto _ : state) {
    const Table t = sweep_fig9a(201, 201);
    points = t.rows.size();
    benchmark::DoNotOptimize(t.rows.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points));
}

// 64 axes sharing one configuration, interleaved [sample][channel]: channel c is the c-th
// contiguous 1/64 of the command. Items: channel-samples.
constexpr std::size_t kChannels = 64;
const std::vector<double>& interleaved_command() {
  static const std::vector<double> v = [] {
    const auto& u = command();
    const std::size_t per = u.size() / kChannels;
    std::vector<double> out(per * kChannels);
    for (std::size_t c = 0; c < kChannels; ++c)
      for (std::size_t k = 0; k < per; ++k) out[k * kChannels + c] = u[c * per + k];
    return out;
  }();
  return v;
}

void bm_ShaperStreamMulti(benchmark::State& state) {
  const auto& u = interleaved_command();
  std::vector<double> y(u.size());
  for (auto _ : state) {
    ShaperStreamMulti s(zv_shaper(mode()), kDt, kChannels);
    s.process(u.data(), y.data(), u.size() / kChannels);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// The same 64 channels, each with its own ZV (modes 0.4 to 0.6 Hz: 64 different tap sets).
void bm_ShaperStreamMultiPerAxis(benchmark::State& state) {
  const auto& u = interleaved_command();
  std::vector<Shaper> zvs;
  for (std::size_t c = 0; c < kChannels; ++c)
    zvs.push_back(zv_shaper(Mode::from_hz(0.4 + 0.2 * static_cast<double>(c) / (kChannels - 1), 0.05)));
  std::vector<double> y(u.size());
  for (auto _ : state) {
    ShaperStreamMulti s = ShaperStreamMulti::make(zvs, kDt).value();
    s.process(u.data(), y.data(), u.size() / kChannels);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// shaper -> inverse dead-zone -> dead-zone -> rate limiter -> plant on 64 axes, through
// PipelineMulti: each sample row through all three stages at once (fused); the latency below is
// of the per-sample step(). ChainStreamMultiStaged: the three streams one after the other.
void bm_ChainStreamMulti(benchmark::State& state) {
  const auto& u = interleaved_command();
  const std::size_t samples = u.size() / kChannels;
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(mode());
  const auto pipeline = [&] {
    return PipelineMulti::make(ShaperStreamMulti(zv_shaper(mode()), kDt, kChannels),
                               ChainStreamMulti(drive(), kDt, kChannels),
                               PlantStreamMulti::make(g, kDt, kChannels).value())
        .value();
  };
  std::vector<double> y(u.size());
  double sum = 0.0;
  for (auto _ : state) {
    PipelineMulti p = pipeline();
    p.process(u.data(), y.data(), samples);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  for (double v : y) sum += v;
  state.counters["sum_y"] = sum;  // bench/compare checks it against the peers
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
  // Latency of one multi-channel sample (all 64 axes through the chain), each timed on its own.
  using clock = std::chrono::steady_clock;
  PipelineMulti p = pipeline();
  std::vector<double> ns(std::min<std::size_t>(samples, 100'000));
  double x[kChannels];
  for (std::size_t k = 0; k < ns.size(); ++k) {
    const auto t0 = clock::now();
    p.step(u.data() + k * kChannels, x);
    const auto t1 = clock::now();
    ns[k] = std::chrono::duration<double, std::nano>(t1 - t0).count();
  }
  benchmark::DoNotOptimize(x);
  std::sort(ns.begin(), ns.end());
  state.counters["p50_ns"] = ns[ns.size() / 2];
  state.counters["p999_ns"] = ns[ns.size() * 999 / 1000];
  state.counters["max_ns"] = ns.back();
}

void bm_ChainStreamMultiStaged(benchmark::State& state) {
  const auto& u = interleaved_command();
  const std::size_t samples = u.size() / kChannels;
  const SecondOrderPlant g = SecondOrderPlant::crane_payload(mode());
  std::vector<double> y(u.size());
  for (auto _ : state) {
    ShaperStreamMulti s(zv_shaper(mode()), kDt, kChannels);
    ChainStreamMulti c(drive(), kDt, kChannels);
    PlantStreamMulti p = PlantStreamMulti::make(g, kDt, kChannels).value();
    constexpr std::size_t block = 64;  // 32 KiB of samples through each stage in turn (8 to 128 measured, 64 best)
    for (std::size_t k = 0; k < samples; k += block) {
      const std::size_t m = std::min(block, samples - k);
      double* x = y.data() + k * kChannels;
      s.process(u.data() + k * kChannels, x, m);
      c.process(x, x, m);
      p.process(x, x, m);
    }
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  double sum = 0.0;
  for (double v : y) sum += v;
  state.counters["sum_y"] = sum;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// The chain as one hand-written scalar loop, as a C++ user would write it without posicast's
// blocks (bench/compare's "C++ loop" peer): the ZV on a ring buffer with the taps ShaperStream
// realizes, the inverse dead-zone and the dead-zone as branches, the rate limiter as a clamp, and
// the plant as the textbook increment recurrence (PlantStream::Coefficients::advance).
void bm_PlainChainLoop(benchmark::State& state) {
  const auto& u = command();
  const ShaperStream::Taps t = ShaperStream::realize(zv_shaper(mode()), kDt, GridPlacement::split).value();
  if (t.delay.size() != 2) {
    state.SkipWithError("the ZV was expected to split onto two delayed taps");
    return;
  }
  const PlantStream::Coefficients k = PlantStream::coefficients(SecondOrderPlant::crane_payload(mode()), kDt).value();
  constexpr double dm = 0.1, dz = 0.12, max_step = 3.0 * kDt;  // drive()'s blocks
  const std::size_t mask = std::bit_ceil(t.delay[1] + 1) - 1, d0 = t.delay[0], d1 = t.delay[1];
  const double lead = t.lead, g0 = t.gain[0], g1 = t.gain[1];
  std::vector<double> h(mask + 1);
  double sum = 0.0;
  for (auto _ : state) {
    std::fill(h.begin(), h.end(), 0.0);
    double r = 0.0, x1 = 0.0, x2 = 0.0;
    sum = 0.0;
    for (std::size_t i = 0; i < u.size(); ++i) {
      const double v = u[i];
      h[i & mask] = v;
      const double s = lead * v + (g0 * h[(i - d0) & mask] + g1 * h[(i - d1) & mask]);
      const double a = s > 0.0 ? s + dm : (s < 0.0 ? s - dm : 0.0);
      const double x = a > dz ? a - dz : (a < -dz ? a + dz : 0.0);
      r = std::min(std::max(x, r - max_step), r + max_step);
      sum += k.c[0] * x1 + k.c[1] * x2;
      k.advance(x1, x2, r);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["sum_y"] = sum;  // bench/compare checks it against the scipy pipeline
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// The read-once floor: one pass that reads every sample and writes nothing (an OR of the bits,
// which the compiler vectorizes), the least an R-value over the whole command can cost.
void bm_ReadFloor(benchmark::State& state) {
  const auto& u = command();
  for (auto _ : state) {
    std::uint64_t bits = 0;
    for (double x : u) bits |= std::bit_cast<std::uint64_t>(x);
    benchmark::DoNotOptimize(bits);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

// The machine's memory-streaming limit: read one array, write one.
void bm_MemoryFloor(benchmark::State& state) {
  const auto& u = command();
  std::vector<double> y(u.size());
  for (auto _ : state) {
    std::copy(u.begin(), u.end(), y.begin());
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * u.size()));
}

}  // namespace

BENCHMARK(bm_ZvStream)->Name("ZvStream")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_ZvBlock)->Name("ZvBlock")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_ShaperStream, zvd, designed(ShaperType::zvd))->Name("ZvdStream")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_ShaperStream, zvdd, designed(ShaperType::zvdd))->Name("ZvddStream")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_ShaperStream, zvd3, designed(ShaperType::zvd, 3))
    ->Name("Zvd3Stream")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_ShaperStream, ei3, designed(ShaperType::three_hump_ei))
    ->Name("ThreeHumpEiStream")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_ShaperStream, two_mode, two_mode_zv())->Name("TwoModeZvStream")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_ShaperBlock, zvd3, designed(ShaperType::zvd, 3))->Name("Zvd3Block")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_Design, ei, ShaperType::ei)->Name("EiDesign");
BENCHMARK_CAPTURE(bm_Design, ei3, ShaperType::three_hump_ei)->Name("ThreeHumpEiDesign");
BENCHMARK_CAPTURE(bm_Design, um_zv, ShaperType::um_zv)->Name("UmZvDesign");
BENCHMARK_CAPTURE(bm_SiDesign, bench, 0.8, 1.2, 0.05)->Name("SiDesign")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_SiDesign, wide, 0.5, 1.5, 0.01)->Name("SiDesignWide")->Unit(benchmark::kMillisecond);
// Issue 27 item 2: the UM families, the slowest 3:1 SI band measured (1:3, V_tol 0.01; at zeta 0.05, as
// the others), designs over the crane's box, on one thread and on every hardware thread.
BENCHMARK_CAPTURE(bm_Design, um_ei, ShaperType::um_ei)->Name("UmEiDesign");
BENCHMARK_CAPTURE(bm_Design, um_3hump_ei, ShaperType::um_three_hump_ei)->Name("UmThreeHumpEiDesign");
BENCHMARK_CAPTURE(bm_SiDesign, three_to_one, 1.0, 3.0, 0.01)->Name("SiDesign3to1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_UmSiDesign, bench, 0.8, 1.2, 0.05)->Name("UmSiDesign")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_UmSiDesign, box, 1 / std::sqrt(1.5), std::sqrt(1.5), 0.0)
    ->Name("UmSiDesignBox")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_UmSiDesign, narrow, 0.9, 1.1, 0.05)->Name("UmSiDesignNarrow")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_UmSiLogWalk)->Name("UmSiLogWalk")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_BoxDesign, one, 1)->Name("BoxDesign")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(bm_BoxDesign, all, 0)->Name("BoxDesignAllThreads")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(bm_Advise, one, 1)->Name("Advise")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(bm_Advise, all, 0)->Name("AdviseAllThreads")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bm_RValue)->Name("RValue")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_ChainStream)->Name("ChainStream")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_FixedChainStream)->Name("FixedChainStream")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_ChainBlock)->Name("ChainBlock")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_Fig9Sweep)->Name("Fig9Sweep")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_Resonance, fit, false)->Name("ResonanceFit")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_Resonance, shapers, true)->Name("ResonanceWithShapers")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_ShaperStreamMulti)->Name("ShaperStreamMulti")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_ShaperStreamMultiPerAxis)->Name("ShaperStreamMultiPerAxis")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_ChainStreamMulti)->Name("ChainStreamMulti")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_ChainStreamMultiStaged)->Name("ChainStreamMultiStaged")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_PlainChainLoop)->Name("PlainChainLoop")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_MemoryFloor)->Name("MemoryFloor")->Unit(benchmark::kMillisecond);
BENCHMARK(bm_ReadFloor)->Name("ReadFloor")->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
