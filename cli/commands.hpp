#pragma once
#include <CLI/CLI.hpp>

namespace posicast::cli {
void add_shaper_command(CLI::App& app);
void add_predict_command(CLI::App& app);
void add_shape_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_crane_command(CLI::App& app);
}  // namespace posicast::cli
