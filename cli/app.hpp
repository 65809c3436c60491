#pragma once
// The subcommands of the posicast tool on a CLI11 app: each binds its options to a request
// (options.hpp) and, when parsed, runs its function of cli/commands/ and prints the report.
#include <CLI/CLI.hpp>

namespace posicast::cli {

enum class Execution {
  run,  // the tool: parse, run, print
  dry,  // parse and check the options only (the option fuzzer)
};
void add_commands(CLI::App& app, Execution execution);  // all of the groups below
// The groups, one file each: app.cpp (shaper, predict, shape, simulate, sweep, sensitivity, advise,
// design), app_move.cpp (move), app_crane.cpp (crane; only with posicast::sim),
// app_identify.cpp (identify, identify-drive; only with posicast::identify).
void add_shaping_commands(CLI::App& app, Execution execution);
void add_move_commands(CLI::App& app, Execution execution);
void add_crane_commands(CLI::App& app, Execution execution);
void add_identify_commands(CLI::App& app, Execution execution);

}  // namespace posicast::cli
