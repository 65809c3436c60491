#include "options.hpp"

#include <charconv>
#include <cstdint>
#include <numbers>
#include <string_view>

#include <fmt/format.h>

namespace posicast::cli {

namespace {
// An option's text as it may be echoed: at most 40 bytes, non-printable ones as '?'.
std::string echo(std::string_view text) {
  std::string out;
  for (char c : text.substr(0, 40)) out += static_cast<unsigned char>(c) >= 0x20 && c != 0x7f ? c : '?';
  return text.size() > 40 ? out + "..." : out;
}
}  // namespace

CLI::Validator number(std::string (*check)(double)) {
  return CLI::Validator(
      [check](std::string& text) -> std::string {
        const auto v = parse_double(text);
        if (!v) return fmt::format("expected a finite number, got '{}'", echo(text));
        text = fmt::format("{}", *v);  // what CLI11 converts: no surrounding blanks, full precision
        return check(*v);
      },
      "NUMBER");
}

CLI::Validator count(std::uint64_t lo) {
  return CLI::Validator(
      [lo](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || v < lo)
          return fmt::format("expected a whole number >= {} (at most 18446744073709551615), got '{}'", lo, echo(text));
        return {};
      },
      "COUNT");
}

void ModeOptions::add(CLI::App& app) {
  const auto hz = [](double f) -> std::string {
    if (check::natural_frequency(2.0 * std::numbers::pi * f).empty()) return {};
    return fmt::format("must be a finite frequency in [{:.9g}, {:.9g}] Hz, got {}", 1e-9 / (2.0 * std::numbers::pi),
                       1e9 / (2.0 * std::numbers::pi), f);
  };
  auto* freq_opt = app.add_option("--freq", freq, "natural frequency (Hz)")->transform(number(hz));
  auto* wn_opt = app.add_option("--wn", wn, "natural frequency (rad/s)")->transform(number(check::natural_frequency));
  freq_opt->excludes(wn_opt);
  app.add_option("--zeta", zeta, "damping ratio in [0, 1)")->transform(number(check::damping_ratio))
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
  app.add_option("--deadzone", d.deadzone, "dead-zone width d (command units)")->transform(number(check::width));
  app.add_option("--inverse", d.inverse, "inverse dead-zone with modeled width d_m, eq. (25)")
      ->transform(number(check::width));
  auto* rate = app.add_option("--rate-limit", d.rate_limit, "rate limit (command units per second)")
                   ->transform(number(check::positive));
  auto* K = app.add_option("--K", d.K, "rate limit as K = T/t_r of eq. (19): rate = H K / T")
                ->transform(number(check::positive));
  rate->excludes(K);
  add_choice(app, "--plant", d.plant, plant_kinds(), plant_name,
             "plant G: crane (eq. 15, trolley -> payload velocity) or oscillator");
}

void StreamOptions::add(CLI::App& app) {
  app.add_option("--in", io.in, "input CSV (header, then rows t,u)")->required();
  app.add_option("--out", io.out, "output CSV, written only when the whole run succeeds")->required();
  auto* dt = app.add_option("--dt", io.dt, "sample step (s); resamples the input. Default: the input's own, uniform step")
                 ->transform(number(check::positive));
  add_interp(app, io.interp, "how input rows join when resampled with --dt: hold or linear")->needs(dt);
  app.add_option("--max-rows", io.max_rows, "refuse a run that would write more rows")
      ->transform(count(1))
      ->capture_default_str();
  add_choice(app, "--placement", io.placement, placements(), placement_name,
             "impulses off the sample grid: split (between neighbours) or nearest");
}

}  // namespace posicast::cli
