// fuzz_identify: the identification layer (identify/mode_fit.hpp, drive_fit.hpp, window.hpp) on
// synthetic logs decoded from the bytes: a free decay (0-2 damped modes of any frequency, damping
// and amplitude, offset, drift, noise, jittered times, raw samples) and a drive log (held commands
// through posicast's drive model, make_drive_chain + ChainStream, plus noise).
//
// Both fits document refusals of non-finite or non-increasing samples (they throw Error), so the
// logs may hold NaN, infinities and repeated times; the window functions' contract is finite,
// strictly increasing times and settle >= 0, so they get only those (any commands).
//
// Checks (every call either throws posicast::Error, or):
//  - fit_modes(t, y, K), K = 1 and (flag) 2: K modes by increasing frequency; every number finite;
//    the sigmas > 0 (fit_modes refuses a parameter without uncertainty); freq = wn / 2 pi > 0,
//    0 < wd <= wn, wd dt < pi (below Nyquist, dt the mean step as fit_modes takes it), at least
//    1.5 periods of wd in the window; |zeta| <= 1 and zeta >= -3 zeta_sigma; amplitude >= the
//    significance threshold sqrt(2 ln(50 N)) of its sigma; two modes at least 3 combined sigmas
//    apart; residual_rms >= 0; from, to, samples those of the log.
//    Accuracy where the problem is clean and well posed (moderate regime, one mode of |amplitude|
//    >= 1e-3 x scale, 0 <= zeta <= 0.1, f <= fs/4 (no aliasing, far from Nyquist), >= 20 periods
//    and >= 200 samples in the window, noise <= 1% of the amplitude, no jitter, no raw sample):
//    |freq - f|, |zeta - zeta_true|, |amplitude - |A|| each within 8 sigma + 1e-7 relative slack.
//    Why this cannot fire falsely: the noise is uniform (bounded, sd = the stated level), the
//    estimator unbiased to first order and its sigma the linearized one, honest in this regime
//    (docs/identify.md: coverage 95.75% at 2 sigma over a wider regime); at SNR >= 100 the
//    linearization's error is far below a sigma, and a Gaussian tail beyond 8 sigma has
//    probability 1e-15 per check. The slack covers noiseless logs (sigma ~ rounding; the unit
//    test ExactWithoutNoiseFromNoHint gets 1e-9).
//  - fit_forced_modes(t, y, u, kind, 1) (flag), y the decay and u held levels: the checks of
//    fit_modes, but a mode is significant by its gain (3 sigma) or its amplitude; gain finite.
//  - samples_between(t, from, to): throws exactly when !(from < to), else begin <= end <= N,
//    t[begin..end) in [from, to], t[begin - 1] < from, t[end] > to.
//  - free_decay_start(t, command, settle): t[0] <= start <= t[N-1]; t[0] if the command never
//    changes by more than 1e-9 of its largest magnitude; else t[last change] + settle.
//    fit_modes on the window it gives (flag): the checks above.
//  - fit_drive(t, command, velocity): every number finite, sigmas >= 0, noise >= 0, the rate
//    limit > 0, samples = N, ramps >= 1, ramp_samples >= 3 ramps, steady_samples >= 4 and <= N,
//    asymmetric = |asymmetry_z| > 3 when there is a spread, deadzone the pooled or the mean
//    width. Accuracy (moderate regime, the truth a valid drive, d in [0, 0.3], rate in [0.5, 5]
//    /s, fs in [50, 500] Hz, noise <= 1% of full speed, every hold >= 40 samples, no jitter, no
//    raw sample, steady_samples >= 100 and ramp_samples >= 30): widths and rate within 8 sigma +
//    1e-6 (the unit test NoisyEstimatesWithinFiveSigma; exact without noise to 1e-9).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <numbers>
#include <span>
#include <vector>

#include "fuzz_support.hpp"
#include "posicast/identify/drive_fit.hpp"
#include "posicast/identify/forced_fit.hpp"
#include "posicast/identify/mode_fit.hpp"
#include "posicast/identify/window.hpp"
#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"
#include "posicast/rt/status.hpp"

using namespace posicast;

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

