// The parallel runner: a list of runs (configuration, seed, iterations), executed on a pool of
// std::threads. Results are returned by run index, never by completion order, and every run's
// randomness comes from its own seed, so the output is identical for any job count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "endure/io/results_csv.hpp"
#include "endure/metrics/run_metrics.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// One run of an experiment: the base scenario with `overrides` applied ("key=value", as
/// `endure run --set`), then `seed` and `iterations`. `index` identifies it in runs.csv.
struct RunSpec {
  std::size_t index = 0;
  std::string configuration;           ///< table column / grid point label
  std::vector<std::string> overrides;  ///< applied in order to the base scenario
  std::uint64_t seed = 1;
  std::int64_t iterations = 1000;
};

/// A finished run.
struct RunRecord {
  RunSpec spec;
  RunSummary summary;
};

/// The exact scenario of `spec`: base + overrides + seed + iterations, validated. The same as
/// `endure run --set o1 --set o2 ... --seed S --iterations N` on the base. Throws InputError.
Scenario make_run_scenario(const ScenarioDef& base, const RunSpec& spec,
                           const std::string& file = "");

/// The plain text of scenario key `key` (a dotted path as for `--set`, e.g.
/// "sites.treasures[2].value") in `def`: numbers as numbers, strings without TOML quotes,
/// booleans true/false, anything else as TOML; empty if the scenario has no such key.
std::string plain_value(const ScenarioDef& def, const std::string& key);

/// The key of an override "key=value" (spaces around it trimmed).
std::string override_key(const std::string& assignment);

/// The last of `assignments` ("key=value") that set `key` or a table above it
/// ("robots" for "robots.count"); empty if none did. Names the --set behind a problem.
std::string assignment_setting(const std::vector<std::string>& assignments, const std::string& key);

/// `keys` with their plain values in the exact scenario of `spec` (base + its overrides).
std::vector<ParameterValue> parameter_values(const ScenarioDef& base, const RunSpec& spec,
                                             const std::vector<std::string>& keys);

/// The assignments `endure run --policy P --seed S --iterations N` stand for, each with the flag
/// that names it in problems ({"--policy greedy", "policy.name=\"greedy\""}). An empty policy or
/// a negative seed or iteration count adds nothing (the scenario's own value stays).
std::vector<std::pair<std::string, std::string>> run_option_flags(const std::string& policy,
                                                                  std::int64_t seed,
                                                                  std::int64_t iterations);

/// The scenario a command names: `base` (read from `source`), the `set` assignments, then the
/// flags' (run_option_flags()), validated. A problem with a key an assignment changed names that
/// --set or flag instead of `source`. Throws InputError. The CLI and the Python package share it.
Scenario make_command_scenario(ScenarioDef base, const std::string& source,
                               const std::vector<std::string>& set,
                               const std::vector<std::pair<std::string, std::string>>& flags);

/// Called once per finished run, in completion order, never concurrently.
using RunDone = std::function<void(const RunRecord&)>;

/// Runs every spec on `jobs` threads (0: hardware_concurrency) and returns the records in the
/// order of `specs`. The first exception thrown by a run stops the pool and is rethrown.
std::vector<RunRecord> run_all(const ScenarioDef& base, const std::vector<RunSpec>& specs,
                               unsigned jobs, const RunDone& on_done = {});

/// `jobs` resolved: 0 becomes hardware_concurrency (at least 1).
unsigned resolve_jobs(unsigned jobs);

}  // namespace endure
