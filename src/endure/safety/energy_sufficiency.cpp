#include "endure/safety/energy_sufficiency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/core/assert.hpp"
#include "endure/energy/energy.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double net_charge_pct(const RobotParamsDef& p) {
  return p.charge_pct - p.static_drain_pct;
}

// Iterations of charging robot k is still owed by its charge task.
double owed_iterations(const Scenario& scenario, const WorldState& world, std::size_t k) {
  const RobotParamsDef& p = scenario.robot(k);
  const double net = net_charge_pct(p);
  const double target = std::min(world.robots.task[k].charge_to_pct, p.battery_capacity_pct);
  const double owed_pct = std::max(0.0, target - world.robots.energy_pct[k]);
  return net > 0.0 ? owed_pct / net : (owed_pct > 0.0 ? kInfinity : 0.0);
}

// A robot on the pad whose charge ends this iteration (its target reached or lowered to its
// level) is not bound for the station any more.
bool charge_ends_on_pad(const WorldState& world, std::size_t i, double charge_to_pct,
                        double capacity_pct) {
  const Task& task = world.robots.task[i];
  const StationState& station = world.stations[task.station.index()];
  return station.occupant == RobotId{i} && station.occupant_charging &&
         world.robots.energy_pct[i] >= std::min(charge_to_pct, capacity_pct);
}

}  // namespace

double sufficiency_margin_pct(const Scenario& scenario, std::size_t robot) {
  const RobotParamsDef& p = scenario.robot(robot);
  const double dt = scenario.def().dt_s;
  const double step_m = p.max_speed_mps * dt;
  const double drain_pct = p.static_drain_pct + p.carry_drain_pct + p.move_drain_pct_per_m * step_m;
  const double way_pct_per_m =
      p.move_drain_pct_per_m + p.static_drain_pct / (cruise_speed_mps(scenario, robot) * dt);
  return 2.0 * (drain_pct + way_pct_per_m * step_m);
}

double booked_hold_iterations(const Scenario& scenario, std::size_t robot, double owed_iterations) {
  const RobotParamsDef& p = scenario.robot(robot);
  const double net = net_charge_pct(p);
  const double cap = net > 0.0 ? kSufficiencyYieldHysteresisPct / net : kInfinity;
  const double slot_drive =
      travel_iterations(kQueueSlotSpacingM, cruise_speed_mps(scenario, robot), scenario.def().dt_s);
  return std::min(owed_iterations, cap) + kSufficiencyPadClearIterations + slot_drive;
}

void booked_waits(const Scenario& scenario, const WorldState& world,
                  std::vector<double>& wait_iterations) {
  wait_iterations.assign(world.stations.size(), 0.0);
  for (std::size_t s = 0; s < world.stations.size(); ++s)
    if (!world.stations[s].in_service) wait_iterations[s] = kInfinity;
  const RobotColumns& r = world.robots;
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (!r.alive[k] || r.task[k].kind != Task::Kind::kCharge || !r.task[k].station.valid())
      continue;
    wait_iterations[r.task[k].station.index()] +=
        booked_hold_iterations(scenario, k, owed_iterations(scenario, world, k));
  }
}

double station_slack_pct(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                         Vec2 position, double energy_pct, StationId s, double wait_iterations) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& p = scenario.robot(robot);
  const double path_m = planner.path_length_m(position, def.sites.stations[s.index()].position_m);
  const double travel_pct =
      travel_energy_pct(p, path_m, cruise_speed_mps(scenario, robot), def.dt_s, false);
  return energy_pct - def.policy.min_energy_pct - travel_pct - p.static_drain_pct * wait_iterations;
}

