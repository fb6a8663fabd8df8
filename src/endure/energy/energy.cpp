#include "endure/energy/energy.hpp"

#include <algorithm>

#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

void apply_energy(const Scenario& scenario, WorldState& world, std::span<const Pose> previous_poses,
                  std::span<double> distance_m, StepEvents& events) {
  RobotColumns& r = world.robots;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!r.alive[i]) continue;
    const RobotParamsDef& p = scenario.robot(i);
    const double moved_m = distance(r.pose[i].position(), previous_poses[i].position());
    distance_m[i] += moved_m;
    // The drain applies while charging too: the robot's electronics stay on (paper-spec.md).
    double e = r.energy_pct[i] - (p.static_drain_pct + p.move_drain_pct_per_m * moved_m +
                                  (r.carrying[i].valid() ? p.carry_drain_pct : 0.0));
    if (r.state[i] == RobotState::kCharging) e += p.charge_pct;
    r.energy_pct[i] = std::clamp(e, 0.0, p.battery_capacity_pct);
    if (r.energy_pct[i] <= 0.0) kill_robot(world, i, events);
  }
}

double cruise_speed_mps(const Scenario& scenario, std::size_t robot) {
  return scenario.cruise_speed_mps(robot);
}

double travel_iterations(double distance_m, double cruise_speed_mps, double dt_s) {
  return distance_m / (cruise_speed_mps * dt_s);
}

double travel_energy_pct(const RobotParamsDef& params, double distance_m, double cruise_speed_mps,
                         double dt_s, bool carrying) {
  const double per_iteration = params.static_drain_pct + (carrying ? params.carry_drain_pct : 0.0);
  return per_iteration * travel_iterations(distance_m, cruise_speed_mps, dt_s) +
         params.move_drain_pct_per_m * distance_m;
}

}  // namespace endure
