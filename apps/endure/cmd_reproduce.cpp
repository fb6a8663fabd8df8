#include "cmd_reproduce.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "endure/core/errors.hpp"
#include "endure/experiments/battery_trace.hpp"
#include "endure/experiments/reproduce.hpp"
#include "endure/io/atomic_file.hpp"
#include "endure/io/folder_lock.hpp"
#include "endure/io/scenario_toml.hpp"
#include "figures.hpp"

namespace endure::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(::isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::cerr << "\n";
}

void ProgressBar::update(std::size_t done, std::size_t total) {
  if (!enabled_ || total == 0) return;
  constexpr std::size_t kWidth = 40;
  const std::size_t filled = done * kWidth / total;
  std::cerr << fmt::format("\r{} [{}{}] {}/{}", label_, std::string(filled, '#'),
                           std::string(kWidth - filled, '.'), done, total)
            << std::flush;
  drawn_ = true;
}

namespace {

struct ReproduceCliOptions {
  ScenarioOptions scenario;
  std::size_t seeds = 30;
  std::vector<std::int64_t> iterations{1000, 10000};
  unsigned jobs = 0;
  std::string out_dir;
  bool no_figures = false;
};

// The command line that regenerates these results (--jobs is left out: it cannot change them).
std::string command_line(const ReproduceCliOptions& o) {
  std::string cmd = "endure reproduce";
  if (!o.scenario.file.empty()) cmd += " " + o.scenario.file;
  for (const std::string& s : o.scenario.set) cmd += " --set '" + s + "'";
  cmd += fmt::format(" --seeds {} --iterations {}", o.seeds, fmt::join(o.iterations, ","));
  if (!o.out_dir.empty()) cmd += " --out " + o.out_dir;
  return cmd;
}

// DIR/battery_<configuration>.csv: the battery of each robot for seed 1 of each configuration at
// the longest run length (rerun, sampled every 10 steps), which the figures show.
void write_battery_traces(const ScenarioDef& base, const ReproduceCliOptions& o,
                          const std::filesystem::path& dir) {
  const std::int64_t longest = *std::max_element(o.iterations.begin(), o.iterations.end());
  for (const PaperConfiguration& c : paper_configurations())
    write_file_atomically(
        (dir / ("battery_" + c.name + ".csv")).string(),
        battery_csv_text(record_battery(base, {0, c.name, c.overrides, 1, longest})));
}

int reproduce(const ReproduceCliOptions& o) {
  // Load and validate everything before any run or any file, so bad input writes nothing.
  if (!o.out_dir.empty()) require_output_folder(o.out_dir);
  for (std::size_t k = 0; k < o.iterations.size(); ++k)
    if (std::find(o.iterations.begin(), o.iterations.begin() + static_cast<std::ptrdiff_t>(k),
                  o.iterations[k]) != o.iterations.begin() + static_cast<std::ptrdiff_t>(k))
      throw InputError("--iterations", "",
                       fmt::format("run length {} is given twice", o.iterations[k]));
  if (!o.out_dir.empty()) {
    std::vector<NamedPath> outputs;
    for (const char* name : {"runs.csv", "summary.json", "tables.md"})
      outputs.push_back({"--out", (std::filesystem::path(o.out_dir) / name).string()});
    for (const PaperConfiguration& c : paper_configurations())
      outputs.push_back(
          {"--out", (std::filesystem::path(o.out_dir) / ("battery_" + c.name + ".csv")).string()});
    refuse_outputs_over_inputs({{"scenario", o.scenario.file}}, outputs);
  }
  const Scenario base = load_scenario(o.scenario);
  ReproduceOptions options;
  options.seeds = o.seeds;
  options.iterations = o.iterations;
  const std::vector<RunSpec> specs = reproduce_runs(options);
  for (const PaperConfiguration& c : paper_configurations())
    make_run_scenario(base.def(), {0, c.name, c.overrides, 1, o.iterations.front()},
                      o.scenario.file);

  if (o.seeds < kFewValues)
    std::cerr << fmt::format(
        "endure reproduce: warning: {} seed{} per configuration; with fewer than {} the "
        "intervals are wide and rough\n",
        o.seeds, o.seeds == 1 ? "" : "s", kFewValues);
  std::vector<RunRecord> records;
  {
    ProgressBar bar("reproduce");
    std::size_t done = 0;
    records = run_all(base.def(), specs, o.jobs,
                      [&](const RunRecord&) { bar.update(++done, specs.size()); });
  }
  const ReproduceReport report =
      build_reproduce_report(base.def(), records, options, command_line(o));
  if (!o.out_dir.empty()) {
    // Staged whole, then moved into place: the folder appears complete or not at all.
    StagedFolder out(o.out_dir);
    const std::filesystem::path dir(out.path());
    write_file_atomically((dir / "runs.csv").string(), csv_text(report.runs));
    write_file_atomically((dir / "summary.json").string(), report.summary_json);
    write_file_atomically((dir / "tables.md").string(), report.tables_markdown);
    write_battery_traces(base.def(), o, dir);
    out.commit();
    // The figures are drawn from the complete folder; they are optional (drawn later by
    // `endure plot` if this fails).
    if (!o.no_figures) draw_result_figures(o.out_dir, "reproduce");
  }
  std::cout << report.tables_markdown;
  return 0;
}

}  // namespace

void add_reproduce_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<ReproduceCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the paper's Tables 1 and 2 over many seeds, with 95% CIs and verdicts");
  add_scenario_options(*cmd, options->scenario);
  cmd->add_option("--seeds", options->seeds, "Seeds 1..N per configuration (default 30)")
      ->check(whole_number_in(1, 100000));
  cmd->add_option("--iterations", options->iterations,
                  "Run lengths, comma-separated (default 1000,10000)")
      ->delimiter(',')
      ->check(whole_number_in(1, 100'000'000));
  cmd->add_option("--jobs", options->jobs, "Parallel runs (default: all cores)");
  cmd->add_flag("--no-figures", options->no_figures,
                "Skip drawing plots/ (endure plot draws them later)");
  cmd->add_option("--out", options->out_dir,
                  "Write tables.md, runs.csv, summary.json, battery_*.csv and plots/ here");
  cmd->callback(
      [options, &exit_code] { exit_code = guarded([&] { return reproduce(*options); }); });
}

}  // namespace endure::cli