SafestStation safest_station(const Scenario& scenario, const PathPlanner& planner,
                             std::size_t robot, Vec2 position, double energy_pct,
                             std::span<const double> wait_iterations) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& p = scenario.robot(robot);
  const double speed = cruise_speed_mps(scenario, robot);
  SafestStation best{StationId{}, -kInfinity};
  const auto consider = [&](std::size_t s) {
    if (!std::isfinite(wait_iterations[s])) return;
    // A planned path is never shorter than the straight line: a station whose straight-line
    // slack cannot beat the best so far is not planned.
    const double straight_m = distance(position, def.sites.stations[s].position_m);
    const double upper_pct = energy_pct - def.policy.min_energy_pct -
                             travel_energy_pct(p, straight_m, speed, def.dt_s, false) -
                             p.static_drain_pct * wait_iterations[s];
    if (best.station.valid() && upper_pct <= best.slack_pct) return;
    const double slack = station_slack_pct(scenario, planner, robot, position, energy_pct,
                                           StationId{s}, wait_iterations[s]);
    if (!best.station.valid() || slack > best.slack_pct) best = SafestStation{StationId{s}, slack};
  };
  // The nearest station's slack bounds the search: a station farther than the distance whose
  // drive alone costs energy_pct - E_min - that slack cannot beat it (travel energy grows
  // linearly with the distance), so only the stations within it are tried, in index order as
  // the whole list would be.
  const StationId nearest = scenario.nearest_station(position);
  const double per_m = p.static_drain_pct / (speed * def.dt_s) + p.move_drain_pct_per_m;
  if (std::isfinite(wait_iterations[nearest.index()]) && per_m > 0.0) {
    consider(nearest.index());
    const double budget_pct = energy_pct - def.policy.min_energy_pct - best.slack_pct;
    thread_local std::vector<std::int32_t> near;
    scenario.stations_within(position, std::max(0.0, budget_pct) / per_m * (1.0 + 1e-9) + 1e-9,
                             near);
    const SafestStation first = best;
    best = SafestStation{StationId{}, -kInfinity};
    for (const std::int32_t s : near) consider(static_cast<std::size_t>(s));
    // The nearest station is always within the radius; this keeps the answer if rounding left
    // it out.
    if (!best.station.valid() || first.slack_pct > best.slack_pct) best = first;
    return best;
  }
  for (std::size_t s = 0; s < wait_iterations.size(); ++s) consider(s);
  return best;
}

SafestStation safest_station_reference(const Scenario& scenario, const PathPlanner& planner,
                                       std::size_t robot, Vec2 position, double energy_pct,
                                       std::span<const double> wait_iterations) {
  SafestStation best{StationId{}, -kInfinity};
  for (std::size_t s = 0; s < wait_iterations.size(); ++s) {
    if (!std::isfinite(wait_iterations[s])) continue;
    const double slack = station_slack_pct(scenario, planner, robot, position, energy_pct,
                                           StationId{s}, wait_iterations[s]);
    if (!best.station.valid() || slack > best.slack_pct) best = SafestStation{StationId{s}, slack};
  }
  return best;
}

bool leaves_robot_booked(const WorldState& world, std::size_t i, const Command& command) {
  const Task& task = world.robots.task[i];
  switch (command.kind) {
    case Command::Kind::kFetch:
    case Command::Kind::kWaitForStation:
    case Command::Kind::kRelease:
      return false;
    case Command::Kind::kCharge: {
      if (!command.station.valid() || !world.stations[command.station.index()].in_service)
        return false;
      // A new station: bound for it. The same one with a new target: bound unless it ends now.
      if (task.kind != Task::Kind::kCharge || task.station != command.station) return true;
      return !charge_ends_on_pad(world, i, command.charge_to_pct, kInfinity);
    }
    case Command::Kind::kKeep:
    case Command::Kind::kEscape:
    case Command::Kind::kReconnect:
    case Command::Kind::kPark:
      break;
  }
  if (task.kind != Task::Kind::kCharge || !task.station.valid() ||
      !world.stations[task.station.index()].in_service)
    return false;
  return !charge_ends_on_pad(world, i, task.charge_to_pct, kInfinity);
}

