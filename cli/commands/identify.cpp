#include "commands/identify.hpp"

#include <cmath>
#include <ctime>
#include <span>

#include <fmt/format.h>

namespace posicast::cli {

namespace {
// Runs f, prefixing the message of an Error from the library with the file's name.
template <class F>
auto about(const std::string& path, F f) {
  try {
    return f();
  } catch (const Error& e) { throw Error(fmt::format("{}: {}", path, e.what())); }
}

nlohmann::json mode_json(const ModeEstimate& m, FitMethod method) {
  nlohmann::json j{{"freq", m.freq},
                   {"freq_sigma", m.freq_sigma},
                   {"zeta", m.zeta},
                   {"zeta_sigma", m.zeta_sigma},
                   {"amplitude", m.amplitude},
                   {"amplitude_sigma", m.amplitude_sigma},
                   {"wn", m.wn},
                   {"wd", m.wd}};
  if (method == FitMethod::forced) j.update({{"gain", m.gain}, {"gain_sigma", m.gain_sigma}});
  return j;
}

double seconds(const LogTime& x, double t0) { return x.from_start ? t0 + x.s : x.s; }
std::string typed(const LogTime& x) { return fmt::format("{}{}", x.from_start ? "+" : "", x.s); }

// "2026-12-24T01:53:03.250Z": epoch seconds as a UTC date, to the millisecond.
std::string utc_date(double epoch_s) {
  const double ms = std::round(epoch_s * 1e3);
  const auto s = static_cast<std::time_t>(std::floor(ms / 1e3));
  std::tm tm{};
  gmtime_r(&s, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                     tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms - static_cast<double>(s) * 1e3));
}

// The window's ends for the text (from the start of an epoch log, with its date) and the JSON.
std::string window_of(const ModeFit& fit, double t0, nlohmann::json& json) {
  if (!(t0 > epoch_threshold)) return fmt::format("{:.6g} to {:.6g} s", fit.from, fit.to);
  json["start_epoch"] = t0;
  json["from_start"] = fit.from - t0;
  json["to_start"] = fit.to - t0;
  return fmt::format("{:.6g} to {:.6g} s from the log's start at {}", fit.from - t0, fit.to - t0, utc_date(t0));
}
}  // namespace

nlohmann::json fit_fields(const ModeFit& fit) {
  nlohmann::json modes = nlohmann::json::array();
  for (const ModeEstimate& m : fit.modes) modes.push_back(mode_json(m, fit.method));
  nlohmann::json j{{"modes", modes},
                   {"offset", fit.offset},
                   {"drift", fit.drift},
                   {"residual_rms", fit.residual_rms},
                   {"from", fit.from},
                   {"to", fit.to},
                   {"samples", fit.samples},
                   {"method", fit_method_name(fit.method)},
                   {"noise",
                    {{"model", fit.noise.name()},
                     {"ar", fit.noise.ar},
                     {"sigma", fit.noise.sigma},
                     {"whiteness_p", fit.noise.whiteness_p},
                     {"lags", fit.noise.lags}}},
                   {"warnings", fit.warnings}};
  if (fit.modes.size() == 1) j.update(modes[0]);
  return j;
}

