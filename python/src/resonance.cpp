// posicast.resonance and posicast.excite on arrays (identify/resonance.hpp, analysis/excitation.hpp):
// the fields of posicast resonance --json and the test signal, with numpy arrays for the spectrum
// and the samples. No file, no JSON in between.
#include <optional>
#include <span>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "fields.hpp"

namespace posicast::python {

using namespace pybind11::literals;

namespace {
Vector array_of(const std::vector<double>& v) {
  Vector out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

py::dict candidate_fields(const ShaperCandidate& c) {
  py::list impulses;
  for (const Impulse& i : c.impulses) impulses.append(py::dict("t"_a = i.t, "a"_a = i.a));
  return py::dict("type"_a = std::string(shaper_type_name(c.type)), "freq"_a = c.freq, "zeta"_a = c.zeta,
                  "impulses"_a = impulses, "vibration"_a = c.vibration, "smoothing"_a = c.smoothing,
                  "max_accel"_a = c.max_accel, "score"_a = c.score);
}

SweepTest sweep_of(double lo, double hi, double rate, double accel_per_hz) { return {lo, hi, rate, accel_per_hz}; }

py::dict resonance_py(py::handle t, py::handle accel, const SweepTest& sweep, py::handle modes, double scv,
                      double segment) {
  const Vector tv = real_vector(t, "t");
  const Vector av = real_vector(accel, "accel");
  if (tv.size() != av.size()) throw py::value_error("t, accel: the arrays differ in length");
  require_increasing(tv, "t");
  require_int(modes, "modes");
  ResonanceOptions o{sweep, modes.cast<std::size_t>(), scv, true};
  const WelchSpectrum s = about("t, accel", [&] { return welch(span_of(tv), span_of(av), segment); });
  const ResonanceFit fit = naming_keywords([&] { return fit_resonance(s, s.psd[0], o); });
  py::list each, candidates;
  for (const ResonanceMode& m : fit.modes)
    each.append(py::dict("freq"_a = m.freq, "zeta"_a = m.zeta, "freq_sigma"_a = m.freq_sigma,
                         "zeta_sigma"_a = m.zeta_sigma, "amplitude"_a = m.amplitude, "gain"_a = m.gain));
  for (const ShaperCandidate& c : fit.candidates) candidates.append(candidate_fields(c));
  return py::dict("method"_a = "resonance", "modes"_a = each, "candidates"_a = candidates,
                  "recommended"_a = candidates[fit.recommended],
                  "noise"_a = py::dict("model"_a = "white", "psd"_a = fit.noise, "identified"_a = fit.noise_identified),
                  "residual_rms"_a = fit.residual_rms, "inflation"_a = fit.inflation, "warnings"_a = fit.warnings,
                  "fs"_a = s.fs,
                  "welch"_a = py::dict("window"_a = "hann", "overlap"_a = 0.5, "segment"_a = s.segment,
                                       "segments"_a = s.segments, "resolution"_a = s.resolution),
                  "freq"_a = array_of(s.freq), "psd"_a = array_of(s.psd[0]), "fitted"_a = array_of(fit.fitted));
}

py::dict excite_py(const SweepTest& sweep, std::optional<double> pulse, double accel, double duration, double dt) {
  const std::vector<AccelSegment> segments = naming_keywords([&] {
    return pulse ? pulse_segments({accel, *pulse, duration}) : sweep_segments(sweep);
  });
  std::vector<double> t, a, v, x;
  naming_keywords([&] {
    sample_profile(segments, dt, [&](double ti, double ai, double vi, double xi) {
      t.push_back(ti);
      a.push_back(ai);
      v.push_back(vi);
      x.push_back(xi);
    });
  });
  return py::dict("kind"_a = pulse ? "pulse" : "sweep", "duration"_a = segments.back().t_end, "t"_a = array_of(t),
                  "acceleration"_a = array_of(a), "velocity"_a = array_of(v), "position"_a = array_of(x));
}
}  // namespace

void bind_resonance(py::module_& m) {
  m.def(
      "_resonance",
      [](py::handle t, py::handle accel, double lo, double hi, double rate, double accel_per_hz, py::handle modes,
         double scv,
         double segment) { return resonance_py(t, accel, sweep_of(lo, hi, rate, accel_per_hz), modes, scv, segment); },
      "t"_a, "accel"_a, "lo"_a, "hi"_a, "rate"_a, "accel_per_hz"_a, "modes"_a, "scv"_a, "segment"_a,
      "Welch + fit_resonance on the arrays: the fields of posicast resonance --json, the spectrum as arrays");
  m.def(
      "_excite",
      [](double lo, double hi, double rate, double accel_per_hz, std::optional<double> pulse, double accel,
         double duration,
         double dt) { return excite_py(sweep_of(lo, hi, rate, accel_per_hz), pulse, accel, duration, dt); },
      "lo"_a, "hi"_a, "rate"_a, "accel_per_hz"_a, "pulse"_a, "accel"_a, "duration"_a, "dt"_a,
      "the test signal sampled: t, acceleration, velocity, position");
}

}  // namespace posicast::python
