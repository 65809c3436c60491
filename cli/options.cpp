#include "options.hpp"

#include "posicast/analysis/parallel.hpp"
#include "posicast/analysis/range_design.hpp"
#include "posicast/io/output.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <numbers>
#include <string_view>

#include <fmt/format.h>

namespace posicast::cli {

std::string echo(std::string_view text) {
  std::string out;
  for (char c : text.substr(0, 40)) out += static_cast<unsigned char>(c) >= 0x20 && c != 0x7f ? c : '?';
  return text.size() > 40 ? out + "..." : out;
}

namespace {
// number() with any check, e.g. one reading a drive block's parameter.
template <class Check>
CLI::Validator checked_number(Check check) {
  return CLI::Validator(
      [check](std::string& text) -> std::string {
        const auto v = parse_double(text);
        if (!v) return fmt::format("expected a finite number, got '{}'", echo(text));
        text = fmt::format("{}", *v);  // what CLI11 converts: no surrounding blanks, full precision
        return check(*v);
      },
      "NUMBER");
}
}  // namespace

CLI::Validator number(std::string (*check)(double)) { return checked_number(check); }

CLI::Validator count(std::uint64_t lo, std::uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || v < lo || v > hi)
          return hi == UINT64_MAX
                     ? fmt::format("expected a whole number >= {} (at most {}), got '{}'", lo, hi, echo(text))
                     : fmt::format("expected a whole number from {} to {}, got '{}'", lo, hi, echo(text));
        return {};
      },
      "COUNT");
}

namespace {

// --PREFIXfreq | --PREFIXwn and --PREFIXzeta, each once or (repeatable) once per mode.
void add_modes(CLI::App& app, const std::string& prefix, const std::string& what, std::vector<double>& freq,
               std::vector<double>& wn, std::vector<double>& zeta, bool repeatable) {
  const std::string per = repeatable ? " (once per mode)" : "";
  auto* f = app.add_option("--" + prefix + "freq", freq, what + "natural frequency (Hz)" + per)
                ->transform(number(check::frequency_hz));
  auto* w = app.add_option("--" + prefix + "wn", wn, what + "natural frequency (rad/s)" + per)
                ->transform(number(check::natural_frequency));
  auto* z = app.add_option("--" + prefix + "zeta", zeta,
                           what + "damping ratio in [0, 1)" + (repeatable ? " (once, or once per mode)" : "") +
                               (prefix.empty() ? "" : "; default: --zeta's"))
                ->transform(number(check::damping_ratio));
  f->excludes(w);
  if (!repeatable)
    for (auto* o : {f, w, z}) o->multi_option_policy(CLI::MultiOptionPolicy::Throw)->expected(1);
  else
    for (auto* o : {f, w, z}) o->allow_extra_args(false);
}

// One Mode per frequency; zeta once for all or once per mode. `flag`: the options' prefix.
// "T:A,T:A,..." as impulses (times >= 0, amplitudes finite; at most 10^6 of them), or nullopt.
std::optional<std::vector<Impulse>> parse_impulses(std::string_view text) {
  std::vector<Impulse> out;
  while (true) {
    const std::size_t comma = std::min(text.find(','), text.size());
    const std::string_view item = text.substr(0, comma);
    const std::size_t colon = item.find(':');
    if (colon == std::string_view::npos || out.size() >= 1000000) return std::nullopt;
    const auto t = parse_double(item.substr(0, colon));
    const auto a = parse_double(item.substr(colon + 1));
    if (!t || !a || !valid::non_negative(*t)) return std::nullopt;
    out.push_back({*t, *a});
    if (comma == text.size()) return out;
    text.remove_prefix(comma + 1);
  }
}

// "LO:HI" as two numbers, or nullopt.
std::optional<std::pair<double, double>> parse_range(std::string_view text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  const auto lo = parse_double(text.substr(0, colon));
  const auto hi = parse_double(text.substr(colon + 1));
  if (!lo || !hi) return std::nullopt;
  return std::pair{*lo, *hi};
}
}  // namespace

CLI::Option* add_impulses(CLI::App& app, std::optional<std::vector<Impulse>>& target, const std::string& help) {
  return app
      .add_option_function<std::string>(
          "--impulses", [&target](const std::string& s) { target = parse_impulses(s); }, help)
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            if (parse_impulses(text)) return {};
            return fmt::format("expected impulses T:A,T:A,... (times >= 0 s, finite amplitudes), got '{}'", echo(text));
          },
          "T:A,..."));
}