// splitmix64: the noise and the jitter, seeded from the bytes.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() noexcept {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double unit() noexcept { return static_cast<double>(next() >> 11) * 0x1p-53; }  // [0, 1)
  double sym() noexcept { return 2.0 * unit() - 1.0; }                            // [-1, 1)
};

// A magnitude scale: 1 byte as int8 s; |s| <= 16: 10^(s/4) (1e-4 .. 1e4, the moderate ones),
// else 10^(2.4 s), which reaches 1e-307 .. 1e305 (tiny and huge logs).
double scale_of(std::uint8_t b) {
  const int s = static_cast<std::int8_t>(b);
  if (s >= -16 && s <= 16) return std::pow(10.0, s / 4.0);
  return std::pow(10.0, std::clamp(2.4 * s, -307.0, 305.0));
}

// 2 bytes, log-uniform 10 .. 4000 samples (median ~200: the cost of a fit grows with N).
std::size_t count_of(std::uint16_t k) { return static_cast<std::size_t>(10.0 * std::pow(400.0, k / 65535.0)); }

// A finite double from any(): non-finite ones become 0 (for parameters that must be finite).
double finite_any(fuzz::Bytes& in) {
  const double x = in.any();
  return std::isfinite(x) ? x : 0.0;
}

struct Mode {
  double f = 0.0, zeta = 0.0, a = 0.0, phase = 0.0;
};

// Flags of the input's first byte.
enum : std::uint8_t { wild = 1, two = 2, raws = 4, jitter = 8, drive = 16, window = 32, forced = 64 };

void check_fit(const ModeFit& f, std::span<const double> t, std::size_t modes, const char* what,
               bool is_forced = false) {
  const std::size_t n = t.size();
  const double duration = t.back() - t.front();
  const double dt = duration / static_cast<double>(n - 1);
  FUZZ_CHECK(f.modes.size() == modes, "%s: %zu modes, asked for %zu", what, f.modes.size(), modes);
  FUZZ_CHECK(f.samples == n && f.from == t.front() && f.to == t.back(), "%s: samples %zu from %a to %a, log %zu %a %a",
             what, f.samples, f.from, f.to, n, t.front(), t.back());
  FUZZ_CHECK(
      std::isfinite(f.offset) && std::isfinite(f.drift) && std::isfinite(f.residual_rms) && f.residual_rms >= 0.0,
      "%s: offset %a drift %a residual_rms %a", what, f.offset, f.drift, f.residual_rms);
  const double threshold = std::sqrt(2.0 * (std::log(0.5 * static_cast<double>(n)) + std::log(100.0)));
  for (std::size_t k = 0; k < modes; ++k) {
    const ModeEstimate& e = f.modes[k];
    for (double v : {e.freq, e.freq_sigma, e.zeta, e.zeta_sigma, e.amplitude, e.amplitude_sigma, e.wn, e.wd})
      FUZZ_CHECK(std::isfinite(v),
                 "%s: mode %zu has a non-finite number (freq %a+-%a zeta %a+-%a A %a+-%a wn %a wd %a)", what, k, e.freq,
                 e.freq_sigma, e.zeta, e.zeta_sigma, e.amplitude, e.amplitude_sigma, e.wn, e.wd);
    FUZZ_CHECK(e.freq_sigma > 0.0 && e.zeta_sigma > 0.0 && (e.amplitude_sigma > 0.0 || is_forced),
               "%s: mode %zu sigmas %a %a %a", what, k, e.freq_sigma, e.zeta_sigma, e.amplitude_sigma);
    FUZZ_CHECK(e.freq > 0.0 && e.wd > 0.0 && e.wd <= e.wn * (1.0 + 1e-15), "%s: mode %zu freq %a wn %a wd %a", what, k,
               e.freq, e.wn, e.wd);
    FUZZ_CHECK(std::abs(e.freq * two_pi - e.wn) <= 1e-15 * e.wn, "%s: mode %zu freq %a, wn %a", what, k, e.freq, e.wn);
    FUZZ_CHECK(e.wd * dt < std::numbers::pi, "%s: mode %zu wd %a at or above Nyquist (dt %a)", what, k, e.wd, dt);
    FUZZ_CHECK(e.wd * duration >= 1.5 * two_pi, "%s: mode %zu wd %a, %.3g periods in the window", what, k, e.wd,
               e.wd * duration / two_pi);
    FUZZ_CHECK(std::abs(e.zeta) <= 1.0 && e.zeta >= -3.0 * e.zeta_sigma, "%s: mode %zu zeta %a +- %a", what, k, e.zeta,
               e.zeta_sigma);
    // A forced mode is significant by its gain (3 sigma) or its free motion (the threshold).
    const bool driven =
        is_forced && std::isfinite(e.gain) && e.gain_sigma > 0.0 && std::abs(e.gain) >= 3.0 * e.gain_sigma;
    FUZZ_CHECK(driven || e.amplitude >= threshold * e.amplitude_sigma,
               "%s: mode %zu amplitude %a, sigma %a (threshold %.3g), gain %a +- %a", what, k, e.amplitude,
               e.amplitude_sigma, threshold, e.gain, e.gain_sigma);
    FUZZ_CHECK(std::isfinite(e.gain) && std::isfinite(e.gain_sigma) && (is_forced || e.gain == 0.0),
               "%s: mode %zu gain %a +- %a", what, k, e.gain, e.gain_sigma);
    if (k > 0)
      FUZZ_CHECK(f.modes[k - 1].freq <= e.freq, "%s: modes not by frequency: %a then %a", what, f.modes[k - 1].freq,
                 e.freq);
  }
  if (modes == 2)
    FUZZ_CHECK(f.modes[1].freq - f.modes[0].freq >= 3.0 * std::hypot(f.modes[0].freq_sigma, f.modes[1].freq_sigma),
               "%s: unresolved modes %a, %a", what, f.modes[0].freq, f.modes[1].freq);
}

