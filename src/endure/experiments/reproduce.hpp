// `endure reproduce`: the paper's Tables 1 and 2 (paper-spec.md "Experiments to reproduce"):
// five configurations x seeds x run lengths, tables of mean / sd / 95% CI beside the paper's
// numbers, and a verdict with its evidence for each comparison the paper draws.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "endure/experiments/runner.hpp"
#include "endure/experiments/stats.hpp"
#include "endure/io/results_csv.hpp"

namespace endure {

/// One of the paper's configurations: a name (table column), its table and its overrides.
struct PaperConfiguration {
  std::string name;                    ///< "baseline", "deadlock-avoidance", ...
  int table = 1;                       ///< paper table 1 or 2
  std::vector<std::string> overrides;  ///< applied to the base scenario ("key=value")
};

/// The five configurations: Table 1 baseline (greedy), no-deadlock-avoidance (energy-aware,
/// deadlock avoidance and barrier off), deadlock-avoidance (both on); Table 2 no-connectivity,
/// connectivity (energy-aware with connectivity maintenance off / on).
const std::vector<PaperConfiguration>& paper_configurations();

/// A row of the paper's tables: our metric and the paper's value per configuration name.
struct PaperIndex {
  std::string label;                                  ///< the paper's name of the index
  std::string metric;                                 ///< our RunSummary metric
  std::vector<std::pair<std::string, double>> paper;  ///< configuration -> paper's mean
  bool paper_in_iterations = false;  ///< the paper's number counts iterations; ours seconds
};

/// The seven indices of Tables 1 and 2 with the paper's numbers. The paper gives no units for the
/// three times; they only fit robot-iterations (see docs/results.md), so they are converted to
/// robot-seconds (x dt_s) and compared with our `_s` metrics.
const std::vector<PaperIndex>& paper_indices();

/// The paper's value of `index` for configuration `config` in our metric's unit (robot-seconds
/// for the times, at `dt_s` per iteration); NaN if the paper gives none.
double paper_value(const PaperIndex& index, const std::string& config, double dt_s);

/// A comparison the paper draws: configuration a vs b on one metric, expected direction of a - b.
struct PaperClaim {
  std::string text;  ///< e.g. "energy-aware collects more treasures than greedy"
  std::string a;
  std::string b;
  std::string metric;
  Direction expected = Direction::kGreater;
};

/// Every comparison the paper's Tables 1 and 2 support.
const std::vector<PaperClaim>& paper_claims();

/// What to run: seeds 1..seeds at each run length.
struct ReproduceOptions {
  std::size_t seeds = 30;
  std::vector<std::int64_t> iterations{1000, 10000};
};

/// Every run, in index order: ((configuration * lengths) + length) * seeds + seed - 1.
std::vector<RunSpec> reproduce_runs(const ReproduceOptions& options);

/// The keys the configurations set (runs.csv's parameter columns), in first-use order.
std::vector<std::string> reproduce_parameters();

/// The runs.csv header of a reproduction on `base`: identity, reproduce_parameters(), then every
/// metric of every configuration's policy.
std::vector<std::string> reproduce_runs_header(const ScenarioDef& base);

/// A claim evaluated at one run length.
struct ClaimResult {
  const PaperClaim* claim = nullptr;
  std::int64_t iterations = 0;
  PairedComparison comparison;
  Verdict verdict = Verdict::kInconclusive;
};

/// The outputs of a reproduction: tables.md, runs.csv, summary.json and the verdicts.
struct ReproduceReport {
  std::string tables_markdown;
  CsvTable runs;
  std::string summary_json;
  std::vector<ClaimResult> claims;
};

/// Builds every output from the finished runs (records in index order, from reproduce_runs()).
/// `command` is the command line written at the top of tables.md.
ReproduceReport build_reproduce_report(const ScenarioDef& base,
                                       const std::vector<RunRecord>& records,
                                       const ReproduceOptions& options, const std::string& command);

}  // namespace endure