CLI::Option* add_range(CLI::App& app, const std::string& flag, std::optional<std::pair<double, double>>& target,
                       bool (*ok)(double, double), const std::string& expected, const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag, [&target](const std::string& s) { target = parse_range(s); }, help)
      ->check(CLI::Validator(
          [ok, expected](std::string& text) -> std::string {
            const auto r = parse_range(text);
            if (!r || !ok(r->first, r->second))
              return fmt::format("expected LO:HI, {}, got '{}'", expected, echo(text));
            return {};
          },
          "LO:HI"));
}

void ModeOptions::add(CLI::App& app, bool repeatable) {
  add_modes(app, "", "", freq, wn, zeta, repeatable);
  if (repeatable) return;
  auto* l = app.add_option("--length", length, "a pendulum's cable length L (m): wn = sqrt(g/L); sway in m")
                ->transform(number(check::positive));
  l->excludes(app.get_option("--freq"))->excludes(app.get_option("--wn"));
  app.add_option("--gravity", gravity, "g for --length, --length-column and --length-range (m/s^2)")
      ->transform(number(check::positive))
      ->capture_default_str();
}

std::vector<Mode> ModeOptions::modes() const {
  if (length) {
    const double z = zeta.empty() ? 0.0 : zeta.front();
    return {naming_options([&] { return Mode(pendulum_wn(*length, gravity), z); })};
  }
  if (freq.empty() && wn.empty()) throw Error("one of --freq HZ, --wn RAD_PER_S or --length M is required");
  return naming_options([&] { return modes_of(freq, wn, zeta); });
}

Mode ModeOptions::mode() const { return modes().front(); }

namespace {
// "F:W,F:W,...": frequencies (Hz, > 0) and finite weights != 0, or nullopt.
std::optional<std::vector<std::pair<double, double>>> parse_weighted_modes(std::string_view text) {
  std::vector<std::pair<double, double>> out;
  while (true) {
    const std::size_t comma = std::min(text.find(','), text.size());
    const auto pair = parse_range(text.substr(0, comma));
    if (!pair || !(pair->first > 0.0) || pair->second == 0.0 || out.size() >= kMaxPlantModes) return std::nullopt;
    out.push_back(*pair);
    if (comma == text.size()) return out;
    text.remove_prefix(comma + 1);
  }
}
}  // namespace

CLI::Option* add_rigging(CLI::App& app, std::optional<double>& rigging, std::optional<double>& mass_ratio,
                         const std::string& help) {
  auto* depth = app.add_option("--rigging", rigging, help)->transform(number(check::positive));
  auto* ratio = app.add_option("--mass-ratio", mass_ratio, "with --rigging: the payload's mass over the hook's")
                    ->transform(number(check::positive));
  depth->needs(ratio);
  ratio->needs(depth);
  return depth;
}

void PlantModeOptions::add(CLI::App& app) {
  auto* rigging = add_rigging(app, request.rigging, request.mass_ratio,
                              "a double pendulum: the payload this far (m) below the hook, which hangs on --length");
  auto* modes = app.add_option_function<std::string>(
                       "--modes", [this](const std::string& s) { request.modes = parse_weighted_modes(s); },
                       "a plant of several modes F:W,F:W,... (Hz, weight in the output; --zeta their damping)")
                    ->check(CLI::Validator(
                        [](std::string& text) -> std::string {
                          if (parse_weighted_modes(text)) return {};
                          return fmt::format(
                              "expected modes F:W,F:W,... (frequencies > 0 Hz, finite weights != 0, "
                              "at most 100), got '{}'",
                              echo(text));
                        },
                        "F:W,..."));
  auto* from = app.add_option("--modes-from", request.modes_from,
                              "the plant's modes from a file of posicast identify --json (a forced fit's weight: "
                              "-gain; a free decay's: 1, with a warning: its log has no input)");
  rigging->excludes(modes)->excludes(from);
  modes->excludes(from);
  for (const char* name : {"--freq", "--wn", "--length"})
    if (CLI::Option* o = app.get_option_no_throw(name)) {
      modes->excludes(o);
      from->excludes(o);
    }
}

