#include "options.hpp"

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
  auto* freq_opt = app.add_option("--freq", freq, "natural frequency (Hz)")->check(number(hz));
  auto* wn_opt = app.add_option("--wn", wn, "natural frequency (rad/s)")->check(number(check::natural_frequency));
  freq_opt->excludes(wn_opt);
  app.add_option("--zeta", zeta, "damping ratio in [0, 1)")->check(number(check::damping_ratio))
      ->capture_default_str();
}

Mode ModeOptions::mode() const {
  if (freq) return Mode::from_hz(*freq, zeta);
  if (wn) return Mode(*wn, zeta);
  throw Error("one of --freq HZ or --wn RAD_PER_S is required");
}

void ShaperOptions::add(CLI::App& app) {
  // Two options rather than one with two names, so that an error names the one the user typed.
  auto* shaper = add_choice(app, "--shaper", type, designable_shaper_types(), shaper_type_name, "shaper family");
  add_choice(app, "--type", type, designable_shaper_types(), shaper_type_name, "the same as --shaper")->excludes(shaper);
}

CLI::Option* add_interp(CLI::App& app, Interp& interp, const std::string& help) {
  return add_choice(app, "--interp", interp, interps(), interp_name, help);
}

void DriveOptions::add(CLI::App& app) {
  DriveRequest& d = drive;
  app.add_option("--deadzone", d.deadzone, "dead-zone width d (command units)")->check(number(check::non_negative));
  app.add_option("--inverse", d.inverse, "inverse dead-zone with modeled width d_m, eq. (25)")
      ->check(number(check::non_negative));
  auto* rate = app.add_option("--rate-limit", d.rate_limit, "rate limit (command units per second)")
                   ->check(number(check::positive));
  auto* K = app.add_option("--K", d.K, "rate limit as K = T/t_r of eq. (19): rate = H K / T")
                ->check(number(check::positive));
  rate->excludes(K);
  add_choice(app, "--plant", d.plant, plant_kinds(), plant_name,
             "plant G: crane (eq. 15, trolley -> payload velocity) or oscillator");
}

void StreamOptions::add(CLI::App& app) {
  app.add_option("--in", io.in, "input CSV (header, then rows t,u)")->required();
  app.add_option("--out", io.out, "output CSV, written only when the whole run succeeds")->required();
  auto* dt = app.add_option("--dt", io.dt, "sample step (s); resamples the input. Default: the input's own, uniform step")
                 ->check(number(check::positive));
  add_interp(app, io.interp, "how input rows join when resampled with --dt: hold or linear")->needs(dt);
  add_choice(app, "--placement", io.placement, placements(), placement_name,
             "impulses off the sample grid: split (between neighbours) or nearest");
}

}  // namespace posicast::cli
