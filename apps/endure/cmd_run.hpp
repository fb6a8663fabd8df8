// `endure run`: one simulation of a scenario; prints the metrics table or JSON.
#pragma once

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `run` subcommand; sets exit_code when it runs.
void add_run_command(CLI::App& app, int& exit_code);

}  // namespace endure::cli