PlantModes PlantModeOptions::modes(const ModeOptions& mode) const {
  if (!request.any()) return {};
  const double zeta = mode.zeta.empty() ? 0.0 : mode.zeta.front();
  if (request.modes_from && !mode.zeta.empty())
    throw Error("--zeta is not used with --modes-from (the file's modes have their own)");
  return naming_options([&] { return plant_modes(request, mode.length, mode.gravity, zeta); });
}

Mode PlantModeOptions::plant(const ModeOptions& mode, const PlantModes& modes) {
  return modes.any() ? modes.modes.front().mode : mode.mode();
}

namespace {
// --shaper's help: every family with its line.
std::string shaper_help() {
  std::string out = "shaper family:";
  for (const ShaperFamily& f : shaper_families()) out += fmt::format(" {} ({});", f.name, f.help);
  out.back() = '.';
  return out;
}

// --order's and --vtol's help: each family's default or the smallest value it solves for.
std::string order_help() {
  std::string defaults;
  for (const ShaperFamily& f : shaper_families())
    if (f.order > 0) defaults += fmt::format("{}{} {}", defaults.empty() ? "" : ", ", f.name, f.order);
  return fmt::format("{}: the n of ZV-D^n, 1 to {} (default {})", families_taking(ShaperParameter::order, true),
                     max_design_order, defaults);
}

std::string vtol_help() {
  std::string from;
  for (const ShaperFamily& f : shaper_families())
    if (f.vtol) from += fmt::format("{}{} {}", from.empty() ? "" : ", ", f.name, f.vtol_min);
  return fmt::format("{}: tolerable vibration in (0, 1) (default {}; solved from {})",
                     families_taking(ShaperParameter::vtol, true), ShaperDesign{}.vtol, from);
}
}  // namespace

void ShaperOptions::add(CLI::App& app, bool design_modes) {
  // Two options rather than one with two names, so that an error names the one the user typed.
  auto* shaper = add_choice(app, "--shaper", type, designable_shaper_types(), shaper_type_name, shaper_help());
  add_choice(app, "--type", type, designable_shaper_types(), shaper_type_name, "the same as --shaper")
      ->excludes(shaper);
  app.add_option("--order", order, order_help())->check(CLI::Range(1u, max_design_order));
  app.add_option("--vtol", vtol, vtol_help())->transform(number(check::vibration_fraction));
  app.add_option("--negative", negative,
                 fmt::format("{}: the negative amplitude N of 1, -N, N, -N, N, in [{}, {}] (default {})",
                             families_taking(ShaperParameter::negative, true), sna_negative_min, sna_negative_max,
                             sna_negative_default))
      ->transform(number(check::sna_negative));
  add_range(
      app, "--band", band, [](double lo, double hi) { return lo > 0.0 && lo < hi; },
      "frequency ratios with 0 < LO < HI",
      fmt::format("{}: the band LO:HI of frequency ratios w/w_design where V <= vtol (HI <= {} LO)",
                  families_taking(ShaperParameter::band, true), max_band_ratio));
  if (design_modes) add_modes(app, "design-", "the shaper's design ", design_freq, design_wn, design_zeta, true);
  auto* given = add_impulses(app, impulses,
                             "a shaper given by its impulses T:A,T:A,... (times in s >= 0, amplitudes), "
                             "instead of a family");
  for (const char* other : {"--shaper", "--type", "--order", "--vtol", "--negative", "--band", "--design-freq",
                            "--design-wn", "--design-zeta"})
    if (CLI::Option* o = app.get_option_no_throw(other)) given->excludes(o);
}

ShaperSpec ShaperOptions::spec(const Mode& plant) const {
  return naming_options([&] { return shaper_spec(*this, plant); });
}

void add_dialect(CLI::App& app, CsvDialect& dialect, CLI::Option* file) {
  app.add_option_function<std::string>(
         "--delimiter",
         [&dialect](const std::string& s) { dialect.delimiter = s == "comma"       ? ','
                                                                : s == "semicolon" ? ';'
                                                                                   : '\t'; },
         "the CSV's field separator: comma, semicolon or tab (default: detected from the header)")
      ->check(CLI::IsMember({"comma", "semicolon", "tab"}))
      ->needs(file);
  app.add_option_function<std::string>(
         "--decimal", [&dialect](const std::string& s) { dialect.decimal = s == "point" ? '.' : ','; },
         "the CSV's decimal mark: point or comma (default: point in a comma-separated file, else detected)")
      ->check(CLI::IsMember({"point", "comma"}))
      ->needs(file);
}

