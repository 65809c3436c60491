#include "posicast/identify/drive_fit.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "posicast/rt/actuator.hpp"
#include "posicast/rt/chain_stream.hpp"

namespace posicast {

namespace {
struct Log {
  std::span<const double> t, u, v;
  double dt = 0.0;
};

struct Params {
  double d_pos = 0.0, d_neg = 0.0, rate = 0.0;
};

// Mean of x and the standard error of that mean (sample standard deviation / sqrt(n)).
struct Mean {
  double value = 0.0, sigma = 0.0, sd = 0.0;
  std::size_t n = 0;
};
Mean mean_of(const std::vector<double>& x) {
  Mean m;
  m.n = x.size();
  if (m.n < 2) return m;
  for (double v : x) m.value += v;
  m.value /= static_cast<double>(m.n);
  double ss = 0.0;
  for (double v : x) ss += (v - m.value) * (v - m.value);
  m.sd = std::sqrt(ss / static_cast<double>(m.n - 1));
  m.sigma = m.sd / std::sqrt(static_cast<double>(m.n));
  return m;
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x.empty() ? 0.0 : x[x.size() / 2];
}

// Runs [begin, end) of samples where pred(i) holds and key(i) is the same.
template <class Pred, class Key>
std::vector<std::pair<std::size_t, std::size_t>> runs(std::size_t n, Pred pred, Key key) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < n;) {
    if (!pred(i)) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < n && pred(j) && key(j) == key(i)) ++j;
    out.emplace_back(i, j);
    i = j;
  }
  return out;
}

std::size_t margin(std::size_t length) { return std::max<std::size_t>(2, length / 10); }

// The first guess: each hold's level from its last 30%, the widths from the holds clearly outside
// the dead-zone, the rate from the 25%-75% rise time of the transitions between them.
Params first_guess(const Log& g, double tolerance, double& noise) {
  const auto holds = runs(
      g.t.size(), [](std::size_t) { return true; }, [&](std::size_t i) { return std::round(g.u[i] / tolerance); });
  struct Level {
    std::size_t begin, end;
    double u, mean;
    std::size_t n;
  };
  std::vector<Level> levels;
  double ss = 0.0;
  std::size_t dof = 0;
  for (auto [b, e] : holds) {
    const std::size_t tail = (e - b) * 3 / 10;
    if (tail < 3) continue;
    std::vector<double> x(g.v.begin() + static_cast<std::ptrdiff_t>(e - tail),
                          g.v.begin() + static_cast<std::ptrdiff_t>(e));
    const Mean m = mean_of(x);
    ss += m.sd * m.sd * static_cast<double>(tail - 1);
    dof += tail - 1;
    levels.push_back({b, e, g.u[b], m.value, tail});
  }
  if (dof == 0) throw Error("no command is held for 10 samples or more: no steady velocity to measure");
  noise = std::sqrt(ss / static_cast<double>(dof));
  std::vector<double> pos, neg, rates;
  for (const Level& l : levels) {
    if (std::abs(l.mean) <= 5.0 * noise / std::sqrt(static_cast<double>(l.n))) continue;
    if (l.u > 0.0 && l.mean > 0.0) pos.push_back(l.u - l.mean);
    if (l.u < 0.0 && l.mean < 0.0) neg.push_back(l.mean - l.u);
  }
  if (pos.empty() && neg.empty())
    throw Error(
        "the velocity never leaves the dead-zone: no information on the dead-zone or the rate limit "
        "(command beyond it)");
  if (pos.empty() || neg.empty())
    throw Error(
        fmt::format("no {} command leaves the dead-zone: no information on deadzone_{} (command both ways "
                    "beyond it)",
                    pos.empty() ? "positive" : "negative", pos.empty() ? "positive" : "negative"));
  for (std::size_t j = 1; j < levels.size(); ++j) {
    const Level &a = levels[j - 1], &b = levels[j];
    const double delta = b.mean - a.mean;
    if (a.end != b.begin || std::abs(delta) < 20.0 * noise) continue;
    std::optional<double> t25, t75;
    for (std::size_t i = b.begin; i < b.end && !t75; ++i) {
      const double f = (g.v[i] - a.mean) / delta;
      if (!t25 && f >= 0.25) t25 = g.t[i];
      if (f >= 0.75) t75 = g.t[i];
    }
    if (t25 && t75 && *t75 > *t25) rates.push_back(0.5 * std::abs(delta) / (*t75 - *t25));
  }
  return {median(pos), median(neg), rates.empty() ? 1e3 * noise / g.dt + 1.0 : median(rates)};
}

