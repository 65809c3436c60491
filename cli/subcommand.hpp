#pragma once
// One subcommand on the CLI11 app: its options fill an Opts, which `run` makes into a Report,
// printed as text or (with --json) as one JSON object, or kept (Execution::capture). In a dry run
// nothing runs: options are only parsed and checked (the option fuzzer). Used by the cli/app*.cpp files, one per group.
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "app.hpp"
#include "commands/report.hpp"

namespace posicast::cli {

template <class Opts, class Add, class Run>
void subcommand(CLI::App& app, Execution mode_, const char* name, const char* help, Add add, Run run) {
  if (!mode_.only.empty() && mode_.only != name) return;
  auto o = std::make_shared<Opts>();
  auto json = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(name, help);
  add(*sub, *o);
  sub->add_flag("--json", *json, "print one JSON object");
  sub->callback([o, json, run, mode_] {
    if (mode_.kind == Execution::Kind::dry) return;
    Report report = run(*o);
    if (mode_.kind == Execution::Kind::capture) {
      *mode_.into = std::move(report);
      return;
    }
    (report.to_stderr ? std::cerr : std::cout) << render(report, *json);
  });
}

}  // namespace posicast::cli