bool try_fit(std::span<const double> t, std::span<const double> y, std::size_t modes, const char* what, ModeFit& out) {
  try {
    out = fit_modes(t, y, modes);
  } catch (const Error& e) {
    if (fuzz::verbose()) std::fprintf(stderr, "%s: Error: %s\n", what, e.what());
    return false;
  }
  if (fuzz::verbose())
    for (const ModeEstimate& e : out.modes)
      std::fprintf(stderr, "%s: freq %.9g +- %.3g zeta %.6g +- %.3g A %.6g +- %.3g\n", what, e.freq, e.freq_sigma,
                   e.zeta, e.zeta_sigma, e.amplitude, e.amplitude_sigma);
  check_fit(out, t, modes, what);
  return true;
}

void check_window(fuzz::Bytes& in, bool is_wild, const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  // The window functions' contract: finite, strictly increasing times.
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) return;
  if (n == 0) return;
  const double span = t.back() - t.front();
  const double from = is_wild ? in.any() : t.front() + in.in(-0.1, 1.1) * span;
  const double to = is_wild ? in.any() : t.front() + in.in(-0.1, 1.1) * span;
  try {
    const SampleRange r = samples_between(t, from, to);
    FUZZ_CHECK(from < to, "samples_between accepted from %a, to %a", from, to);
    FUZZ_CHECK(r.begin <= r.end && r.end <= n, "samples_between: [%zu, %zu) of %zu", r.begin, r.end, n);
    for (std::size_t i = r.begin; i < r.end; ++i)
      FUZZ_CHECK(t[i] >= from && t[i] <= to, "samples_between: t[%zu] = %a", i, t[i]);
    FUZZ_CHECK(r.begin == 0 || t[r.begin - 1] < from, "samples_between: begin %zu", r.begin);
    FUZZ_CHECK(r.end == n || t[r.end] > to, "samples_between: end %zu", r.end);
  } catch (const Error&) { FUZZ_CHECK(!(from < to), "samples_between refused from %a < to %a", from, to); }

  // A command: 0 until `change`, then a level (1 in 8: raw), held; maybe a blip anywhere.
  std::vector<double> command(n, 0.0);
  const std::size_t change = in.u16() % (n + 1);
  const double level = is_wild ? in.any() : in.in(-2.0, 2.0);
  for (std::size_t i = change; i < n; ++i) command[i] = level;
  if (in.u8() < 32) command[in.u16() % n] += finite_any(in);
  double settle = is_wild ? std::abs(finite_any(in)) : in.in(0.0, 0.2 * span);
  double largest = 0.0;
  for (double u : command) largest = std::max(largest, std::abs(u));
  std::size_t last = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (std::abs(command[i] - command[i - 1]) > 1e-9 * largest) last = i;
  double start = 0.0;
  try {
    start = free_decay_start(t, command, settle);
  } catch (const Error&) {
    FUZZ_CHECK(last > 0 && !(t[last] + settle <= t.back()),
               "free_decay_start refused: last change at %a + settle %a, log to %a", last > 0 ? t[last] : t[0], settle,
               t.back());
    return;
  }
  FUZZ_CHECK(start >= t.front() && start <= t.back(), "free_decay_start %a outside [%a, %a]", start, t.front(),
             t.back());
  FUZZ_CHECK(start == (last == 0 ? t.front() : t[last] + settle), "free_decay_start %a, want %a", start,
             last == 0 ? t.front() : t[last] + settle);
  // The fit on the free decay, as `posicast identify --command-column` does.
  const std::size_t b = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), start) - t.begin());
  FUZZ_CHECK(b < n, "free decay start %a after the log", start);
  ModeFit f;
  try_fit(std::span(t).subspan(b), std::span(y).subspan(b), 1, "fit_modes(window)", f);
}