void add_columns(CLI::App& app, CsvColumns& columns, CLI::Option* file) {
  add_dialect(app, columns.dialect, file);
  app.add_option_function<std::string>(
         "--time-column", [&columns](const std::string& s) { columns.time = s; },
         "the CSV's time column, by header name (default: the first)")
      ->needs(file);
  app.add_option_function<std::string>(
         "--column", [&columns](const std::string& s) { columns.values = {s}; },
         "the CSV's signal column, by header name (default: the one after the time)")
      ->needs(file);
}

void refuse_unused(std::span<const CLI::Option* const> options, std::string_view user, std::string_view users) {
  for (const CLI::Option* o : options) {
    if (o->count() == 0) continue;
    std::string given = o->get_name();
    if (!o->results().empty()) given += " " + echo(o->results().front());
    throw Error(fmt::format("{} is not used by {} (only by {})", given, user, users));
  }
}

void refuse_unused_gravity(const CLI::App& app) {
  const CLI::Option* g = app.get_option_no_throw("--gravity");
  if (g == nullptr || g->count() == 0) return;
  std::vector<std::string> users;
  for (const char* name : {"--length", "--length-range", "--length-column"})
    if (const CLI::Option* o = app.get_option_no_throw(name)) {
      if (o->count() > 0) return;
      users.push_back(name);
    }
  std::string instead;  // what gave the modes without g
  for (const char* name : {"--modes", "--modes-from"})
    if (const CLI::Option* o = app.get_option_no_throw(name); o != nullptr && o->count() > 0)
      instead = fmt::format(": {} gives the modes as frequencies", name);
  throw Error(fmt::format("--gravity {} is used only with {}{}", echo(g->results().front()), fmt::join(users, " or "),
                          instead));
}

CLI::Option* add_interp(CLI::App& app, Interp& interp, const std::string& help) {
  return add_choice(app, "--interp", interp, interps(), interp_name, help);
}

namespace {
// The numbers of "A" or "A:B" (nullopt where one is not a finite number).
std::vector<std::optional<double>> numbers_of(std::string_view text) {
  std::vector<std::optional<double>> parts;
  for (std::size_t start = 0;;) {
    const std::size_t colon = text.find(':', start);
    parts.push_back(parse_double(text.substr(start, colon == std::string_view::npos ? colon : colon - start)));
    if (colon == std::string_view::npos) return parts;
    start = colon + 1;
  }
}

// "D" or "DPOS:DNEG": a form's metavars.
std::string metavar_of(const DriveBlock& f) {
  std::string m;
  for (std::size_t i = 0; i < f.arity; ++i) {  // (not ":" + std::string: GCC 12's false -Wrestrict, PR 105651)
    if (i > 0) m += ':';
    m += f.parameters[i].metavar;
  }
  return m;
}

// An option of several forms (the blocks of first's keyword): checks the numbers against the
// form their count picks; an error names the parameter ("DNEG must be ...").
CLI::Validator forms_validator(const DriveBlock& first) {
  std::string name, expected;  // "D|DPOS:DNEG", "a width D or widths DPOS:DNEG"
  for (const DriveBlock& f : drive_blocks)
    if (f.keyword == first.keyword) {
      const std::string_view q = f.parameters[0].quantity;
      name += (name.empty() ? "" : "|") + metavar_of(f);
      expected += (expected.empty() ? "" : " or ") + (f.arity == 1 ? fmt::format("a {} ", q) : fmt::format("{}s ", q)) +
                  metavar_of(f);
    }
  const std::string_view keyword = first.keyword;
  return CLI::Validator(
      [keyword, expected](std::string& text) -> std::string {
        const auto parts = numbers_of(text);
        const DriveBlock* f = drive_form(keyword, parts.size());
        if (f == nullptr || std::find(parts.begin(), parts.end(), std::nullopt) != parts.end())
          return fmt::format("expected {} (finite numbers), got '{}'", expected, echo(text));
        for (std::size_t i = 0; i < f->arity; ++i)
          if (std::string e = check::parameter(f->parameters[i], *parts[i]); !e.empty())
            return (f->arity == 1 ? "" : std::string(f->parameters[i].metavar) + " ") + e;
        return {};
      },
      name);
}

// The option of first's keyword (first_form(first)), stored in the Drive's fields: a number, or
// for several forms, the numbers of one of them.
void add_drive_option(CLI::App& app, const DriveBlock& first, Drive& drive) {
  const BlockParameter& only = first.parameters[0];
  if (drive_form(first.keyword, 2) == nullptr && first.arity == 1) {
    app.add_option(std::string(first.option), drive.*only.member, std::string(first.help))
        ->transform(checked_number([&only](double x) { return check::parameter(only, x); }));
    return;
  }
  std::string help;
  for (const DriveBlock& f : drive_blocks)
    if (f.keyword == first.keyword) help += (help.empty() ? "" : ", ") + std::string(f.help);
  const auto set = [&first, &drive](const std::string& text) {
    const auto parts = numbers_of(text);
    for (const DriveBlock& f : drive_blocks)  // a later value replaces every form's
      if (f.keyword == first.keyword)
        for (std::size_t i = 0; i < f.arity; ++i) (drive.*f.parameters[i].member).reset();
    const DriveBlock* f = drive_form(first.keyword, parts.size());  // not null: checked
    for (std::size_t i = 0; i < f->arity; ++i) drive.*f->parameters[i].member = *parts[i];
  };
  app.add_option_function<std::string>(std::string(first.option), set, help)->check(forms_validator(first));
}
}  // namespace

