// `endure sweep SWEEP.toml --out DIR`: a grid or list of runs, streamed to DIR/runs.csv and
// resumable; `endure collate DIR... --out OUT`: merges shard folders (docs/experiments.md).
#pragma once

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `sweep` and `collate` subcommands; sets exit_code when one runs.
void add_sweep_commands(CLI::App& app, int& exit_code);

}  // namespace endure::cli
