// `endure plot DIR|RECORDING`: figures of a sweep or reproduce folder, or the battery of a
// recording, drawn with matplotlib by the Python package (endure.plot), PNG and SVG.
#pragma once

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `plot` subcommand; sets exit_code when it runs.
void add_plot_command(CLI::App& app, int& exit_code);

}  // namespace endure::cli