Report identify_report(const IdentifyRequest& r) {
  CsvColumns columns = r.columns;
  columns.values.resize(1);
  columns.skip_empty = true;  // a camera's frames in a faster log: the rows between are blank
  if (r.command_column) columns.values.push_back(*r.command_column);
  if (r.input_column) columns.values.push_back(*r.input_column);
  CsvLog log = read_log(r.in, columns, r.max_rows);
  for (double& v : log.values[0])
    if (!std::isfinite(v *= r.scale))
      throw Error(
          fmt::format("{}: --scale {} takes a value of {} past the largest double", r.in, r.scale, log.names[1]));
  const double t0 = log.t.front();
  if (r.from && r.to && !(seconds(*r.from, t0) < seconds(*r.to, t0)))
    throw Error(fmt::format("--from {} is not below --to {}", typed(*r.from), typed(*r.to)));
  const ModeFit fit = about(r.in, [&] {
    ModeLog m{log.t, log.values[0]};
    if (r.command_column) m.command = log.values[1];
    if (r.input_column) m.input = log.values.back(), m.input_kind = r.input;
    const auto at = [&](const std::optional<LogTime>& x) { return x ? std::optional(seconds(*x, t0)) : std::nullopt; };
    return identify_modes(m, {at(r.from), at(r.to), r.settle, r.modes});
  });
  Report out;
  out.json = fit_fields(fit);
  out.json["signal"] = log.names[1];
  if (r.input_column) out.json.update({{"input", *r.input_column}, {"input_kind", input_kind_name(r.input)}});
  if (r.scale != 1.0 || r.unit) {  // as Python's identify() without them: no fields of its own
    out.json["scale"] = r.scale;
    out.json["unit"] = r.unit ? nlohmann::json(*r.unit) : nlohmann::json(nullptr);
  }
  const std::string unit = r.unit ? " " + *r.unit : "";
  const std::string how = r.input_column ? fmt::format(", forced by {} ({})", *r.input_column, input_kind_name(r.input))
                          : r.command_column && !r.from
                              ? fmt::format(", after the last change of {}", *r.command_column)
                              : "";
  out.text = fmt::format("{} of {}: window {} ({} samples){}\n", log.names[1], r.in, window_of(fit, t0, out.json),
                         fit.samples, how);
  for (const ModeEstimate& m : fit.modes) {
    out.text +=
        fmt::format("  freq {:.6g} +- {:.2g} Hz (undamped), zeta {:.4g} +- {:.2g}, amplitude {:.4g} +- {:.2g}{}",
                    m.freq, m.freq_sigma, m.zeta, m.zeta_sigma, m.amplitude, m.amplitude_sigma, unit);
    out.text += fit.method == FitMethod::forced ? fmt::format(", gain {:.4g} +- {:.2g}\n", m.gain, m.gain_sigma) : "\n";
  }
  out.text += fmt::format("  offset {:.4g}, drift {:.3g} /s, residual rms {:.3g}, noise {} (uncertainties: 1 sigma)\n",
                          fit.offset, fit.drift, fit.residual_rms, fit.noise.name());
  for (const std::string& w : fit.warnings) out.text += fmt::format("  warning: {}\n", w);
  return out;
}

Report identify_drive_report(const IdentifyDriveRequest& r) {
  const CsvLog log =
      read_log(r.in, {r.time_column, {r.command_column, r.velocity_column}, false, r.dialect}, r.max_rows);
  const DriveEstimate d = about(r.in, [&] { return fit_drive(log.t, log.values[0], log.values[1]); });
  Report out;
  out.json = {{"deadzone", d.deadzone},
              {"deadzone_sigma", d.deadzone_sigma},
              {"deadzone_positive", d.deadzone_positive},
              {"deadzone_positive_sigma", d.deadzone_positive_sigma},
              {"deadzone_negative", d.deadzone_negative},
              {"deadzone_negative_sigma", d.deadzone_negative_sigma},
              {"asymmetric", d.asymmetric},
              {"asymmetry_z", d.asymmetry_z},
              {"rate_limit", d.rate_limit},
              {"rate_limit_sigma", d.rate_limit_sigma},
              {"noise", d.noise},
              {"samples", d.samples},
              {"steady_samples", d.steady_samples},
              {"ramp_samples", d.ramp_samples},
              {"ramps", d.ramps},
              {"command", log.names[1]},
              {"velocity", log.names[2]}};
  out.text = fmt::format("drive of {} ({} -> {}, {} samples)\n", r.in, log.names[1], log.names[2], d.samples);
  out.text += fmt::format(
      "  dead-zone {:.5g} +- {:.2g} ({}: positive {:.5g} +- {:.2g}, negative {:.5g} +- {:.2g}, z = {:.2f})\n",
      d.deadzone, d.deadzone_sigma, d.asymmetric ? "asymmetric" : "symmetric", d.deadzone_positive,
      d.deadzone_positive_sigma, d.deadzone_negative, d.deadzone_negative_sigma, d.asymmetry_z);
  out.text +=
      fmt::format("  rate limit {:.5g} +- {:.2g} /s ({} ramps, {} samples); noise {:.3g} (uncertainties: 1 sigma)\n",
                  d.rate_limit, d.rate_limit_sigma, d.ramps, d.ramp_samples, d.noise);
  return out;
}

}  // namespace posicast::cli
