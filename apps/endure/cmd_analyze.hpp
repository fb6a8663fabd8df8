// `endure analyze`: the energy budget of a scenario (energy/budget.hpp), as a report or JSON.
#pragma once

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `analyze` subcommand; sets exit_code when it runs.
void add_analyze_command(CLI::App& app, int& exit_code);

}  // namespace endure::cli