// The model's velocity for the log's commands.
std::vector<double> model_velocity(const Log& g, const Params& p) {
  Drive drive;
  drive.deadzone = std::max(0.0, p.d_pos);
  drive.deadzone_negative = std::max(0.0, p.d_neg);
  drive.rate_limit = p.rate;
  ChainStream stream(drive_chain(drive), g.dt);
  std::vector<double> y(g.t.size());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = stream.step(g.u[i]);
  return y;
}

struct Step {
  Params p;
  Mean pos, neg, both;
  double rate_sigma = 0.0, noise = 0.0;
  std::size_t ramp_samples = 0, ramps = 0;
};

// Classifies the samples by the model of `p` and re-estimates the parameters from them.
Step re_estimate(const Log& g, const Params& p, double noise) {
  const std::vector<double> y = model_velocity(g, p);
  const std::size_t n = y.size();
  const double full = p.rate * g.dt;
  const auto dy = [&](std::size_t i) { return i == 0 ? 0.0 : y[i] - y[i - 1]; };
  std::vector<double> pos, neg, both;
  const auto steady = runs(
      n, [&](std::size_t i) { return i > 0 && dy(i) == 0.0 && std::abs(y[i]) > 3.0 * noise; },
      [&](std::size_t i) { return y[i]; });
  for (auto [b, e] : steady)
    for (std::size_t i = b + margin(e - b); i < e; ++i) {
      const double x = g.u[i] > 0.0 ? g.u[i] - g.v[i] : g.v[i] - g.u[i];  // the width, if steady
      (g.u[i] > 0.0 ? pos : neg).push_back(x);
      both.push_back(x);
    }
  Step s;
  s.pos = mean_of(pos);
  s.neg = mean_of(neg);
  s.both = mean_of(both);
  // The ramps: one slope, an intercept each.
  const auto ramps = runs(
      n, [&](std::size_t i) { return std::abs(dy(i)) >= full * (1.0 - 1e-9); },
      [&](std::size_t i) { return dy(i) > 0.0; });
  double sxy = 0.0, sxx = 0.0;
  struct Kept {
    std::size_t b, e;
    double sign, tm, vm;
  };
  std::vector<Kept> kept;
  for (auto [b, e] : ramps) {
    const std::size_t m = margin(e - b);
    if (e - b < 2 * m + 3) continue;
    Kept k{b + m, e - m, dy(b) > 0.0 ? 1.0 : -1.0, 0.0, 0.0};
    for (std::size_t i = k.b; i < k.e; ++i) k.tm += g.t[i], k.vm += g.v[i];
    k.tm /= static_cast<double>(k.e - k.b);
    k.vm /= static_cast<double>(k.e - k.b);
    for (std::size_t i = k.b; i < k.e; ++i) {
      sxy += k.sign * (g.t[i] - k.tm) * (g.v[i] - k.vm);
      sxx += (g.t[i] - k.tm) * (g.t[i] - k.tm);
    }
    s.ramp_samples += k.e - k.b;
    kept.push_back(k);
  }
  s.ramps = kept.size();
  s.p = {s.pos.value, s.neg.value, sxx > 0.0 ? sxy / sxx : p.rate};
  if (!(s.p.rate > 0.0) || !std::isfinite(s.p.rate))  // ramps that do not rise: no rate-limited drive
    throw Error(
        fmt::format("the transitions do not fit a rate-limited drive (their slope comes out {:.3g}): "
                    "no information on the rate limit",
                    s.p.rate));
  double ss = 0.0;
  for (const Kept& k : kept)
    for (std::size_t i = k.b; i < k.e; ++i) {
      const double r = g.v[i] - k.vm - k.sign * s.p.rate * (g.t[i] - k.tm);
      ss += r * r;
    }
  if (s.ramp_samples > s.ramps + 1)
    s.rate_sigma = std::sqrt(ss / static_cast<double>(s.ramp_samples - s.ramps - 1) / sxx);
  // Pooled within the sides (whose widths may differ).
  const double dof = static_cast<double>(s.pos.n + s.neg.n) - 2.0;
  s.noise = dof > 0.0 ? std::sqrt((static_cast<double>(s.pos.n - 1) * s.pos.sd * s.pos.sd +
                                   static_cast<double>(s.neg.n - 1) * s.neg.sd * s.neg.sd) /
                                  dof)
                      : 0.0;
  return s;
}

