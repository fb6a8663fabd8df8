// Writing a run's results: the JSON summary (`endure run --json`, summary.json), the per-robot
// CSV, and the `--out DIR` folder, written atomically so no partial output is ever left.
#pragma once

#include <string>

#include "endure/metrics/run_metrics.hpp"

namespace endure {

/// One JSON object: policy, seed, scenario, scenario_hash, version, world_hash, every metric
/// (integral values as JSON integers, kNotApplicable as null), death_times_s. Pretty-printed
/// when `indent` >= 0. The one source of a run's JSON (`endure run --json`, summary.json).
std::string summary_to_json(const RunSummary& summary, int indent = 2);

/// Per-robot CSV: header, then one row per robot (death_time_s empty while alive, seconds in
/// each state).
std::string robots_to_csv(const RunSummary& summary);

/// Writes DIR/summary.json, DIR/robots.csv and DIR/scenario.toml (the exact scenario run) with
/// write_folder_atomically(): a new DIR appears whole or not at all. Throws naming the path.
void write_run_outputs(const std::string& dir, const RunSummary& summary,
                       const std::string& scenario_toml);

/// A number as CSV text: integers without a fraction, others in shortest round-trip form,
/// kNotApplicable as the empty string.
std::string format_number(double value);

}  // namespace endure
