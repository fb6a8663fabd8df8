// Sweeps at scale: a SweepDef expanded into indexed runs, run (optionally one shard of them)
// with results streamed to DIR/runs.csv so an interrupted sweep resumes where it stopped, and
// shard folders collated into one table (docs/experiments.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "endure/experiments/runner.hpp"
#include "endure/io/results_csv.hpp"
#include "endure/io/sweep_toml.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// A sweep ready to run: the base scenario and every run, in index order. The index is
/// ((point * iterations.size()) + length) * seeds.size() + seed position, points being the
/// [[runs]] entries crossed with the grid (last grid key fastest).
struct SweepPlan {
  ScenarioDef base;
  std::vector<RunSpec> runs;
  std::vector<std::string> parameters;  ///< the swept keys (grid, then [[runs]]): runs.csv columns
};

/// Expands and checks a sweep: every key and value of every point is applied to the base
/// scenario and validated. `extra_set` (the CLI's `--set key=value`) is applied to every run
/// after the sweep's own `set`. Throws InputError naming the sweep file, key and problem, or the
/// `--set` argument that caused it.
SweepPlan plan_sweep(const SweepDef& def, const std::vector<std::string>& extra_set = {});

/// `--seeds N` (seeds 1..N) or `--seeds 3,7,11` (that list). Throws InputError (key "--seeds")
/// for anything else, a repeated seed, or more than kMaxSweepRuns seeds.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

/// `--shard K/N`: this process runs the indices i with i % count == k.
struct Shard {
  std::size_t k = 0;
  std::size_t count = 1;
  bool contains(std::size_t index) const { return index % count == k; }
};

/// Parses "K/N" (0 <= K < N). Throws InputError (key "--shard") otherwise.
Shard parse_shard(const std::string& text);

/// What run_sweep() did.
struct SweepOutcome {
  std::size_t in_shard = 0;        ///< runs this shard owns
  std::size_t already_done = 0;    ///< found in an existing runs.csv (resume)
  std::size_t ran = 0;             ///< run now
  bool dropped_torn_line = false;  ///< an interrupted write was found and discarded
};

/// Called after each finished run with (finished so far, total in shard).
using SweepProgress = std::function<void(std::size_t, std::size_t)>;

/// Runs the shard's runs missing from DIR/runs.csv on `jobs` threads, appending each row
/// (fsynced) as it finishes; then rewrites runs.csv sorted by index and writes summary.md and
/// summary.csv, all under a FolderLock on DIR. Throws InputError if DIR/runs.csv belongs to a
/// different sweep or another process holds the folder's lock.
SweepOutcome run_sweep(const SweepPlan& plan, const std::string& out_dir, unsigned jobs,
                       Shard shard, const SweepProgress& progress = {});

/// The runs.csv header for these runs: identity columns, one column per swept key in
/// `parameters`, then the metrics (found with a zero-iteration run of each distinct policy; every
/// policy reports the same keys).
std::vector<std::string> sweep_header(const ScenarioDef& base, const std::vector<RunSpec>& runs,
                                      const std::vector<std::string>& parameters);

/// Merges the runs.csv of several sweep folders (shards) into OUT/runs.csv sorted by index, plus
/// OUT/summary.md and OUT/summary.csv. Different headers, a duplicated index or conflicting rows
/// are an InputError; nothing is written then. Returns the merged table.
CsvTable collate(const std::vector<std::string>& dirs, const std::string& out_dir);

/// Mean, sd and 95% CI of every metric per (configuration, iterations): CSV in long form
/// (configuration, iterations, n, metric, mean, sd, ci_low, ci_high). Empty cells (metrics that
/// do not apply) are left out and n counts the rest; with n = 0 the statistics are empty, with
/// n = 1 sd and the interval are.
std::string summary_csv(const CsvTable& runs);

/// The paper's seven indices per (configuration, iterations) as a Markdown table, seeds stated.
std::string summary_markdown(const CsvTable& runs);

}  // namespace endure
