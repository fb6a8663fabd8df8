// endure: energy-aware task allocation for persistent multi-robot missions.
// Subcommands live in cmd_<name>.cpp; this file only wires them and maps errors to exit codes.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "cmd_analyze.hpp"
#include "cmd_bench.hpp"
#include "cmd_plot.hpp"
#include "cmd_policies.hpp"
#include "cmd_render.hpp"
#include "cmd_reproduce.hpp"
#include "cmd_run.hpp"
#include "cmd_sweep.hpp"
#include "cmd_trace.hpp"
#include "cmd_view.hpp"
#include "endure/io/temp_cleanup.hpp"
#include "endure/metrics/run_metrics.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "endure: energy-aware multi-robot task allocation on a Robotarium-faithful simulator"};
  app.set_version_flag("--version", endure::endure_version());
  app.require_subcommand(1);
  // An interrupted write removes its temporary files instead of leaving them behind.
  endure::install_temp_cleanup_handlers();
  int exit_code = 0;
  endure::cli::add_run_command(app, exit_code);
  endure::cli::add_analyze_command(app, exit_code);
  endure::add_trace_command(app, exit_code);
  endure::cli::add_view_command(app, exit_code);
  endure::cli::add_render_command(app, exit_code);
  endure::cli::add_reproduce_command(app, exit_code);
  endure::cli::add_sweep_commands(app, exit_code);
  endure::cli::add_bench_command(app, exit_code);
  endure::cli::add_plot_command(app, exit_code);
  endure::cli::add_policies_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : endure::cli::kExitBadInput;
  }
  return exit_code;
}