void check_log(std::span<const double> t, std::span<const double> u, std::span<const double> v) {
  if (t.size() != u.size() || t.size() != v.size())
    throw Error(fmt::format("{} times, {} commands, {} velocities", t.size(), u.size(), v.size()));
  if (t.size() < 50) throw Error(fmt::format("too short: {} samples, at least 50 needed", t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(u[i]) || !std::isfinite(v[i]))
      throw Error("samples must be finite numbers");
    if (i > 0 && !(t[i] > t[i - 1])) throw Error(fmt::format("times must increase (t = {} after {})", t[i], t[i - 1]));
  }
}
}  // namespace

DriveEstimate fit_drive(std::span<const double> t, std::span<const double> command, std::span<const double> velocity) {
  check_log(t, command, velocity);
  const Log g{t, command, velocity, (t.back() - t.front()) / static_cast<double>(t.size() - 1)};
  double largest = 0.0;
  for (double u : command) largest = std::max(largest, std::abs(u));
  double noise = 0.0;
  Params p = first_guess(g, 1e-9 * std::max(largest, 1e-300), noise);
  Step s;
  Params before = p;  // two rounds back: a sample on a margin may flip every other round
  bool settled = false;
  for (int it = 0; it < 20 && !settled; ++it) {
    s = re_estimate(g, p, noise);
    if (s.pos.n < 2 || s.neg.n < 2)
      throw Error(
          fmt::format("no steady {} velocity outside the dead-zone: no information on deadzone_{} (hold a "
                      "command beyond it)",
                      s.pos.n < 2 ? "positive" : "negative", s.pos.n < 2 ? "positive" : "negative"));
    if (s.ramps == 0)
      throw Error(
          "no transition is rate-limited over more than a few samples: no information on the rate limit "
          "(the velocity follows the command's steps at once)");
    // Settled: no parameter moves by 1% of its sigma (a sample near a margin may still flip).
    // (or they are where they were two rounds ago: a cycle of two classifications, which differ by a
    // sample at a ramp's margin; the last one is taken).
    const auto close = [&](const Params& q) {
      return std::abs(s.p.d_pos - q.d_pos) <= 0.01 * s.pos.sigma &&
             std::abs(s.p.d_neg - q.d_neg) <= 0.01 * s.neg.sigma && std::abs(s.p.rate - q.rate) <= 0.01 * s.rate_sigma;
    };
    settled = close(p) || (it > 0 && close(before));
    before = p;
    p = s.p;
    noise = s.noise;
  }
  if (!settled) throw Error("the drive fit did not settle on one classification of the samples in 20 rounds");
  DriveEstimate d;
  d.deadzone_positive = s.pos.value;
  d.deadzone_positive_sigma = s.pos.sigma;
  d.deadzone_negative = s.neg.value;
  d.deadzone_negative_sigma = s.neg.sigma;
  const double spread = std::hypot(s.pos.sigma, s.neg.sigma);
  d.asymmetry_z = spread > 0.0 ? (s.pos.value - s.neg.value) / spread : 0.0;
  d.asymmetric = spread > 0.0 ? std::abs(d.asymmetry_z) > 3.0 : s.pos.value != s.neg.value;
  d.deadzone = d.asymmetric ? 0.5 * (s.pos.value + s.neg.value) : s.both.value;
  d.deadzone_sigma = d.asymmetric ? 0.5 * std::hypot(s.pos.sigma, s.neg.sigma) : s.both.sigma;
  d.rate_limit = s.p.rate;
  d.rate_limit_sigma = s.rate_sigma;
  d.noise = s.noise;
  d.samples = t.size();
  d.steady_samples = s.both.n;
  d.ramp_samples = s.ramp_samples;
  d.ramps = s.ramps;
  // A log of values near the largest doubles can fit, but its sigmas (squares of them) overflow:
  // refused rather than reported as inf (fuzz_identify: velocities ~1e148 gave a rate sigma of inf).
  for (const double x :
       {d.deadzone, d.deadzone_sigma, d.deadzone_positive, d.deadzone_positive_sigma, d.deadzone_negative,
        d.deadzone_negative_sigma, d.asymmetry_z, d.rate_limit, d.rate_limit_sigma, d.noise})
    if (!std::isfinite(x))
      throw Error(
          fmt::format("the drive's estimate overflows a double (rate limit {:.3g} +- {:.3g}, dead-zone {:.3g} "
                      "+- {:.3g}): rescale the log's units",
                      d.rate_limit, d.rate_limit_sigma, d.deadzone, d.deadzone_sigma));
  return d;
}

}  // namespace posicast
