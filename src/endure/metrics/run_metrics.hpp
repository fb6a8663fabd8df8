// Metrics: the paper's seven indices and the extras of paper-spec.md, folded from the world and
// each step's events into a RunSummary. Times are robot-seconds summed over robots, distances
// metres, energies percent of battery; every key is documented in docs/metrics.md.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "endure/world/events.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

class Simulation;

/// The value of a metric that does not apply to a run (no robot died, fewer than two robots):
/// NaN here, `null` in JSON, an empty cell in CSV; summaries skip it and count what is left.
inline constexpr double kNotApplicable = std::numeric_limits<double>::quiet_NaN();
inline bool is_not_applicable(double value) {
  return std::isnan(value);
}

/// A policy counter and what a run reports for it when its policy does not count it.
struct CounterKey {
  const char* name;
  double when_unreported;  ///< 0 (the policy never does it) or kNotApplicable (it has no such part)
};

/// Every policy counter a summary has, in order: every policy reports this same key set.
const std::vector<CounterKey>& policy_counter_keys();

/// One robot's totals for the per-robot CSV.
struct RobotSummary {
  std::size_t robot = 0;
  double battery_capacity_pct = 0.0;
  double energy_end_pct = 0.0;
  std::string state_end;
  bool alive = true;
  double death_time_s = kNotApplicable;  ///< kNotApplicable while alive
  double distance_m = 0.0;
  std::int64_t treasures_delivered = 0;
  double treasure_value_delivered = 0.0;
  std::array<double, kRobotStateCount> state_s{};  ///< seconds spent in each state
};

/// The result of one run. `metrics` is an ordered list of named numbers: the JSON keys, CSV
/// columns and table rows all come from it, so a new metric is added in one place. The key set
/// is the same for every policy and run; a value that does not apply is kNotApplicable.
struct RunSummary {
  std::string policy;
  std::string scenario;
  std::string scenario_hash;
  std::string version;
  std::uint64_t seed = 0;
  std::string world_hash;  ///< world_hash() of the final state, 16 hex digits
  std::vector<std::pair<std::string, double>> metrics;
  std::vector<double> death_times_s;
  std::vector<RobotSummary> robots;

  /// The value of metric `name`; throws std::out_of_range if absent.
  double at(const std::string& name) const;
};

/// Accumulates per-iteration quantities (time in each state, alive robots, disconnection).
class RunMetrics {
 public:
  explicit RunMetrics(std::size_t robot_count);
  /// Call once after every Simulation::step().
  void record(const Simulation& sim);
  /// The summary of everything recorded so far.
  RunSummary summary(const Simulation& sim) const;

 private:
  std::vector<std::array<std::int64_t, kRobotStateCount>> state_iterations_;
  std::vector<std::int64_t> delivered_;
  std::vector<double> delivered_value_;
  std::vector<double> death_time_s_;
  std::vector<std::int32_t> component_size_;
  double alive_sum_ = 0.0;
  std::int64_t iterations_ = 0;
  std::int64_t disconnected_iterations_ = 0;  ///< robot-iterations outside the largest component
  std::int64_t isolated_iterations_ = 0;      ///< robot-iterations with no neighbour
  std::int64_t connected_iterations_ = 0;     ///< iterations with all alive robots in one component
  std::int64_t robots_failed_ = 0;            ///< deaths injected by faults
  std::int64_t outage_iterations_ = 0;        ///< station-iterations out of service
};

/// The version string recorded in every summary ("0.1.0+<git describe>").
std::string endure_version();

}  // namespace endure
