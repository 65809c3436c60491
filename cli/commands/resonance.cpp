#include "commands/resonance.hpp"

#include <array>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "posicast/io/output.hpp"

namespace posicast::cli {

namespace {
constexpr std::array<Axis, 4> kAxes{Axis::x, Axis::y, Axis::z, Axis::all};

template <class F>
auto naming_log(const std::string& path, F f) {
  try {
    return f();
  } catch (const ArgumentError&) {
    throw;  // an option's: named by naming_options
  } catch (const Error& e) { throw Error(fmt::format("{}: {}", path, e.what())); }
}

nlohmann::json shaper_candidate_json(const ShaperCandidate& c) {
  nlohmann::json impulses = nlohmann::json::array();
  for (const Impulse& i : c.impulses) impulses.push_back({{"t", i.t}, {"a", i.a}});
  return {{"type", shaper_type_name(c.type)},
          {"freq", c.freq},
          {"zeta", c.zeta},
          {"impulses", impulses},
          {"vibration", c.vibration},
          {"smoothing", c.smoothing},
          {"max_accel", c.max_accel},
          {"score", c.score}};
}

// Streams the log into a Welch accumulator: the three axes (or the one column).
WelchSpectrum read_spectrum(const ResonanceRequest& r, std::string& signal) {
  CsvColumns columns = r.columns;
  if (r.column) columns.values = {*r.column};
  else columns.values = {std::string("accel_x"), std::string("accel_y"), std::string("accel_z")};
  if (r.command_column) columns.values.push_back(*r.command_column);  // the last channel
  CsvReader reader(r.in, columns);
  signal = r.column              ? *r.column
           : r.axis == Axis::all ? "accel_x+accel_y+accel_z"
                                 : reader.names()[1 + static_cast<std::size_t>(r.axis)];
  WelchAccumulator acc(columns.values.size(), r.segment_seconds);
  double t = 0.0;
  std::vector<double> v(columns.values.size());
  while (reader.next(t, v)) acc.add(t, v);
  return naming_log(r.in, [&] { return acc.spectrum(); });
}

std::vector<double> fitted_psd(const WelchSpectrum& s, const ResonanceRequest& r) {
  if (r.column || s.psd.size() <= 2) return s.psd[0];
  if (r.axis != Axis::all) return s.psd[static_cast<std::size_t>(r.axis)];
  std::vector<double> sum(s.freq.size(), 0.0);
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += s.psd[c][i];
  return sum;
}

void write_psd(const std::string& path, const WelchSpectrum& s, const std::vector<double>& psd,
               const ResonanceFit& fit) {
  const bool axes = s.psd.size() >= 3;
  CsvWriter out(path, axes ? "freq,psd_x,psd_y,psd_z,psd_sum,fitted" : "freq,psd,fitted");
  for (std::size_t i = 0; i < s.freq.size(); ++i) {
    if (axes) {
      const double row[6] = {s.freq[i], s.psd[0][i], s.psd[1][i], s.psd[2][i], psd[i], fit.fitted[i]};
      out.row(row, 6);
    } else {
      const double row[3] = {s.freq[i], psd[i], fit.fitted[i]};
      out.row(row, 3);
    }
  }
  out.commit();
}

std::string text_of(const ResonanceRequest& r, const std::string& signal, const WelchSpectrum& s,
                    const ResonanceFit& fit) {
  std::string t = fmt::format(
      "{} of {}: {} rows, {:.6g} s at {:.6g} Hz; Welch: Hann, 50 % overlap, {} samples ({:.3g} Hz bins), {} segments\n",
      signal, r.in, s.samples, s.duration, s.fs, s.segment, s.resolution, s.segments);
  const std::string noise =
      fit.noise_identified ? fmt::format("{:.3g}/Hz", fit.noise) : std::string("far under the response");
  const SweepTest& w = r.options.sweep;
  t += fmt::format("  {}; noise floor {}, residual rms {:.3g} (ln)\n",
                   r.command_column
                       ? fmt::format("excitation: the spectrum of {}, band {}:{} Hz", *r.command_column, w.lo, w.hi)
                       : fmt::format("sweep {}:{} Hz at {} Hz/s, {} per Hz", w.lo, w.hi, w.rate, w.accel_per_hz),
                   noise, fit.residual_rms);
  for (const ResonanceMode& m : fit.modes)
    t += fmt::format("  mode: freq {:.5g} +- {:.2g} Hz, zeta {:.4g} +- {:.2g}, amplitude {:.4g} (1 sigma)\n", m.freq,
                     m.freq_sigma, m.zeta, m.zeta_sigma, m.amplitude);
  if (!fit.candidates.empty()) {
    t += "  shaper     freq Hz  vibration  smoothing  max_accel\n";
    for (std::size_t i = 0; i < fit.candidates.size(); ++i) {
      const ShaperCandidate& c = fit.candidates[i];
      t += fmt::format("  {:<9} {:>8.1f}  {:>8.2f} %  {:>9.3f}  {:>9.0f}{}\n", shaper_type_name(c.type), c.freq,
                       100.0 * c.vibration, c.smoothing, c.max_accel, i == fit.recommended ? "  <- recommended" : "");
    }
  }
  for (const std::string& warning : fit.warnings) t += "  warning: " + warning + "\n";
  return t;
}
}  // namespace

std::span<const Axis> axes() noexcept { return kAxes; }
std::string_view axis_name(Axis a) noexcept {
  switch (a) {
    case Axis::x: return "x";
    case Axis::y: return "y";
    case Axis::z: return "z";
    case Axis::all: return "all";
  }
  return "unknown";
}

Report resonance_report(const ResonanceRequest& r) {
  if (r.psd_out) naming_options([&] { refuse_output_over_input(r.in, *r.psd_out, "psd_out"); });
  std::string signal;
  const WelchSpectrum s = read_spectrum(r, signal);
  const std::vector<double> psd = fitted_psd(s, r);
  const std::span<const double> excitation = r.command_column ? std::span(s.psd.back()) : std::span<const double>();
  const ResonanceFit fit =
      naming_log(r.in, [&] { return naming_options([&] { return fit_resonance(s, psd, r.options, excitation); }); });
  if (r.psd_out) write_psd(*r.psd_out, s, psd, fit);
  nlohmann::json modes = nlohmann::json::array(), candidates = nlohmann::json::array();
  for (const ResonanceMode& m : fit.modes)
    modes.push_back({{"freq", m.freq},
                     {"zeta", m.zeta},
                     {"freq_sigma", m.freq_sigma},
                     {"zeta_sigma", m.zeta_sigma},
                     {"amplitude", m.amplitude},
                     {"gain", m.gain}});
  for (const ShaperCandidate& c : fit.candidates) candidates.push_back(shaper_candidate_json(c));
  Report out;
  out.json = {{"method", std::string(fit_method_name(FitMethod::resonance))},
              {"signal", signal},
              {"samples", s.samples},
              {"fs", s.fs},
              {"duration", s.duration},
              {"welch",
               {{"window", "hann"},
                {"overlap", 0.5},
                {"segment", s.segment},
                {"segments", s.segments},
                {"resolution", s.resolution}}},
              {"sweep",
               {{"lo", r.options.sweep.lo},
                {"hi", r.options.sweep.hi},
                {"rate", r.options.sweep.rate},
                {"accel_per_hz", r.options.sweep.accel_per_hz}}},
              {"modes", modes},
              {"excitation", r.command_column ? *r.command_column : std::string("sweep")},
              {"noise", {{"model", "white"}, {"psd", fit.noise}, {"identified", fit.noise_identified}}},
              {"residual_rms", fit.residual_rms},
              {"inflation", fit.inflation},
              {"warnings", fit.warnings},
              {"candidates", candidates},
              {"recommended", candidates.empty() ? nlohmann::json(nullptr) : candidates[fit.recommended]}};
  out.text = text_of(r, signal, s, fit);
  return out;
}

Report excite_report(const ExciteRequest& r) {
  const std::vector<AccelSegment> segments =
      naming_options([&] { return r.pulse ? pulse_segments(*r.pulse) : sweep_segments(r.sweep); });
  std::size_t rows = 0;
  Report out;
  if (r.response.empty()) {
    CsvWriter csv(r.out, fmt::format("t,{}", profile_name(r.profile)));
    naming_options([&] {
      sample_profile(segments, r.dt, [&](double t, double a, double v, double x) {
        const double row[2] = {t, r.profile == Profile::acceleration ? a : r.profile == Profile::velocity ? v : x};
        csv.row(row, 2);
        ++rows;
      });
    });
    csv.commit();
  } else {
    CsvWriter csv(r.out, r.log_command ? "#time,accel_x,accel_y,accel_z,command" : "#time,accel_x,accel_y,accel_z");
    std::mt19937_64 rng(r.seed ^ 0x9e3779b97f4a7c15ull);
    std::normal_distribution<double> g(0.0, 1.0);
    naming_options([&] {
      simulate_resonance_test(segments, r.dt, r.response, r.noise, r.seed, [&](double t, double a, double y) {
        const double row[5] = {t, y, r.noise * g(rng), r.noise * g(rng), a};
        csv.row(row, r.log_command ? 5 : 4);
        ++rows;
      });
    });
    csv.commit();
  }
  const double duration = segments.back().t_end;
  out.json = {{"samples", rows},
              {"duration", duration},
              {"kind", r.pulse ? "pulse" : "sweep"},
              {"profile", r.response.empty() ? profile_name(r.profile) : "accelerometer"},
              {"out", r.out}};
  out.text = fmt::format("{} {} s, {} rows to {}\n", r.pulse ? "pulse" : "sweep", duration, rows, r.out);
  out.to_stderr = r.out == "-";
  return out;
}

}  // namespace posicast::cli
