// posicast: command-line front end over the library. Bad input exits 2 with one line on stderr.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "posicast/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"posicast: input shaping and residual-vibration analysis through nonlinear drives",
               "posicast"};
  app.require_subcommand(1);
  posicast::cli::add_shaper_command(app);
  posicast::cli::add_predict_command(app);
  posicast::cli::add_shape_command(app);
  posicast::cli::add_simulate_command(app);
  posicast::cli::add_sweep_command(app);
  posicast::cli::add_crane_command(app);
  const auto& subs = app.get_subcommands([](const CLI::App*) { return true; });
  const auto known = [&](const char* name) {
    for (const auto* s : subs)
      if (s->get_name() == name) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
    std::cerr << "posicast: error: unknown subcommand '" << argv[1]
              << "' (expected one of: shaper, predict, shape, simulate, sweep, crane)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "posicast: error: " << e.what() << '\n';
    return 2;
  } catch (const posicast::Error& e) {
    std::cerr << "posicast: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "posicast: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
