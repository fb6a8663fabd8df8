// `endure policies`: the policy table (name, kind, description, the scenario keys it reads).
#pragma once

#include <CLI/CLI.hpp>

namespace endure::cli {

/// Registers the `policies` subcommand; sets exit_code when it runs.
void add_policies_command(CLI::App& app, int& exit_code);

}  // namespace endure::cli
