#pragma once
// The CLI's option groups: each binds CLI11 options to plain values and turns them into the
// request a subcommand's function takes (cli/commands/). Every option value is checked here,
// where it is parsed, so that an error names the option.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands/design.hpp"
#include "commands/modal.hpp"
#include "commands/predict.hpp"
#include "commands/stream.hpp"

namespace posicast::cli {

// An option's text as it may be echoed in a message: at most 40 bytes, non-printable ones as '?'.
std::string echo(std::string_view text);

// A CLI11 check that the text is a finite number satisfying `check` (a posicast::check function).
CLI::Validator number(std::string (*check)(double));
// A CLI11 check that the text is a whole number in [lo, hi] (no sign, no blank).
CLI::Validator count(std::uint64_t lo, std::uint64_t hi = UINT64_MAX);
// An option "LO:HI": two finite numbers that ok(lo, hi) accepts (else CLI11 reports "expected
// LO:HI, <expected>, got '...'"), stored in `target`.
CLI::Option* add_range(CLI::App& app, const std::string& flag, std::optional<std::pair<double, double>>& target,
                       bool (*ok)(double, double), const std::string& expected, const std::string& help);
bool rising(double lo, double hi);  // 0 < lo < hi: a range of frequencies or lengths

// --impulses T:A,T:A,...: a shaper given by its impulses (times >= 0 s, finite amplitudes).
CLI::Option* add_impulses(CLI::App& app, std::optional<std::vector<Impulse>>& target, const std::string& help);

// --freq | --wn, --zeta. With `repeatable`, --freq (or --wn) may be given once per mode, and --zeta
// once for all of them or once per mode.
// Not repeatable, also --length L (a pendulum: wn = sqrt(g/L)) and --gravity G (also the one of
// add_range_options' --length-range).
struct ModeOptions {
  std::vector<double> freq, wn, zeta;
  std::optional<double> length;
  double gravity = 9.80665;
  void add(CLI::App& app, bool repeatable = false);
  Mode mode() const;                // throws Error unless one of --freq, --wn, --length was given
  std::vector<Mode> modes() const;  // the same, one Mode per --freq or --wn
};

// --rigging (its help given) and --mass-ratio, each needing the other; returns --rigging.
CLI::Option* add_rigging(CLI::App& app, std::optional<double>& rigging, std::optional<double>& mass_ratio,
                         const std::string& help);

// A plant of several modes (commands/modal.hpp): --rigging L2 with --mass-ratio m2/m1 (a double
// pendulum below --length), --modes F:W,... (Hz and weight; --zeta their damping) or --modes-from
// FILE (identify --json's). They exclude one another; --modes and --modes-from exclude --freq, --wn
// and --length, which they replace. The shaper is designed for the lowest mode unless --design-* say.
struct PlantModeOptions {
  PlantModesRequest request;
  void add(CLI::App& app);
  // The modes (none without these options) from `mode`'s --length, --gravity and --zeta.
  PlantModes modes(const ModeOptions& mode) const;
  // The plant's mode: the lowest of the modes, or `mode`'s.
  static Mode plant(const ModeOptions& mode, const PlantModes& modes);
};

// --shaper (alias --type) and the family's parameters, or --impulses T:A,... (a custom shaper): --order, --vtol,
// --band LO:HI, each for the families whose descriptor takes it (rt/shaper_families.hpp); with `design_modes`,
// --design-freq | --design-wn and --design-zeta: the shaper is designed for those modes instead of the plant's
// (frequency error).
struct ShaperOptions : ShaperChoice {
  void add(CLI::App& app, bool design_modes = true);
  // posicast::shaper_spec, its refusal naming the option. Designs nothing: the subcommand designs
  // once (shaper_for).
  ShaperSpec spec(const Mode& plant) const;
};

// --deadzone D | DPOS:DNEG, --inverse, --saturation, --rate-limit | --K, --backlash, --plant.
struct DriveOptions {
  DriveAndPlant drive;
  void add(CLI::App& app);
};

// The box's ranges: --freq-range | --length-range, --zeta-range, --deadzone-range,
// --deadzone-negative-range (design; predict, move and advise around their nominal move), and
// --gravity for --length-range unless the app has one already (ModeOptions').
struct RangeOptions {
  CLI::Option *freqs, *lengths, *zetas, *deadzones, *deadzones_negative;
};
RangeOptions add_range_options(CLI::App& app, RangeBox& box);

// --rate-limit | --K (eq. 19 at the period `K_at` names), --saturation, --backlash: the drive's
// fixed blocks of design and advise over a box.
struct FixedBlocks {
  std::optional<double>&rate_limit, &K, &saturation, &backlash;
};
void add_fixed_block_options(CLI::App& app, FixedBlocks blocks, const std::string& K_at);

// --in, --out, --dt, --interp, --placement of shape and simulate.
// --in, --out, the columns and dialect, --dt, --interp, --max-rows, --placement; and
// --freq-column | --length-column with --tracking-amplitudes: a mode that follows a column (they
// exclude the mode and design options already added: --freq, --wn, --length, --impulses, --design-*).
struct StreamOptions {
  StreamIo io;
  std::optional<std::string> freq_column, length_column;
  TrackingAmplitudes amplitudes = TrackingShaperStream::kDefaultAmplitudes;
  CLI::Option* amplitudes_option = nullptr;
  void add(CLI::App& app);
  // io with its schedule column, if one was given (g of --length-column: `mode`'s --gravity).
  StreamIo stream(const ModeOptions& mode) const;
  // The plant: `mode`'s, or with a schedule column a unit mode carrying --zeta.
  Mode plant(const ModeOptions& mode) const;
  // A schedule column's tracking shaper follows one mode: Error naming the option of a plant of
  // several (--rigging, --modes, --modes-from) first, before their own checks (--rigging's length).
  void refuse_several_modes(const PlantModeOptions& modal) const;
};

// An option whose text is the name of one of `values`, stored as that value (CLI11 checks the
// name, so its error lists them). name() is the enum's one name table.
template <class E>
CLI::Option* add_choice(CLI::App& app, const std::string& flags, E& target, std::span<const E> values,
                        std::string_view (*name)(E) noexcept, const std::string& help) {
  std::vector<std::string> names;
  for (E v : values) names.emplace_back(name(v));
  const auto set = [&target, values, name](const std::string& s) {
    for (E v : values)
      if (name(v) == s) target = v;
  };
  return app.add_option_function<std::string>(flags, set, help)
      ->check(CLI::IsMember(std::move(names)))
      ->default_str(std::string(name(target)));
}

// --delimiter comma|semicolon|tab and --decimal point|comma: the CSV's dialect, forced (default:
// detected, io/csv.hpp), each needing `file` (the option naming the CSV).
void add_dialect(CLI::App& app, CsvDialect& dialect, CLI::Option* file);

// --time-column NAME and --column NAME: the columns of a wider log to read (default: the first
// two), and the dialect options (add_dialect), each needing `file` (the option naming the CSV).
void add_columns(CLI::App& app, CsvColumns& columns, CLI::Option* file);

// Throws Error for the first of `options` given on the command line, naming it and its value as
// typed: "--d-over-H 0.2 is not used by --experiment hoist (only by trace, log)" (`user` is who does
// not use it, `users` who does). A mode of a subcommand refuses the options it would ignore.
void refuse_unused(std::span<const CLI::Option* const> options, std::string_view user, std::string_view users);

// Throws Error when --gravity is given but none of the options it acts through (--length,
// --length-range, --length-column): with --freq or --modes g plays no part, and is refused, not ignored.
void refuse_unused_gravity(const CLI::App& app);

// --interp choices, for predict's --command and the stream commands.
CLI::Option* add_interp(CLI::App& app, Interp& interp, const std::string& help);

}  // namespace posicast::cli
