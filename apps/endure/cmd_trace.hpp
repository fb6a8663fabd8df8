// `endure trace INPUT.json`: replays a Robotarium script (controller, optional barrier, step) and
// prints every pose as CSV, for comparison with the Python simulator
// (docs/robotarium-conformance.md).
#pragma once

#include <CLI/CLI.hpp>

namespace endure {

/// Registers the `trace` subcommand; sets exit_code (0, or 2 for bad input) when it runs.
void add_trace_command(CLI::App& app, int& exit_code);

}  // namespace endure