void DriveOptions::add(CLI::App& app) {
  for (const DriveBlock& b : drive_blocks)
    if (first_form(b)) add_drive_option(app, b, drive);
  auto* K = app.add_option("--K", drive.K, "rate limit as K = T/t_r of eq. (19): rate = H K / T")
                ->transform(number(check::positive));
  app.get_option(std::string(drive_block(BlockKind::rate_limit).option))->excludes(K);
  add_choice(app, "--plant", drive.plant, plant_kinds(), plant_name,
             "plant G: crane (eq. 15, trolley -> payload velocity) or oscillator");
}

bool rising(double lo, double hi) { return lo > 0.0 && lo < hi; }

namespace {
bool widths(double lo, double hi) { return valid::width(lo) && valid::width(hi) && lo <= hi; }
bool dampings(double lo, double hi) { return lo >= 0.0 && lo <= hi && hi <= 0.9; }
}  // namespace

RangeOptions add_range_options(CLI::App& app, RangeBox& b) {
  RangeOptions o{};
  o.freqs = add_range(app, "--freq-range", b.freqs, rising, "frequencies in Hz with 0 < LO < HI",
                      "the natural frequencies LO:HI (Hz) to cover");
  o.lengths = add_range(app, "--length-range", b.lengths, rising, "cable lengths in m with 0 < L1 < L2",
                        "a pendulum's cable lengths L1:L2 (m): f = sqrt(g/L)/2 pi");
  o.freqs->excludes(o.lengths);
  if (app.get_option_no_throw("--gravity") == nullptr)
    app.add_option("--gravity", b.gravity, "g for --length-range (m/s^2)")
        ->transform(number(check::positive))
        ->capture_default_str()
        ->needs(o.lengths);
  o.zetas = add_range(app, "--zeta-range", b.zetas, dampings, "damping ratios with 0 <= LO <= HI <= 0.9",
                      "the plant's damping ratios LO:HI");
  o.deadzones = add_range(app, "--deadzone-range", b.deadzones, widths, "dead-zone widths with 0 <= LO <= HI <= 1e150",
                          "the dead-zone widths d LO:HI to expect (the positive side's, with a negative range)");
  o.deadzones_negative =
      add_range(app, "--deadzone-negative-range", b.deadzones_negative, widths,
                "dead-zone widths with 0 <= LO <= HI <= 1e150", "an asymmetric dead-zone's negative side LO:HI");
  app.add_option("--max-evaluations", b.max_evaluations,
                 fmt::format("refuse a box whose search would evaluate more knot terms of R (about 10 ns each; "
                             "default {})",
                             RangeBox{}.evaluation_limit()))
      ->transform(count(1));
  app.add_option("--threads", b.threads,
                 fmt::format("threads for the box's independent cases: the design's families, the sweep's rows, the "
                             "dead-zone widths (default: every hardware thread, {} here; the same result for any)",
                             thread_count(0)))
      ->transform(count(1, max_threads));
  return o;
}