void EnergySufficiencyFilter::yield_pads(const Scenario& scenario, const PathPlanner& planner,
                                         const WorldState& world, std::span<Command> commands) {
  const RobotColumns& r = world.robots;
  for (std::size_t s = 0; s < world.stations.size(); ++s) {
    const StationState& station = world.stations[s];
    if (!station.in_service || !station.occupant.valid() || !station.occupant_charging ||
        station.queue.empty())
      continue;
    const std::size_t o = station.occupant.index();
    if (!r.alive[o]) continue;
    // Its charge target after this iteration's command (a command taking it elsewhere frees
    // the pad anyway).
    const Command& c = commands[o];
    double target_pct = r.task[o].charge_to_pct;
    if (c.kind == Command::Kind::kCharge && c.station == StationId{s})
      target_pct = c.charge_to_pct;
    else if (c.kind != Command::Kind::kKeep)
      continue;
    // The robot the pad goes to next: the least energy (ties: the first to arrive).
    std::size_t w = station.queue.front().index();
    for (const RobotId k : station.queue)
      if (r.energy_pct[k.index()] < r.energy_pct[w]) w = k.index();
    const RobotParamsDef& po = scenario.robot(o);
    const double net = net_charge_pct(po);
    const double target = std::min(target_pct, po.battery_capacity_pct);
    const double remaining = net > 0.0 ? std::max(0.0, target - r.energy_pct[o]) / net : kInfinity;
    const double slack =
        station_slack_pct(scenario, planner, w, r.pose[w].position(), r.energy_pct[w], StationId{s},
                          remaining + kSufficiencyPadClearIterations);
    const bool endangered = slack < sufficiency_margin_pct(scenario, w);
    if (endangered && r.energy_pct[o] >= r.energy_pct[w] + kSufficiencyYieldHysteresisPct) {
      commands[o] = Command::charge(StationId{s}, r.energy_pct[o]);
      yielded_.push_back(o);
      ++stats_.yields;
    }
  }
}

void EnergySufficiencyFilter::filter(const Scenario& scenario, const PathPlanner& planner,
                                     const WorldState& world, std::span<Command> commands) {
  const RobotColumns& r = world.robots;
  ENDURE_ASSERT(commands.size() == r.size(), "one command per robot");
  yielded_.clear();
  yield_pads(scenario, planner, world, commands);
  booked_waits(scenario, world, wait_iterations_);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!r.alive[i] || leaves_robot_booked(world, i, commands[i])) continue;
    const Task& task = r.task[i];
    const bool booked = task.kind == Task::Kind::kCharge && task.station.valid() &&
                        world.stations[task.station.index()].in_service;
    // A yielding occupant gives its pad up on purpose; it books again from the next iteration.
    if (std::find(yielded_.begin(), yielded_.end(), i) != yielded_.end()) continue;
    const RobotParamsDef& p = scenario.robot(i);
    // Its own booking does not delay it.
    double own_hold =
        booked ? booked_hold_iterations(scenario, i, owed_iterations(scenario, world, i)) : 0.0;
    if (!std::isfinite(own_hold)) own_hold = 0.0;
    if (booked) wait_iterations_[task.station.index()] -= own_hold;
    const SafestStation safest = safest_station(scenario, planner, i, r.pose[i].position(),
                                                r.energy_pct[i], wait_iterations_);
    if (booked) wait_iterations_[task.station.index()] += own_hold;
    if (!safest.station.valid() || safest.slack_pct >= sufficiency_margin_pct(scenario, i))
      continue;
    if (booked) {
      // It keeps its booking; a charge that was about to end runs on to a full battery.
      const double target =
          task.charge_to_pct > r.energy_pct[i] &&
                  !charge_ends_on_pad(world, i, task.charge_to_pct, p.battery_capacity_pct)
              ? task.charge_to_pct
              : p.battery_capacity_pct;
      commands[i] = Command::charge(task.station, target);
      ++stats_.kept_booking;
      continue;
    }
    commands[i] = Command::charge(safest.station, p.battery_capacity_pct);
    const double net = net_charge_pct(p);
    const double owed =
        net > 0.0 ? std::max(0.0, p.battery_capacity_pct - r.energy_pct[i]) / net : kInfinity;
    wait_iterations_[safest.station.index()] += booked_hold_iterations(scenario, i, owed);
    ++stats_.sent_to_charge;
  }
}

}  // namespace endure
