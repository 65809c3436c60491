// The identify subcommands: identify (modes of a logged free decay) and identify-drive (dead-zone
// and rate limit of a logged drive), cli/commands/identify.hpp; only with posicast::identify.
#include <fmt/format.h>

#include "commands/identify.hpp"
#include "options.hpp"
#include "subcommand.hpp"

namespace posicast::cli {

namespace {
// --max-rows N: the rows of a log read whole.
void add_max_rows(CLI::App& app, std::size_t& target) {
  app.add_option("--max-rows", target, "refuse a log of more rows (read whole: about 250 bytes a row)")
      ->transform(count(1))
      ->capture_default_str();
}

// --NAME-column COLUMN: a column of the log by its header name, needing `file`.
// --from/--to: seconds as in the log's time column, or "+S", seconds after its first row.
CLI::Option* add_log_time(CLI::App& app, const std::string& flag, std::optional<LogTime>& target,
                          const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag,
          [&target](const std::string& text) {
            const bool plus = text.starts_with('+');
            target = LogTime{*parse_double(std::string_view(text).substr(plus ? 1 : 0)), plus};
          },
          help + "; +S: S s after the log's first row")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const bool plus = text.starts_with('+');  // then S, unsigned
            const std::string_view v = std::string_view(text).substr(plus ? 1 : 0);
            if (parse_double(v) && !(plus && (v.starts_with('-') || v.starts_with('+')))) return {};
            return fmt::format("expected a finite number, or +S (seconds after the log's start), got '{}'", echo(text));
          },
          "NUMBER|+S"));
}

CLI::Option* add_named_column(CLI::App& app, const std::string& flag, std::optional<std::string>& target,
                              CLI::Option* file, const std::string& help) {
  return app.add_option(flag, target, help)->needs(file);
}
}  // namespace

void add_identify_commands(CLI::App& app, Execution mode_) {
  subcommand<IdentifyRequest>(
      app, mode_, "identify",
      "natural frequency and damping (with uncertainties) of a logged free decay, e.g. a crane's sway, or of the "
      "response to a logged input (--input-column)",
      [](CLI::App& sub, IdentifyRequest& r) {
        auto* in = sub.add_option("--in", r.in, "CSV log (header, then rows: time, signal, ...)")->required();
        add_columns(sub, r.columns, in);
        auto* command = add_named_column(sub, "--command-column", r.command_column, in,
                                         "the command's column: the window starts --settle s after its last change");
        // --from sets the window's start that --command-column and --settle would find: not both.
        add_log_time(sub, "--from", r.from, "start of the window, s (default: the log's, or after the command)")
            ->excludes(command);
        add_log_time(sub, "--to", r.to, "end of the window, s (default: the log's)");
        sub.add_option("--settle", r.settle, "s after the command's last change before the free decay")
            ->transform(number(check::non_negative))
            ->capture_default_str()
            ->needs(command);
        auto* input = add_named_column(sub, "--input-column", r.input_column, in,
                                       "the logged input's column: fit the response to it (forced), not a free decay")
                          ->excludes(command);
        add_choice(sub, "--input", r.input, input_kinds(), input_kind_name,
                   "what --input-column holds: the base's acceleration, velocity (a crane's trolley) or position")
            ->needs(input);
        sub.add_option("--modes", r.modes, "modes to fit: 1 to 3 (2: hook and payload of a double pendulum)")
            ->check(CLI::Range(std::size_t{1}, max_modes))
            ->capture_default_str();
        sub.add_option("--scale", r.scale, "multiply the signal by K before the fit (e.g. 0.0174533: degrees to rad)")
            ->transform(number(check::positive))
            ->capture_default_str();
        sub.add_option("--unit", r.unit, "the (scaled) signal's unit, stated in the text and JSON (e.g. rad)");
        add_max_rows(sub, r.max_rows);
      },
      [](const IdentifyRequest& r) { return identify_report(r); });

  subcommand<IdentifyDriveRequest>(
      app, mode_, "identify-drive",
      "dead-zone widths and rate limit (with uncertainties) of a drive from its commanded and measured velocity",
      [](CLI::App& sub, IdentifyDriveRequest& r) {
        auto* in = sub.add_option("--in", r.in, "CSV log (header, then rows: time, command, velocity)")->required();
        add_named_column(sub, "--time-column", r.time_column, in, "the time column (default: the first)");
        add_dialect(sub, r.dialect, in);
        add_named_column(sub, "--command-column", r.command_column, in, "the command column (default: the second)");
        add_named_column(sub, "--velocity-column", r.velocity_column, in,
                         "the measured velocity column (default: the third)");
        add_max_rows(sub, r.max_rows);
      },
      [](const IdentifyDriveRequest& r) { return identify_drive_report(r); });
}

}  // namespace posicast::cli