void add_fixed_block_options(CLI::App& app, FixedBlocks b, const std::string& K_at) {
  auto* rate = app.add_option("--rate-limit", b.rate_limit, "the drive's rate (acceleration) limit, command units/s")
                   ->transform(number(check::positive));
  app.add_option("--K", b.K, "rate limit as K = T/t_r of eq. (19) at " + K_at)
      ->transform(number(check::positive))
      ->excludes(rate);
  app.add_option("--saturation", b.saturation, "the drive's speed limit (> 0)")->transform(number(check::positive));
  app.add_option("--backlash", b.backlash, "the play's half-width b")->transform(number(check::width));
}

void StreamOptions::add(CLI::App& app) {
  auto* in =
      app.add_option("--in", io.in, "input CSV (header, then rows t,u; or pick columns of a wider log)")->required();
  add_columns(app, io.columns, in);
  app.add_option("--out", io.out, "output CSV, written only when the whole run succeeds")->required();
  auto* dt =
      app.add_option("--dt", io.dt, "sample step (s); resamples the input. Default: the input's own, uniform step")
          ->transform(number(check::positive));
  add_interp(app, io.interp, "how input rows join when resampled with --dt: hold or linear")->needs(dt);
  app.add_option("--max-rows", io.max_rows, "refuse a run that would write more rows")
      ->transform(count(1))
      ->capture_default_str();
  add_choice(app, "--placement", io.placement, placements(), placement_name,
             "impulses off the sample grid: split (between neighbours), nearest, or ramp (split with the drive's "
             "rate limit realized too: second order through a rate limiter, docs/theory.md)");
  auto* f = app.add_option("--freq-column", freq_column,
                           "the input's column with the mode's frequency (Hz) per sample: the shaper follows it");
  auto* l = app.add_option("--length-column", length_column,
                           "the input's column with the pendulum's length (m) per sample: wn = sqrt(g/L)");
  f->excludes(l);
  for (const char* name : {"--freq", "--wn", "--length", "--impulses", "--design-freq", "--design-wn"})
    if (CLI::Option* o = app.get_option_no_throw(name)) {
      f->excludes(o);
      l->excludes(o);
    }
  amplitudes_option =
      add_choice(app, "--tracking-amplitudes", amplitudes, tracking_amplitudes_values(), tracking_amplitudes_name,
                 "the tracking shaper's amplitudes: velocity (corrected for a mode forced by a "
                 "velocity command: a crane), position (by a position command), design (uncorrected)");
}

StreamIo StreamOptions::stream(const ModeOptions& mode) const {
  naming_options([&] { refuse_output_over_input(io.in, io.out, "out"); });
  StreamIo out = io;
  if (freq_column) out.schedule = ScheduleColumn{"--freq-column", *freq_column, {ScheduleKind::freq_hz}, amplitudes};
  if (length_column)
    out.schedule =
        ScheduleColumn{"--length-column", *length_column, {ScheduleKind::length_m, mode.gravity}, amplitudes};
  if (!out.schedule && amplitudes_option->count() > 0)
    throw Error("--tracking-amplitudes needs --freq-column or --length-column");
  return out;
}

void StreamOptions::refuse_several_modes(const PlantModeOptions& modal) const {
  const PlantModesRequest& r = modal.request;
  if ((!freq_column && !length_column) || !r.any()) return;
  throw Error(
      fmt::format("{}: a plant of several modes, not with {} (its tracking shaper follows one mode): give one "
                  "of them",
                  r.rigging ? "--rigging"
                  : r.modes ? "--modes"
                            : "--modes-from",
                  freq_column ? "--freq-column" : "--length-column"));
}

Mode StreamOptions::plant(const ModeOptions& mode) const {
  if (!freq_column && !length_column) return mode.mode();
  const double z = mode.zeta.empty() ? 0.0 : mode.zeta.front();
  return naming_options([&] { return Mode(1.0, z); });
}

}  // namespace posicast::cli
