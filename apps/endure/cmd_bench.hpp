// `endure bench`: simulator speed on the scaled paper scene at several robot counts,
// one child process per count so each peak-memory figure is that scene's alone.
#pragma once

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `bench` subcommand; sets exit_code when it runs.
void add_bench_command(CLI::App& app, int& exit_code);

}  // namespace endure::cli
