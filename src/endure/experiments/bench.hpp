// `endure bench`: the simulator's speed on fixed scenes, the paper scenario tiled to N robots at
// the paper's density (scaled_paper_scenario_def), barrier on. One measurement per N.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "endure/scenario/scenario.hpp"

namespace endure {

/// The record horizon (comms.record_horizon_hops) the bench scene uses unless overridden, so
/// energy-aware plans with its neighbourhood, not the whole swarm (docs/architecture.md,
/// "Allocation at scale"). Two robots that can both reach a treasure are at most twice the
/// energy reach apart: 2 x 5.8 m at the paper's rates and full battery (17.2 % per metre at
/// 0.2 m/s), that is 12 hops of the 1 m comm range when the hops are straight.
inline constexpr std::int64_t kBenchRecordHorizonHops = 12;

/// What to measure. Time is the measuring thread's CPU time (the same as wall time on an idle
/// core, and not inflated when other processes share the machine). The timed iterations come in
/// segments, each on a fresh simulation (seed, seed + 1, ...) after an untimed warm-up, so that
/// the swarm being timed is a working one: under the paper's per-iteration energy a greedy team
/// is dead after about 600 iterations, and a dead team costs almost nothing to simulate.
struct BenchRequest {
  std::int64_t robots = 100;
  std::string policy = "greedy";
  std::vector<std::string> overrides;  ///< "key=value", as `endure run --set`, on the scene
  std::uint64_t seed = 1;
  std::int64_t warmup_iterations = 50;    ///< per segment, not timed (start-up transients)
  std::int64_t segment_iterations = 300;  ///< timed iterations per fresh simulation
  double min_seconds = 1.0;               ///< timed segments continue at least this long
  std::int64_t min_iterations = 10;
};

/// One N's numbers; the JSON keys of `endure bench --json` are these field names.
struct BenchResult {
  std::int64_t robots = 0;
  std::int64_t iterations = 0;     ///< timed iterations
  double us_per_iteration = 0.0;   ///< CPU microseconds per Simulation::step()
  double robot_steps_per_s = 0.0;  ///< robots * iterations / CPU seconds
  double real_time_factor = 0.0;   ///< simulated seconds (iterations * dt) / CPU seconds
  double peak_memory_mb = 0.0;     ///< peak resident set of the measuring process (MiB)
};

/// Repeated measurements of one N: the run with the median time (the lower middle one for an
/// even count) and the range of the times. On a shared or virtual machine a run's speed drifts
/// by tens of percent from one minute to the next, and at 10 000 robots more with the state of
/// the caches other tenants share; `endure bench --repeat` interleaves the robot counts' runs so
/// that each count sees the same drift, and reports these.
struct BenchSummary {
  BenchResult median;
  double us_per_iteration_min = 0.0;
  double us_per_iteration_max = 0.0;
  std::int64_t repeats = 0;
};
/// Summarises one N's runs (at least one, all of the same robot count).
BenchSummary summarize_repeats(std::vector<BenchResult> runs);

/// The robot counts `endure bench` runs by default.
std::vector<std::int64_t> default_bench_robot_counts();

/// The validated scene `request` runs: the scaled paper scenario with its overrides and policy.
/// Throws InputError (naming `file`) on a bad override.
Scenario bench_scenario(const BenchRequest& request, const std::string& file = "");

/// Builds the scene (throws InputError on bad overrides), warms up, times, and reports. The
/// peak memory is the whole process's: run one request per process to get one scene's.
BenchResult run_bench(const BenchRequest& request);

/// Peak resident set size of this process (VmHWM, MiB); 0 where /proc is unavailable.
double peak_memory_mb();

/// Least-squares slope k of log(us_per_iteration) against log(robots) over the results with
/// min_robots <= robots <= max_robots: an iteration costs about N^k (k = 1 is linear).
double scaling_exponent(const std::vector<BenchResult>& results, std::int64_t min_robots,
                        std::int64_t max_robots);

}  // namespace endure
