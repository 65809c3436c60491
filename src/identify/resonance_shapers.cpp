// shaper_candidates: Klipper's shaper choice on the fitted modes (identify/resonance.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "posicast/identify/resonance.hpp"
#include "posicast/rt/shaper_families.hpp"
#include "posicast/rt/status.hpp"

namespace posicast {

namespace {
constexpr std::array<ShaperType, 6> klipper_families{ShaperType::zv,          ShaperType::mzv,
                                                     ShaperType::zvd,         ShaperType::ei,
                                                     ShaperType::two_hump_ei, ShaperType::three_hump_ei};
constexpr double max_shaper_freq = 150.0, freq_step = 0.2;

// The fitted response to the excitation at 0.2 Hz steps, once per shift of every mode's frequency
// by `shift` of its sigma, kept at the points where one of them is above 1/20 of its peak (the
// others count for nothing in Klipper's remaining vibrations).
struct Spectra {
  std::vector<double> f;
  std::vector<std::vector<double>> psd;  // per shift
};

Spectra response_spectra(std::span<const ResonanceMode> modes, const SweepTest& sweep,
                         const std::function<double(double)>& E) {
  std::vector<double> f;
  for (double x = sweep.lo; x <= sweep.hi; x += freq_step) f.push_back(x);
  std::vector<std::vector<double>> all;
  std::vector<bool> keep(f.size(), false);
  for (double shift : {0.0, -2.0, 2.0}) {
    std::vector<double> p(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      std::complex<double> h = 0.0;
      for (const ResonanceMode& m : modes) {
        const double r = f[i] / (m.freq + shift * m.freq_sigma);
        h += m.gain / std::complex<double>(1.0 - r * r, 2.0 * m.zeta * r);
      }
      p[i] = (E ? E(f[i]) : sweep_psd(sweep, f[i], 1.0)) * std::norm(h);
    }
    const double threshold = *std::max_element(p.begin(), p.end()) / 20.0;
    for (std::size_t i = 0; i < f.size(); ++i) keep[i] = keep[i] || p[i] > threshold;
    all.push_back(std::move(p));
  }
  Spectra out;
  out.psd.resize(all.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!keep[i]) continue;
    out.f.push_back(f[i]);
    for (std::size_t s = 0; s < all.size(); ++s) out.psd[s].push_back(all[s][i]);
  }
  return out;
}

struct Tested {
  double freq = 0.0, vibration = 0.0, smoothing = 0.0, score = 0.0;
};

std::vector<Impulse> scaled_impulses(const Shaper& at_1hz, double freq) {
  std::vector<Impulse> out = at_1hz.impulses();
  for (Impulse& i : out) i.t /= freq;
  return out;
}

// Klipper's fit_shaper for one family, designed for zeta (at 1 Hz, then time-scaled).
ShaperCandidate fit_family(ShaperType type, double zeta, const Spectra& spectra, const std::array<double, 3>& zetas,
                           double lo, double scv) {
  const ShaperFamily* family = find_shaper_family(type);
  const double z = std::clamp(zeta, 0.0, family ? family->zeta_max : 0.3);
  const Shaper unit = design_shaper(type, Mode::from_hz(1.0, z)).value();
  std::vector<Tested> results;
  std::vector<double> att(spectra.f.size());
  std::size_t best = 0;
  const int steps = static_cast<int>(std::floor((max_shaper_freq - lo) / freq_step));
  for (int k = steps; k >= 0; --k) {  // from the highest frequency down, as Klipper
    const double f = lo + k * freq_step;
    const std::vector<Impulse> imp = scaled_impulses(unit, f);
    Tested t{f, 0.0, shaper_smoothing(imp, klipper_accel, scv), 0.0};
    for (double dr : zetas) {  // the attenuation once per damping, then each spectrum
      for (std::size_t i = 0; i < att.size(); ++i) att[i] = shaper_attenuation(imp, spectra.f[i], dr);
      for (const auto& p : spectra.psd) t.vibration = std::max(t.vibration, remaining_vibration(att, p));
    }
    t.score = t.smoothing * (std::pow(t.vibration, 1.5) + 0.2 * t.vibration + 0.01);
    results.push_back(t);
    if (results[best].vibration > t.vibration) best = results.size() - 1;
  }
  std::size_t chosen = best;
  for (std::size_t i = results.size(); i-- > 0;)
    if (results[i].vibration < results[best].vibration * 1.1 && results[i].score < results[chosen].score) chosen = i;
  const Tested& c = results[chosen];
  ShaperCandidate out{type, c.freq, z, scaled_impulses(unit, c.freq), c.vibration, c.smoothing, 0.0, c.score};
  out.max_accel = shaper_max_accel(out.impulses, scv);
  return out;
}
}  // namespace

std::vector<ShaperCandidate> shaper_candidates(std::span<const ResonanceMode> modes, const SweepTest& sweep, double scv,
                                               std::size_t& recommended, const std::function<double(double)>& E) {
  if (modes.empty()) throw ArgumentError("modes", " must hold at least one mode");
  const ResonanceMode& strong = *std::max_element(
      modes.begin(), modes.end(), [](const auto& a, const auto& b) { return a.amplitude < b.amplitude; });
  const Spectra spectra = response_spectra(modes, sweep, E);
  const std::array<double, 3> zetas{strong.zeta, std::max(strong.zeta - 2.0 * strong.zeta_sigma, 0.001),
                                    strong.zeta + 2.0 * strong.zeta_sigma};
  std::vector<ShaperCandidate> out;
  const double lo = std::max(5.0, sweep.lo);
  for (ShaperType type : klipper_families) out.push_back(fit_family(type, strong.zeta, spectra, zetas, lo, scv));
  // find_best_shaper over Klipper's autotune families (zvd is not one).
  recommended = 0;
  for (std::size_t i = 1; i < out.size(); ++i) {
    if (out[i].type == ShaperType::zvd) continue;
    const ShaperCandidate& b = out[recommended];
    if (out[i].score * 1.2 < b.score || (out[i].score * 1.05 < b.score && out[i].smoothing * 1.1 < b.smoothing))
      recommended = i;
  }
  return out;
}

}  // namespace posicast
