// `endure view FILE -o replay.html`: a recording as a self-contained HTML replay page.
#pragma once

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `view` subcommand; sets exit_code when it runs.
void add_view_command(CLI::App& app, int& exit_code);

}  // namespace endure::cli
