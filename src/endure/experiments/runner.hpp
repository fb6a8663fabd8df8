// The parallel runner: a list of runs (configuration, seed, iterations), executed on a pool of
// std::threads. Results are returned by run index, never by completion order, and every run's
// randomness comes from its own seed, so the output is identical for any job count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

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

/// Called once per finished run, in completion order, never concurrently.
using RunDone = std::function<void(const RunRecord&)>;

/// Runs every spec on `jobs` threads (0: hardware_concurrency) and returns the records in the
/// order of `specs`. The first exception thrown by a run stops the pool and is rethrown.
std::vector<RunRecord> run_all(const ScenarioDef& base, const std::vector<RunSpec>& specs,
                               unsigned jobs, const RunDone& on_done = {});

/// `jobs` resolved: 0 becomes hardware_concurrency (at least 1).
unsigned resolve_jobs(unsigned jobs);

}  // namespace endure
