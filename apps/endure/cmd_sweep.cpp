#include "cmd_sweep.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "cmd_reproduce.hpp"
#include "endure/experiments/stats.hpp"
#include "endure/experiments/sweep.hpp"
#include "endure/io/folder_lock.hpp"
#include "endure/io/results_csv.hpp"
#include "figures.hpp"

namespace endure::cli {
namespace {

struct SweepCliOptions {
  std::string file;
  std::string out_dir;
  unsigned jobs = 0;
  std::string shard = "0/1";
  std::string scenario;          ///< empty: the sweep file's scenario
  std::string seeds;             ///< empty: the sweep file's seeds
  std::vector<std::string> set;  ///< applied to every run, after the file's `set`
  bool no_figures = false;
};

struct CollateCliOptions {
  std::vector<std::string> dirs;
  std::string out_dir;
  bool no_figures = false;
};

int sweep(const SweepCliOptions& o) {
  // Parse and check everything first: a bad sweep file must leave no output folder behind.
  const Shard shard = parse_shard(o.shard);
  require_output_folder(o.out_dir);
  std::vector<NamedPath> outputs;
  for (const char* name : {"runs.csv", "summary.md", "summary.csv"})
    outputs.push_back({"--out", (std::filesystem::path(o.out_dir) / name).string()});
  refuse_outputs_over_inputs({{"sweep", o.file}}, outputs);
  SweepDef def = load_sweep_file(o.file);
  if (!o.seeds.empty()) def.seeds = parse_seeds(o.seeds);
  if (!o.scenario.empty()) def.scenario_file = o.scenario == "paper" ? "" : o.scenario;
  const SweepPlan plan = plan_sweep(def, o.set);
  if (def.seeds.size() < kFewValues)
    std::cerr << fmt::format(
        "endure sweep: warning: {} seed{} per point; with fewer than {} the intervals are wide "
        "and rough\n",
        def.seeds.size(), def.seeds.size() == 1 ? "" : "s", kFewValues);
  SweepOutcome outcome;
  {
    ProgressBar bar("sweep");
    outcome = run_sweep(plan, o.out_dir, o.jobs, shard,
                        [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  }
  // Figures of the whole runs.csv (this run and any resumed rows), drawn after every result.
  if (!o.no_figures) draw_result_figures(o.out_dir, "sweep");
  std::cout << fmt::format(
      "endure sweep: {} runs in the sweep, {} in shard {}/{}: {} already done, {} run now{}; "
      "results in {}/runs.csv\n",
      plan.runs.size(), outcome.in_shard, shard.k, shard.count, outcome.already_done, outcome.ran,
      outcome.dropped_torn_line ? " (an interrupted last line was discarded)" : "", o.out_dir);
  return 0;
}

int collate_dirs(const CollateCliOptions& o) {
  require_output_folder(o.out_dir);
  // A shard folder as --out would have its own runs.csv replaced by the merge.
  std::vector<NamedPath> inputs;
  for (const std::string& dir : o.dirs)
    inputs.push_back({"dirs", (std::filesystem::path(dir) / "runs.csv").string()});
  refuse_outputs_over_inputs(inputs,
                             {{"--out", (std::filesystem::path(o.out_dir) / "runs.csv").string()}});
  const CsvTable merged = collate(o.dirs, o.out_dir);
  if (!o.no_figures) draw_result_figures(o.out_dir, "collate");
  // Gaps are legal (a shard still running) but worth saying: the table is then partial.
  std::size_t expected = 0;
  std::size_t gaps = 0;
  for (const auto& row : merged.rows) {
    const std::size_t i = std::stoul(row[0]);
    gaps += i - expected;
    expected = i + 1;
  }
  if (gaps > 0)
    std::cerr << fmt::format("endure collate: warning: {} run indices below {} are missing\n", gaps,
                             expected);
  std::cout << fmt::format("endure collate: {} runs from {} folders into {}/runs.csv\n",
                           merged.rows.size(), o.dirs.size(), o.out_dir);
  std::cout << summary_markdown(merged);
  return 0;
}

}  // namespace

void add_sweep_commands(CLI::App& app, int& exit_code) {
  auto so = std::make_shared<SweepCliOptions>();
  CLI::App* s = app.add_subcommand("sweep", "Run a grid or list of scenarios x seeds (resumable)");
  s->add_option("sweep", so->file, "Sweep TOML file (see experiments/*.toml)")->required();
  s->add_option("--out", so->out_dir, "Results folder: runs.csv, summary.md, summary.csv, plots/")
      ->required();
  s->add_option("--jobs", so->jobs, "Parallel runs (default: all cores)");
  s->add_flag("--no-figures", so->no_figures, "Skip drawing plots/ (endure plot draws them later)");
  s->add_option("--shard", so->shard, "Run only indices i with i % N == K (default 0/1)")
      ->type_name("K/N");
  s->add_option("--scenario", so->scenario,
                "Scenario file (or paper) instead of the sweep file's, e.g. one of "
                "scenarios/suite/")
      ->type_name("FILE");
  s->add_option("--seeds", so->seeds, "Seeds 1..N, or a list 3,7,11 (replaces the file's seeds)")
      ->type_name("N|LIST");
  s->add_option("--set", so->set, "Override a scenario key in every run, e.g. --set robots.count=6")
      ->type_name("KEY=VALUE");
  s->callback([so, &exit_code] { exit_code = guarded([&] { return sweep(*so); }); });

  auto co = std::make_shared<CollateCliOptions>();
  CLI::App* c =
      app.add_subcommand("collate", "Merge sweep shard folders into one runs.csv and table");
  c->add_option("dirs", co->dirs, "Shard folders, each with a runs.csv")->required();
  c->add_option("--out", co->out_dir, "Output folder")->required();
  c->add_flag("--no-figures", co->no_figures, "Skip drawing plots/ (endure plot draws them later)");
  c->callback([co, &exit_code] { exit_code = guarded([&] { return collate_dirs(*co); }); });
}

}  // namespace endure::cli
