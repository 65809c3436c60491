// posicast: command-line front end over the library (cli/app.hpp has the subcommands). Bad input
// exits 2 with one line on stderr.
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "app.hpp"
#include "posicast/io/output.hpp"
#include "posicast/rt/status.hpp"

namespace {
// A message as one printable line: control bytes, bytes outside ASCII and anything past 300
// characters are not echoed as they came (an option value can be 100 KB of arbitrary bytes).
std::string one_line(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= 300) {
      out += "...";
      break;
    }
    const auto b = static_cast<unsigned char>(c);
    out += b >= 0x20 && b < 0x7f ? std::string(1, c) : "?";
  }
  return out;
}

int fail(int code, std::string_view what, std::string_view message) {
  std::cerr << "posicast: " << what << ": " << one_line(message) << '\n';
  return code;
}
}  // namespace

int main(int argc, char** argv) {
  posicast::remove_temporaries_on_signals();
  CLI::App app{"posicast: input shaping and residual-vibration analysis through nonlinear drives", "posicast"};
  app.require_subcommand(1);
  posicast::cli::add_commands(app, posicast::cli::Execution::run());
  std::string names;
  bool known = argc <= 1 || argv[1][0] == '-';
  for (const auto* s : app.get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + s->get_name();
    known = known || s->get_name() == argv[1];
  }
  if (!known)
    return fail(2, "error",
                "unknown subcommand '" + one_line(std::string_view(argv[1]).substr(0, 60)) +
                    "' (expected one of: " + names + ")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) { return app.exit(e); } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) { return fail(2, "error", e.what()); } catch (const posicast::Error& e) {
    return fail(2, "error", e.what());
  } catch (const std::exception& e) { return fail(1, "internal error", e.what()); }
  // The report on stdout: a full disk (or /dev/full) is an error, not a silent exit 0.
  if (!std::cout.flush()) return fail(2, "error", "cannot write the report to standard output");
  return 0;
}
