#include "cmd_run.hpp"

#include <iostream>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "endure/io/recording.hpp"
#include "endure/io/run_output.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"

namespace endure::cli {

namespace {

struct RunOptions {
  ScenarioOptions scenario;
  std::string policy;
  std::int64_t seed = -1;
  std::int64_t iterations = -1;
  bool json = false;
  std::string out_dir;
  std::string record;             ///< recording file (io/recording.hpp); empty: none
  std::int64_t record_every = 1;  ///< a recorded frame every k-th iteration
};

// The paper's seven indices first, then everything else, as a two-column table.
void print_table(const RunSummary& s, std::ostream& out) {
  out << fmt::format("endure run: policy {}, scenario {} ({}), seed {}\n", s.policy, s.scenario,
                     s.scenario_hash, s.seed);
  out << fmt::format("{:<32} {:>14}\n", "metric", "value");
  out << std::string(47, '-') << "\n";
  for (const auto& [key, value] : s.metrics)
    out << fmt::format("{:<32} {:>14}\n", key, format_number(value));
  if (!s.death_times_s.empty()) {
    out << "deaths at (s):";
    for (double t : s.death_times_s) out << " " << format_number(t);
    out << "\n";
  }
}

int run(const RunOptions& o) {
  ScenarioOptions so = o.scenario;
  if (!o.policy.empty()) so.set.push_back("policy.name=\"" + o.policy + "\"");
  if (o.seed >= 0) so.set.push_back("seed=" + std::to_string(o.seed));
  if (o.iterations >= 0) so.set.push_back("iterations=" + std::to_string(o.iterations));
  const Scenario scenario = load_scenario(so);
  RunRequest request;
  request.seed = scenario.def().seed;
  std::unique_ptr<RecordingWriter> recorder;
  StepObserver observer;
  if (!o.record.empty()) {
    recorder = std::make_unique<RecordingWriter>(
        make_recording_meta(scenario, scenario.def().policy.name, request.seed, o.record_every));
    observer = [&recorder](const Simulation& sim) { recorder->observe(sim); };
  }
  const RunSummary summary = run_simulation(scenario, request, observer);
  const double sustainable = summary.at("sustainable_robots");
  if (sustainable < static_cast<double>(scenario.robot_count()))
    std::cerr << fmt::format(
        "endure: warning: this scenario can keep at most {} of its {} robots alive while they "
        "work (endure analyze)\n",
        sustainable, scenario.robot_count());
  if (recorder) recorder->write(o.record);
  if (!o.out_dir.empty()) write_run_outputs(o.out_dir, summary, to_toml(scenario.def()));
  if (o.json)
    std::cout << summary_to_json(summary);
  else
    print_table(summary, std::cout);
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run one simulation and print its metrics");
  add_scenario_options(*cmd, options->scenario);
  cmd->add_option("--policy", options->policy,
                  "Policy: energy-aware (default), greedy, cbaa, centralized");
  cmd->add_option("--seed", options->seed, "Random seed (default: the scenario's seed)")
      ->check(whole_number_at_most(std::numeric_limits<std::int64_t>::max()));
  cmd->add_option("--iterations", options->iterations,
                  "Iterations of 0.033 s (default: the scenario's iterations)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", options->json, "Print one JSON object instead of a table");
  cmd->add_option("--out", options->out_dir, "Write summary.json, robots.csv, scenario.toml here");
  cmd->add_option("--record", options->record, "Write a recording of the run (endure view/render)");
  cmd->add_option("--record-every", options->record_every, "Record every k-th iteration")
      ->check(CLI::PositiveNumber);
  cmd->callback([options, &exit_code] { exit_code = guarded([&] { return run(*options); }); });
}

}  // namespace endure::cli