// fit_forced_modes(t, y, u): the decay as the response, an input of held levels (a new level
// every 1 to 64 samples, wild values possible) read as acceleration, velocity or position; the
// fit either throws Error or passes check_fit (forced).
void run_forced(fuzz::Bytes& in, Rng& rng, std::span<const double> t, std::span<const double> y) {
  const auto kind = static_cast<InputKind>(in.u8() % 3);
  std::vector<double> u(t.size());
  double level = 0.0;
  for (std::size_t i = 0, next = 0; i < u.size(); ++i) {
    if (i >= next) level = in.flag() ? in.any() : rng.sym(), next = i + 1 + in.u8() % 64;
    u[i] = level;
  }
  ModeFit f;
  try {
    f = fit_forced_modes(t, y, u, kind, 1);
  } catch (const Error& e) {
    if (fuzz::verbose()) std::fprintf(stderr, "fit_forced_modes: Error: %s\n", e.what());
    return;
  }
  check_fit(f, t, 1, "fit_forced_modes", true);
}

void run_modes(fuzz::Bytes& in, std::uint8_t flags) {
  const bool is_wild = flags & wild;
  const double fs = is_wild ? in.any() : in.log_in(1.0, 1000.0);
  const std::size_t n = count_of(in.u16());
  const double t0 = is_wild ? finite_any(in) : in.in(-100.0, 100.0);
  const double scale = scale_of(in.u8());
  const int nmodes = in.u8() % 3;
  Mode m[2];
  for (int k = 0; k < nmodes; ++k) {
    // Frequencies up to 1e3 Hz at 1 Hz sampling: aliases and exact Nyquist multiples included.
    m[k].f = is_wild ? in.any() : in.log_in(1e-3, 1e3);
    m[k].zeta = is_wild ? in.any() : in.in(-0.05, 0.5);
    m[k].a = is_wild ? in.any() : in.in(-10.0, 10.0);  // 0 at the middle
    m[k].phase = in.in(0.0, two_pi);
  }
  const double offset = is_wild ? in.any() : in.in(-10.0, 10.0) * scale;
  const double drift = is_wild ? in.any() : in.in(-1.0, 1.0) * scale;
  const std::uint8_t nb = in.u8();
  const double noise = nb == 0 ? 0.0 : (is_wild ? std::abs(in.any()) : in.log_in(1e-9, 10.0) * scale);
  Rng rng{in.u32()};
  const double jit = (flags & jitter) ? in.in(0.0, 0.49) : 0.0;

  const double dt = 1.0 / fs;
  std::vector<double> t(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = t0 + (static_cast<double>(i) + jit * rng.sym()) * dt;
    const double tau = t[i] - t0;
    double v = offset + drift * tau;
    for (int k = 0; k < nmodes; ++k) {
      const double wn = two_pi * m[k].f;
      const double wd = wn * std::sqrt(std::max(0.0, 1.0 - m[k].zeta * m[k].zeta));
      v += m[k].a * scale * std::exp(-m[k].zeta * wn * tau) * std::cos(wd * tau + m[k].phase);
    }
    // Uniform noise of sd `noise` (bounded: see the accuracy check).
    y[i] = v + noise * std::sqrt(3.0) * rng.sym();
  }
  int raw_count = 0;
  if ((flags & raws) && n > 0) {
    raw_count = in.u8() % 8;
    for (int j = 0; j < raw_count; ++j) {
      const std::size_t i = in.u16() % n;
      if (in.flag()) t[i] = in.any();
      else y[i] = in.any();
    }
  }
  if (fuzz::verbose()) {
    std::fprintf(stderr,
                 "log: fs %.17g n %zu t0 %.17g scale %.3g offset %.6g drift %.6g noise %.3g jitter %.3g raws %d\n", fs,
                 n, t0, scale, offset, drift, noise, jit, raw_count);
    for (int k = 0; k < nmodes; ++k)
      std::fprintf(stderr, "  mode %d: f %.17g zeta %.17g a %.17g phase %.6g\n", k, m[k].f, m[k].zeta, m[k].a,
                   m[k].phase);
  }

  ModeFit f;
  if (try_fit(t, y, 1, "fit_modes(1)", f)) {
    // Accuracy: one clean, well-posed mode (see the top of the file).
    const int live = (nmodes >= 1 && m[0].a != 0.0) + (nmodes == 2 && m[1].a != 0.0);
    const Mode& truth = (nmodes >= 1 && m[0].a != 0.0) ? m[0] : m[1];
    const double amp = std::abs(truth.a) * scale;
    const double periods = truth.f * static_cast<double>(n - 1) * dt;
    if (!is_wild && raw_count == 0 && jit == 0.0 && live == 1 && std::abs(truth.a) >= 1e-3 && truth.zeta >= 0.0 &&
        truth.zeta <= 0.1 && truth.f <= fs / 4.0 && periods >= 20.0 && n >= 200 && noise <= 1e-2 * amp &&
        scale >= 1e-4 && scale <= 1e4) {
      const ModeEstimate& e = f.modes[0];
      static fuzz::Margin mf("fit_modes accuracy freq"), mz("fit_modes accuracy zeta"),
          ma("fit_modes accuracy amplitude");
      const double tf = 8.0 * e.freq_sigma + 1e-7 * truth.f, tz = 8.0 * e.zeta_sigma + 1e-7,
                   ta = 8.0 * e.amplitude_sigma + 1e-7 * amp;
      mf.record(std::abs(e.freq - truth.f), tf);
      mz.record(std::abs(e.zeta - truth.zeta), tz);
      ma.record(std::abs(e.amplitude - amp), ta);
      FUZZ_CHECK(std::abs(e.freq - truth.f) <= tf, "clean log: freq %.17g +- %.3g, truth %.17g", e.freq, e.freq_sigma,
                 truth.f);
      FUZZ_CHECK(std::abs(e.zeta - truth.zeta) <= tz, "clean log: zeta %.17g +- %.3g, truth %.17g", e.zeta,
                 e.zeta_sigma, truth.zeta);
      FUZZ_CHECK(std::abs(e.amplitude - amp) <= ta, "clean log: amplitude %.17g +- %.3g, truth %.17g", e.amplitude,
                 e.amplitude_sigma, amp);
    }
  }
  if (flags & two) try_fit(t, y, 2, "fit_modes(2)", f);
  if (flags & window) check_window(in, is_wild, t, y);
  if (flags & forced) run_forced(in, rng, t, y);
}

