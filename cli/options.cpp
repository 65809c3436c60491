#include "options.hpp"

#include <cmath>
#include <iostream>
#include <numbers>

#include <fmt/format.h>

namespace posicast::cli {

CLI::Validator number(std::string (*check)(double)) {
  return CLI::Validator(
      [check](std::string& text) -> std::string {
        const auto v = parse_double(text);
        if (!v) return fmt::format("expected a finite number, got '{}'", text);
        return check(*v);
      },
      "NUMBER");
}

void ModeOptions::add(CLI::App& app) {
  const auto hz = [](double f) -> std::string {
    if (check::natural_frequency(2.0 * std::numbers::pi * f).empty()) return {};
    return fmt::format("must be a finite frequency in [1.6e-10, 1.6e8] Hz, got {}", f);
  };
  freq_opt = app.add_option("--freq", freq, "natural frequency (Hz)")->check(number(hz));
  wn_opt = app.add_option("--wn", wn, "natural frequency (rad/s)")->check(number(check::natural_frequency));
  freq_opt->excludes(wn_opt);
  app.add_option("--zeta", zeta, "damping ratio in [0, 1)")->check(number(check::damping_ratio))
      ->capture_default_str();
}

Mode ModeOptions::mode() const {
  if (freq_opt->count() == 0 && wn_opt->count() == 0)
    throw Error("one of --freq HZ or --wn RAD_PER_S is required");
  return freq_opt->count() > 0 ? Mode::from_hz(freq, zeta) : Mode(wn, zeta);
}

void ShaperOptions::add(CLI::App& app, const std::string& flag, const std::string& fallback) {
  type = fallback;
  app.add_option(flag, type, "shaper family")
      ->check(CLI::IsMember(shaper_types()))
      ->capture_default_str();
}

void DriveOptions::add(CLI::App& app) {
  app.add_option("--deadzone", deadzone, "dead-zone width d (command units)")
      ->check(number(check::non_negative));
  inverse_opt = app.add_option("--inverse", inverse, "inverse dead-zone with modeled width d_m, eq. (25)")
                    ->check(number(check::non_negative));
  rate_opt = app.add_option("--rate-limit", rate, "rate limit (command units per second)")
                 ->check(number(check::positive));
  K_opt = app.add_option("--K", K, "rate limit as K = T/t_r of eq. (19): rate = H K / T")
              ->check(number(check::positive));
  rate_opt->excludes(K_opt);
  app.add_option("--plant", plant, "plant G: crane (eq. 15, trolley -> payload velocity) or oscillator")
      ->check(CLI::IsMember({"crane", "oscillator"}))
      ->capture_default_str();
}

void DriveOptions::apply(Move& move, double H) const {
  move.deadzone = deadzone;
  if (inverse_opt->count() > 0) move.inverse = inverse;
  if (rate_opt->count() > 0) move.rate_limit = rate;
  if (K_opt->count() > 0) {
    if (H == 0.0) throw Error("--K needs a command whose final value H is not 0 (rate = H K / T)");
    move.rate_limit = std::abs(H) * K / move.mode.period();
  }
  move.plant = plant == "oscillator" ? PlantKind::oscillator : PlantKind::crane_payload;
}

Interp parse_interp(const std::string& name) { return name == "linear" ? Interp::linear : Interp::hold; }

GridPlacement parse_placement(const std::string& name) {
  return name == "nearest" ? GridPlacement::nearest : GridPlacement::split;
}

nlohmann::json to_json(const Shaper& shaper) {
  nlohmann::json imp = nlohmann::json::array();
  for (const auto& p : shaper.impulses()) imp.push_back({{"t", p.t}, {"a", p.a}});
  return imp;
}

nlohmann::json to_json(const Mode& mode) {
  return {{"wn", mode.wn()}, {"freq_hz", mode.freq_hz()}, {"zeta", mode.zeta()}, {"wd", mode.wd()}};
}

namespace {
bool all_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& v : j) if (!all_finite(v)) return false;
  return true;
}
}  // namespace

void print_json(const nlohmann::json& j) {
  if (!all_finite(j)) throw Error("internal: a result is not finite");
  std::cout << j.dump(2) << '\n';
}

}  // namespace posicast::cli
