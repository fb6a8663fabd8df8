#include "cmd_trace.hpp"

#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "cli_common.hpp"
#include "endure/io/trace_input.hpp"
#include "endure/sim/trace.hpp"

namespace endure {

namespace {

int trace(const std::string& input_path) {
  const TraceInput input = load_trace_input(input_path);
  // Buffer everything: a run that fails half way prints nothing to stdout.
  std::ostringstream csv;
  run_trace(input, csv);
  std::cout << csv.str() << std::flush;
  return 0;
}

}  // namespace

void add_trace_command(CLI::App& app, int& exit_code) {
  auto input_path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "trace", "Replay a Robotarium script step by step; print poses as CSV (conformance mode)");
  cmd->add_option("INPUT", *input_path,
                  "JSON: profile, iterations, controller, barrier, initial_poses, goals")
      ->required();
  cmd->callback(
      [input_path, &exit_code] { exit_code = cli::guarded([&] { return trace(*input_path); }); });
}

}  // namespace endure
