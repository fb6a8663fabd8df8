#include "endure/experiments/battery_trace.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "endure/metrics/run.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

BatteryTrace record_battery(const ScenarioDef& base, const RunSpec& spec, std::int64_t every) {
  const Scenario scenario = make_run_scenario(base, spec);
  BatteryTrace trace;
  trace.min_energy_pct = scenario.def().policy.min_energy_pct;
  const double dt_s = scenario.def().dt_s;
  const std::int64_t stride = std::max<std::int64_t>(every, 1);
  auto sample = [&](const WorldState& world) {
    const std::vector<double>& e = world.robots.energy_pct;
    if (trace.energy_pct.empty()) trace.energy_pct.resize(e.size());
    trace.time_s.push_back(static_cast<double>(world.iteration) * dt_s);
    for (std::size_t i = 0; i < e.size() && i < trace.energy_pct.size(); ++i)
      trace.energy_pct[i].push_back(e[i]);
  };
  // Iteration 0 (before any step) comes from the same fresh world the simulation starts from.
  sample(make_world(scenario, spec.seed));
  run_simulation(scenario, {"", spec.seed, spec.iterations}, [&](const Simulation& sim) {
    if (sim.world().iteration % stride == 0) sample(sim.world());
  });
  return trace;
}

std::string battery_csv_text(const BatteryTrace& trace) {
  std::string text = "time_s,min_energy_pct";
  for (std::size_t i = 0; i < trace.energy_pct.size(); ++i)
    text += fmt::format(",robot_{}_energy_pct", i);
  text += '\n';
  for (std::size_t k = 0; k < trace.time_s.size(); ++k) {
    text += fmt::format("{},{}", trace.time_s[k], trace.min_energy_pct);
    for (const std::vector<double>& robot : trace.energy_pct) text += fmt::format(",{}", robot[k]);
    text += '\n';
  }
  return text;
}

}  // namespace endure