void run_drive(fuzz::Bytes& in, std::uint8_t flags) {
  const bool is_wild = flags & wild;
  const double fs = is_wild ? in.any() : in.log_in(20.0, 1000.0);
  const double d_pos = is_wild ? in.any() : in.in(0.0, 0.5);
  const double d_neg = in.flag() ? d_pos : (is_wild ? in.any() : in.in(0.0, 0.5));
  const double rate = is_wild ? in.any() : in.log_in(0.05, 50.0);
  const double scale = scale_of(in.u8());
  const std::uint8_t nb = in.u8();
  const double noise = nb == 0 ? 0.0 : (is_wild ? std::abs(in.any()) : in.log_in(1e-6, 1.0) * scale);
  const double jit = (flags & jitter) ? in.in(0.0, 0.49) : 0.0;
  Rng rng{in.u32()};
  const int holds = in.u8() % 41;

  Drive d;
  d.deadzone = d_pos * scale;
  d.deadzone_negative = d_neg * scale;
  d.rate_limit = rate * scale;
  const double dt = 1.0 / fs;
  const Expected<Chain> chain = make_drive_chain(d);
  Expected<ChainStream> stream = chain ? ChainStream::make(*chain, dt) : Expected<ChainStream>(chain.status());
  const bool valid_truth = stream.ok();  // else the "drive" passes the command through

  std::vector<double> t, u, v;
  std::size_t shortest = SIZE_MAX;
  for (int h = 0; h < holds && t.size() < 4000; ++h) {
    const double level = is_wild ? in.any() : in.in(-1.0, 1.0) * scale;
    const std::size_t len = std::min<std::size_t>(1 + in.u8() * 2, 4000 - t.size());
    shortest = std::min(shortest, len);
    for (std::size_t i = 0; i < len; ++i) {
      const double k = static_cast<double>(t.size());
      t.push_back((k + jit * rng.sym()) * dt);
      u.push_back(level);
      const double x = valid_truth ? stream->step(level) : level;
      v.push_back(x + noise * std::sqrt(3.0) * rng.sym());
    }
  }
  int raw_count = 0;
  if ((flags & raws) && !t.empty()) {
    raw_count = in.u8() % 8;
    for (int j = 0; j < raw_count; ++j) {
      const std::size_t i = in.u16() % t.size();
      switch (in.u8() % 3) {
        case 0: t[i] = in.any(); break;
        case 1: u[i] = in.any(); break;
        default: v[i] = in.any(); break;
      }
    }
  }
  if (fuzz::verbose())
    std::fprintf(
        stderr,
        "drive: fs %.17g d %.17g:%.17g rate %.17g scale %.3g noise %.3g jitter %.3g holds %d samples %zu raws %d%s\n",
        fs, d_pos, d_neg, rate, scale, noise, jit, holds, t.size(), raw_count, valid_truth ? "" : " (no valid drive)");

  DriveEstimate e;
  try {
    e = fit_drive(t, u, v);
  } catch (const Error& err) {
    if (fuzz::verbose()) std::fprintf(stderr, "fit_drive: Error: %s\n", err.what());
    return;
  }
  if (fuzz::verbose())
    std::fprintf(stderr,
                 "fit_drive: d %.9g+-%.3g : %.9g+-%.3g (pooled %.9g+-%.3g) rate %.9g+-%.3g noise %.3g steady %zu ramps "
                 "%zu/%zu\n",
                 e.deadzone_positive, e.deadzone_positive_sigma, e.deadzone_negative, e.deadzone_negative_sigma,
                 e.deadzone, e.deadzone_sigma, e.rate_limit, e.rate_limit_sigma, e.noise, e.steady_samples,
                 e.ramp_samples, e.ramps);
  for (double x : {e.deadzone, e.deadzone_sigma, e.deadzone_positive, e.deadzone_positive_sigma, e.deadzone_negative,
                   e.deadzone_negative_sigma, e.asymmetry_z, e.rate_limit, e.rate_limit_sigma, e.noise})
    FUZZ_CHECK(std::isfinite(x),
               "fit_drive: a non-finite number (d %a+-%a, %a+-%a, %a+-%a, z %a, rate %a+-%a, noise %a)", e.deadzone,
               e.deadzone_sigma, e.deadzone_positive, e.deadzone_positive_sigma, e.deadzone_negative,
               e.deadzone_negative_sigma, e.asymmetry_z, e.rate_limit, e.rate_limit_sigma, e.noise);
  FUZZ_CHECK(e.deadzone_sigma >= 0.0 && e.deadzone_positive_sigma >= 0.0 && e.deadzone_negative_sigma >= 0.0 &&
                 e.rate_limit_sigma >= 0.0 && e.noise >= 0.0,
             "fit_drive: negative sigma");
  FUZZ_CHECK(e.rate_limit > 0.0, "fit_drive: rate limit %a +- %a (not a rate limit)", e.rate_limit, e.rate_limit_sigma);
  FUZZ_CHECK(e.samples == t.size() && e.ramps >= 1 && e.ramp_samples >= 3 * e.ramps && e.ramp_samples <= t.size() &&
                 e.steady_samples >= 4 && e.steady_samples <= t.size(),
             "fit_drive: samples %zu steady %zu ramps %zu ramp samples %zu of %zu", e.samples, e.steady_samples,
             e.ramps, e.ramp_samples, t.size());
  const double spread = std::hypot(e.deadzone_positive_sigma, e.deadzone_negative_sigma);
  if (spread > 0.0)
    FUZZ_CHECK(e.asymmetric == (std::abs(e.asymmetry_z) > 3.0), "fit_drive: asymmetric %d, z %a", e.asymmetric,
               e.asymmetry_z);
  if (e.asymmetric)
    FUZZ_CHECK(e.deadzone == 0.5 * (e.deadzone_positive + e.deadzone_negative), "fit_drive: deadzone %a of %a, %a",
               e.deadzone, e.deadzone_positive, e.deadzone_negative);

  if (!is_wild && valid_truth && raw_count == 0 && jit == 0.0 && d_pos <= 0.3 && d_neg <= 0.3 && rate >= 0.5 &&
      rate <= 5.0 && fs >= 50.0 && fs <= 500.0 && noise <= 1e-2 * scale && shortest >= 40 && e.steady_samples >= 100 &&
      e.ramp_samples >= 30 && scale >= 1e-4 && scale <= 1e4) {
    static fuzz::Margin mp("fit_drive accuracy d_pos"), mn("fit_drive accuracy d_neg"), mr("fit_drive accuracy rate");
    const double tp = 8.0 * e.deadzone_positive_sigma + 1e-6 * scale,
                 tn = 8.0 * e.deadzone_negative_sigma + 1e-6 * scale,
                 tr = 8.0 * e.rate_limit_sigma + 1e-6 * rate * scale;
    mp.record(std::abs(e.deadzone_positive - d_pos * scale), tp);
    mn.record(std::abs(e.deadzone_negative - d_neg * scale), tn);
    mr.record(std::abs(e.rate_limit - rate * scale), tr);
    FUZZ_CHECK(std::abs(e.deadzone_positive - d_pos * scale) <= tp, "clean drive log: d_pos %.17g +- %.3g, truth %.17g",
               e.deadzone_positive, e.deadzone_positive_sigma, d_pos * scale);
    FUZZ_CHECK(std::abs(e.deadzone_negative - d_neg * scale) <= tn, "clean drive log: d_neg %.17g +- %.3g, truth %.17g",
               e.deadzone_negative, e.deadzone_negative_sigma, d_neg * scale);
    FUZZ_CHECK(std::abs(e.rate_limit - rate * scale) <= tr, "clean drive log: rate %.17g +- %.3g, truth %.17g",
               e.rate_limit, e.rate_limit_sigma, rate * scale);
  }
}

}  // namespace

// Layout: a flags byte (wild, two modes, raw samples, jitter, drive, window, forced), the free
// decay (run_modes, then the window and the forced fit if flagged), the drive log if flagged
// (run_drive).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  const std::uint8_t flags = in.u8();
  try {
    run_modes(in, flags);
    if (flags & drive) run_drive(in, flags);
  } catch (const Error& e) {
    FUZZ_CHECK(false, "an Error escaped a check (a window or the drive truth): %s", e.what());
  } catch (const std::exception& e) { FUZZ_CHECK(false, "an exception other than posicast::Error: %s", e.what()); }
  return 0;
}
