#include "endure/metrics/run.hpp"

#include <cstring>

#include <fmt/format.h>

#include "endure/energy/budget.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {

namespace {

// The scenario's ceiling beside the run's result (energy/budget.hpp).
void add_budget_metrics(const EnergyBudget& budget, RunSummary& summary) {
  const double bound = budget.value_bound.bound;
  summary.metrics.emplace_back("sustainable_robots",
                               static_cast<double>(budget.sustainable_robots));
  summary.metrics.emplace_back("value_bound", bound);
  summary.metrics.emplace_back(
      "value_fraction_of_bound",
      bound > 0.0 ? summary.at("treasure_value_delivered") / bound : kNotApplicable);
}

}  // namespace

RunSummary run_simulation(const Scenario& scenario, const RunRequest& request,
                          const StepObserver& observer) {
  const std::string policy = request.policy.empty() ? scenario.def().policy.name : request.policy;
  const std::int64_t iterations =
      request.iterations >= 0 ? request.iterations : scenario.def().iterations;
  Simulation sim(scenario, policy, request.seed);
  RunMetrics metrics(scenario.robot_count());
  for (std::int64_t k = 0; k < iterations; ++k) {
    sim.step();
    metrics.record(sim);
    if (observer) observer(sim);
  }
  return finish_summary(sim, metrics);
}

RunSummary finish_summary(const Simulation& sim, const RunMetrics& metrics) {
  RunSummary summary = metrics.summary(sim);
  summary.world_hash = fmt::format("{:016x}", world_hash(sim.world()));
  add_budget_metrics(analyze_energy_budget(sim.scenario(), sim.planner(), sim.world().iteration),
                     summary);
  return summary;
}

namespace {
struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= p[k];
      h *= 0x100000001b3ULL;
    }
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof(T));
  }
};
}  // namespace

std::uint64_t world_hash(const WorldState& world) {
  Fnv1a f;
  f.value(world.iteration);
  const RobotColumns& r = world.robots;
  for (std::size_t i = 0; i < r.size(); ++i) {
    f.value(r.pose[i].x);
    f.value(r.pose[i].y);
    f.value(r.pose[i].theta);
    f.value(r.energy_pct[i]);
    f.value(r.state[i]);
    f.value(r.carrying[i].value);
    f.value(r.task[i].kind);
    f.value(r.task[i].treasure.value);
    f.value(r.task[i].station.value);
  }
  for (const auto& t : world.treasures) {
    f.value(t.available);
    f.value(t.picked_up);
  }
  f.value(world.treasures_delivered);
  f.value(world.treasure_value_delivered);
  return f.h;
}

}  // namespace endure
