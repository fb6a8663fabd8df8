#include "cmd_run.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "endure/experiments/runner.hpp"
#include "endure/experiments/stats.hpp"
#include "endure/io/recording.hpp"
#include "endure/io/run_output.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/io/timeseries.hpp"
#include "endure/metrics/metric_info.hpp"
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
  std::string timeseries;         ///< per-robot time series CSV (io/timeseries.hpp); empty: none
  std::int64_t timeseries_every = 1;
};

// A metric's value for the table: whole numbers as they are, others at the metric's precision.
std::string table_value(const std::string& key, double value) {
  if (is_not_applicable(value)) return "n/a";
  if (value == std::floor(value) && std::abs(value) < 9.0e15) return format_number(value);
  return format_fixed(value, metric_decimals(key));
}

// The headline (what a user wants to know first), then every metric as a two-column table.
void print_table(const RunSummary& s, double dt_s, std::ostream& out) {
  const double minutes = s.at("iterations") * dt_s / 60.0;
  out << fmt::format("endure run: policy {}, scenario {} ({}), seed {}, {} iterations ({} s)\n\n",
                     s.policy, s.scenario, s.scenario_hash, s.seed, s.at("iterations"),
                     format_fixed(s.at("iterations") * dt_s, 1));
  const double first_death = s.at("first_death_s");
  out << fmt::format("  {:<16} {} of {}\n", "alive", s.at("alive_robots_end"), s.at("robots"));
  out << fmt::format("  {:<16} {}{}\n", "deaths", s.at("deaths"),
                     is_not_applicable(first_death)
                         ? ""
                         : fmt::format(" (first at {} s)", format_fixed(first_death, 1)));
  out << fmt::format("  {:<16} {}\n", "treasures", s.at("treasures_delivered"));
  out << fmt::format("  {:<16} {}\n", "value",
                     table_value("treasure_value_delivered", s.at("treasure_value_delivered")));
  out << fmt::format(
      "  {:<16} {}\n", "value per minute",
      minutes > 0 ? format_fixed(s.at("treasure_value_delivered") / minutes, 1) : "n/a");
  const double fraction = s.at("value_fraction_of_bound");
  out << fmt::format(
      "  {:<16} {}\n\n", "of the bound",
      is_not_applicable(fraction)
          ? "n/a"
          : fmt::format("{}% of {} (endure analyze)", format_fixed(100 * fraction, 1),
                        table_value("value_bound", s.at("value_bound"))));
  out << fmt::format("{:<32} {:>14}\n", "metric", "value");
  out << std::string(47, '-') << "\n";
  for (const auto& [key, value] : s.metrics)
    out << fmt::format("{:<32} {:>14}\n", key, table_value(key, value));
  if (!s.death_times_s.empty()) {
    out << "deaths at (s):";
    for (double t : s.death_times_s) out << " " << format_fixed(t, 1);
    out << "\n";
  }
}

int run(const RunOptions& o) {
  ScenarioOptions so = o.scenario;
  so.flags = run_option_flags(o.policy, o.seed, o.iterations);
  std::vector<NamedPath> outputs{{"--record", o.record}, {"--timeseries", o.timeseries}};
  if (!o.out_dir.empty())
    for (const char* name : {"scenario.toml", "robots.csv", "summary.json"})
      outputs.push_back({"--out", (std::filesystem::path(o.out_dir) / name).string()});
  refuse_outputs_over_inputs({{"scenario", o.scenario.file}}, outputs);
  const Scenario scenario = load_scenario(so);
  RunRequest request;
  request.seed = scenario.def().seed;
  std::unique_ptr<RecordingWriter> recorder;
  if (!o.record.empty())
    recorder = std::make_unique<RecordingWriter>(
        make_recording_meta(scenario, scenario.def().policy.name, request.seed, o.record_every));
  std::unique_ptr<TimeseriesWriter> timeseries;
  if (!o.timeseries.empty()) timeseries = std::make_unique<TimeseriesWriter>(o.timeseries_every);
  StepObserver observer;
  if (recorder || timeseries)
    observer = [&recorder, &timeseries](const Simulation& sim) {
      if (recorder) recorder->observe(sim);
      if (timeseries) timeseries->observe(sim);
    };
  const RunSummary summary = run_simulation(scenario, request, observer);
  const double sustainable = summary.at("sustainable_robots");
  if (sustainable < static_cast<double>(scenario.robot_count()))
    std::cerr << fmt::format(
        "endure: warning: this scenario can keep at most {} of its {} robots alive while they "
        "work (endure analyze)\n",
        sustainable, scenario.robot_count());
  if (recorder) recorder->write(o.record);
  if (timeseries) timeseries->write(o.timeseries);
  if (!o.out_dir.empty()) write_run_outputs(o.out_dir, summary, to_toml(scenario.def()));
  if (o.json)
    std::cout << summary_to_json(summary);
  else
    print_table(summary, scenario.def().dt_s, std::cout);
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run one simulation and print its metrics");
  add_scenario_options(*cmd, options->scenario);
  cmd->add_option("--policy", options->policy,
                  policy_option_help("Policy (default: the scenario's policy.name)"));
  cmd->add_option("--seed", options->seed, "Random seed (default: the scenario's seed)")
      ->check(whole_number_at_most(std::numeric_limits<std::int64_t>::max()));
  cmd->add_option("--iterations", options->iterations,
                  "Iterations of 0.033 s (default: the scenario's iterations)")
      ->check(whole_number_in(0, 1'000'000'000));
  cmd->add_flag("--json", options->json, "Print one JSON object instead of a table");
  cmd->add_option("--out", options->out_dir, "Write summary.json, robots.csv, scenario.toml here");
  cmd->add_option("--record", options->record, "Write a recording of the run (endure view/render)");
  cmd->add_option("--record-every", options->record_every, "Record every k-th iteration")
      ->check(whole_number_in(1, std::numeric_limits<std::int64_t>::max()));
  cmd->add_option("--timeseries", options->timeseries,
                  "Write every robot's pose, energy, state and task to this CSV");
  cmd->add_option("--timeseries-every", options->timeseries_every,
                  "A time series row block every k-th iteration (default 1)")
      ->check(whole_number_in(1, std::numeric_limits<std::int64_t>::max()));
  cmd->callback([options, &exit_code] { exit_code = guarded([&] { return run(*options); }); });
}

}  // namespace endure::cli
