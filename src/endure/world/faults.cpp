#include "endure/world/faults.hpp"

#include <algorithm>
#include <cmath>

#include "endure/core/rng.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"

namespace endure {

namespace {

// The first iteration starting at or after t_s (as respawn delays round).
std::int64_t iteration_at(double t_s, double dt_s) {
  const double k = std::ceil(t_s / dt_s - 1e-9);
  if (!(k < 9.0e18)) return kNeverIteration;  // also catches an infinite time
  return std::max<std::int64_t>(0, static_cast<std::int64_t>(k));
}

}  // namespace

FaultSchedule make_fault_schedule(const Scenario& scenario, std::uint64_t seed) {
  const ScenarioDef& def = scenario.def();
  const FaultsDef& faults = def.faults;
  FaultSchedule schedule;
  schedule.failure_iteration.assign(scenario.robot_count(), kNeverIteration);
  if (faults.robot_failure_rate_per_s > 0.0) {
    for (std::size_t i = 0; i < scenario.robot_count(); ++i) {
      Rng rng(seed, RngPurpose::kFaults, i);
      // Inverse CDF of the exponential; 1 - u is in (0, 1], so the log is finite.
      const double t_s = -std::log1p(-rng.uniform01()) / faults.robot_failure_rate_per_s;
      schedule.failure_iteration[i] = iteration_at(t_s, def.dt_s);
    }
  }
  for (const RobotFailureDef& f : faults.robot_failures) {
    std::int64_t& at = schedule.failure_iteration[static_cast<std::size_t>(f.robot)];
    at = std::min(at, iteration_at(f.at_s, def.dt_s));
  }
  for (const StationOutageDef& o : faults.station_outages)
    schedule.outages.push_back({StationId{static_cast<std::size_t>(o.station)},
                                iteration_at(o.from_s, def.dt_s),
                                iteration_at(o.until_s, def.dt_s)});
  return schedule;
}

void apply_faults(const FaultSchedule& schedule, WorldState& world, StepEvents& events) {
  RobotColumns& r = world.robots;
  const std::int64_t now = world.iteration;
  for (std::size_t i = 0; i < schedule.failure_iteration.size(); ++i) {
    if (!r.alive[i] || schedule.failure_iteration[i] > now) continue;
    kill_robot(world, i, events);
    events.failures.push_back(RobotId{i});
  }
  if (schedule.outages.empty()) return;
  for (StationState& station : world.stations) station.in_service = true;
  for (const FaultSchedule::Outage& o : schedule.outages)
    if (o.from_iteration <= now && now < o.until_iteration)
      world.stations[o.station.index()].in_service = false;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Task& task = r.task[i];
    if (r.alive[i] && task.kind == Task::Kind::kCharge && task.station.valid() &&
        !world.stations[task.station.index()].in_service)
      release_from_station(world, i);
  }
}

}  // namespace endure
