// One complete run: build the simulation, step it, fold the metrics. The single entry point
// that `endure run`, `reproduce`, `sweep` and the tests share.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "endure/metrics/run_metrics.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {

struct RunRequest {
  std::string policy;  ///< registry name; empty: the scenario's policy.name
  std::uint64_t seed = 0;
  std::int64_t iterations = -1;  ///< -1: the scenario's iterations
};

/// Called after every step (recording, progress); may be empty.
using StepObserver = std::function<void(const Simulation&)>;

/// Runs the scenario to the end and returns its summary, plus the world's determinism hash.
RunSummary run_simulation(const Scenario& scenario, const RunRequest& request,
                          const StepObserver& observer = {});

/// The summary of `sim` as stepped so far, `metrics` having recorded every step: the metrics,
/// the world hash and the scenario's energy budget for a run of as many iterations. What
/// run_simulation() returns at its end, and Python's Simulation.metrics() at any iteration.
RunSummary finish_summary(const Simulation& sim, const RunMetrics& metrics);

/// 64-bit FNV-1a hash over the bits of every robot's pose, energy and state, the sites' state
/// and the delivered totals: equal hashes mean bit-identical worlds (golden determinism test).
std::uint64_t world_hash(const WorldState& world);

}  // namespace endure
