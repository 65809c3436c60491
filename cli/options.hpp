#pragma once
// Option groups shared by the subcommands, and the one place where option values are checked.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "posicast/posicast.hpp"

namespace posicast::cli {

// A CLI11 check that the text is a finite number satisfying `check` (a posicast::check function).
CLI::Validator number(std::string (*check)(double));

struct ModeOptions {
  double freq = 0.0;
  double wn = 0.0;
  double zeta = 0.0;
  CLI::Option* freq_opt = nullptr;
  CLI::Option* wn_opt = nullptr;
  void add(CLI::App& app);
  Mode mode() const;  // throws Error unless exactly one of --freq, --wn was given
};

struct ShaperOptions {
  std::string type = "zv";
  void add(CLI::App& app, const std::string& flag, const std::string& fallback);
};

// --deadzone, --inverse, --rate-limit | --K, --plant.
struct DriveOptions {
  double deadzone = 0.0;
  double inverse = 0.0;
  double rate = 0.0;
  double K = 0.0;
  std::string plant = "crane";
  CLI::Option* inverse_opt = nullptr;
  CLI::Option* rate_opt = nullptr;
  CLI::Option* K_opt = nullptr;
  void add(CLI::App& app);
  // Fills the drive of `move`; H is the command's final value, needed to turn --K into a rate.
  void apply(Move& move, double H) const;
};

Interp parse_interp(const std::string& name);
GridPlacement parse_placement(const std::string& name);

nlohmann::json to_json(const Shaper& shaper);
nlohmann::json to_json(const Mode& mode);
// Prints the object on stdout; throws Error if it holds a non-finite number.
void print_json(const nlohmann::json& j);

}  // namespace posicast::cli
