#include "commands/modal.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace posicast::cli {

namespace {
// A number of the file's mode `i` under `key`, finite, or nullopt when absent.
std::optional<double> field(const nlohmann::json& mode, const char* key, const std::string& path, std::size_t i) {
  if (!mode.contains(key)) return std::nullopt;
  const nlohmann::json& v = mode.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw Error(fmt::format("{}: modes[{}].{} must be a finite number, got {}", path, i, key, v.dump()));
  return v.get<double>();
}

nlohmann::json parsed(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ArgumentError("modes_from", fmt::format(" {}: cannot be read", path));
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(fmt::format("{}: not identify's fields as JSON (at byte {})", path, e.byte));
  } catch (const nlohmann::json::exception&) {  // a number past a double's range (1e999)
    throw Error(fmt::format("{}: a number out of the range of a double: not identify's fields as JSON", path));
  }
}
}  // namespace

std::vector<WeightedMode> read_modes_file(const std::string& path, std::string* method, std::size_t* assumed) {
  const nlohmann::json j = parsed(path);
  if (!j.is_object() || !j.contains("modes") || !j.at("modes").is_array() || j.at("modes").empty())
    throw Error(
        fmt::format("{}: expected an object with \"modes\": [{{\"freq\": HZ, ...}}, ...] (identify's fields as "
                    "JSON), got none",
                    path));
  if (method) *method = j.contains("method") && j.at("method").is_string() ? j.at("method").get<std::string>() : "";
  std::vector<WeightedMode> out;
  if (assumed) *assumed = 0;
  for (std::size_t i = 0; i < j.at("modes").size(); ++i) {
    const nlohmann::json& m = j.at("modes").at(i);
    if (!m.is_object()) throw Error(fmt::format("{}: modes[{}] is not an object", path, i));
    const std::optional<double> freq = field(m, "freq", path, i);
    if (!freq) throw Error(fmt::format("{}: modes[{}] has no \"freq\" (Hz)", path, i));
    const double zeta = field(m, "zeta", path, i).value_or(0.0);
    const Expected<Mode> mode = Mode::make_hz(*freq, zeta);
    if (!mode)
      throw Error(fmt::format("{}: modes[{}]: freq {} Hz, zeta {}: {}", path, i, *freq, zeta, message(mode.status())));
    const std::optional<double> weight = field(m, "weight", path, i), gain = field(m, "gain", path, i);
    const double w = weight ? *weight : gain ? -*gain : 1.0;
    if (assumed && !weight && !gain) ++*assumed;
    if (!(std::isfinite(w) && w != 0.0))
      throw Error(
          fmt::format("{}: modes[{}]: weight {}: expected a finite weight other than 0 (as --modes)", path, i, w));
    if (i == kMaxPlantModes) throw Error(fmt::format("{}: more than {} modes (as --modes)", path, kMaxPlantModes));
    out.push_back({*mode, w});
  }
  return out;
}

PlantModes plant_modes(const PlantModesRequest& r, std::optional<double> length, double gravity, double zeta) {
  PlantModes out;
  if (r.mass_ratio && !r.rigging)
    throw ArgumentError("mass_ratio", " needs rigging, the payload's depth below the hook");
  if (r.rigging) {
    if (!length) throw ArgumentError("rigging", " needs the length of the hoist cable above the hook (m) too");
    if (!r.mass_ratio) throw ArgumentError("rigging", " needs mass_ratio, the payload's mass over the hook's, too");
    out.modes = double_pendulum_modes(*length, *r.rigging, *r.mass_ratio, zeta, gravity).payload_modes();
    out.from = {{"rigging", *r.rigging}, {"mass_ratio", *r.mass_ratio}, {"length", *length}};
  } else if (r.modes) {
    for (const auto& [freq, weight] : *r.modes) {
      const Expected<Mode> m = Mode::make_hz(freq, zeta);
      if (!m) throw ArgumentError("modes", fmt::format(": {} Hz at zeta {}: {}", freq, zeta, message(m.status())));
      out.modes.push_back({*m, weight});
    }
    out.from = "modes";
  } else if (r.modes_from) {
    std::string method;
    std::size_t assumed = 0;
    out.modes = read_modes_file(*r.modes_from, &method, &assumed);
    out.from = {{"file", *r.modes_from}, {"method", method}};
    if (assumed > 0) {
      const std::size_t n = out.modes.size();
      const std::string which = assumed < n ? fmt::format("{} of the modes", assumed)
                                : n == 1    ? "the mode"
                                            : "the modes";
      out.warnings.push_back(
          fmt::format("{} of {}{} {} no weight or gain: taken at weight 1, but how much a move drives each mode is "
                      "unknown (a free decay's log has no input); give the weights with the modes, or identify them "
                      "from a log with its input",
                      which, *r.modes_from, method.empty() ? "" : " (" + method + ")", assumed == 1 ? "has" : "have"));
    }
  }
  std::stable_sort(out.modes.begin(), out.modes.end(),
                   [](const WeightedMode& a, const WeightedMode& b) { return a.mode.wn() < b.mode.wn(); });
  return out;
}

void add_modal_residuals(Report& out, const PlantModes& plant, const ModalPrediction& residuals, PlantKind kind,
                         double H) {
  const bool crane = kind == PlantKind::crane_payload;
  const char* unit = crane ? "sway" : "residual_amplitude";
  nlohmann::json modes = nlohmann::json::array();
  std::string& t = out.text;
  t += fmt::format("plant of {} modes ({}):\n", residuals.modes.size(),
                   crane ? "sway in position units of the command's integral: m for m/s" : "the output's units");
  for (std::size_t i = 0; i < residuals.modes.size(); ++i) {
    const ModalResidual& m = residuals.modes[i];
    const std::optional<double> r_over_H =
        H != 0.0 ? std::optional<double>(m.r.magnitude() / std::abs(H)) : std::nullopt;
    modes.push_back({{"freq", m.mode.mode.freq_hz()},
                     {"wn", m.mode.mode.wn()},
                     {"zeta", m.mode.mode.zeta()},
                     {"weight", m.mode.weight},
                     {"r_value", m.r.magnitude()},
                     {"r_over_H", to_json(r_over_H)},
                     {unit, m.residual}});
    t += fmt::format("  mode {}: {:.6g} Hz, zeta {:.4g}, weight {:.6g}: |R| = {:.6g}{}, {} {:.6g}\n", i + 1,
                     m.mode.mode.freq_hz(), m.mode.mode.zeta(), m.mode.weight, m.r.magnitude(),
                     r_over_H ? fmt::format(" (|R|/H = {:.6g})", *r_over_H) : std::string(),
                     crane ? "sway |weight||R|/w_d" : "|weight| x residual amplitude", m.residual);
  }
  t +=
      fmt::format("  total {:.6g}: the sum over the modes, the most their residuals reach together\n", residuals.total);
  out.json["plant_modes"] = modes;
  out.json[crane ? "total_sway" : "total_residual_amplitude"] = residuals.total;
  for (const std::string& w : plant.warnings) t += fmt::format("  warning: {}\n", w);
  out.json["plant_modes_from"] = plant.from;
  out.json["plant_modes_warnings"] = plant.warnings;
}

}  // namespace posicast::cli
