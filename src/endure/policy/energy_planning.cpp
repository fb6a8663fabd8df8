// The pure planning functions of the paper's policy: treasure utility and feasibility (eqs. 1-2),
// station choice, Algorithm 1's recharge plan and its running estimates. Their nearest-first
// variants are in energy_planning_nearest.cpp.
#include "endure/policy/energy_planning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "endure/energy/energy.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/energy_planning_internal.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"

namespace endure {

using energy_planning_detail::evaluate_treasure;
using energy_planning_detail::station_cost;

namespace {

// Energy from p to the nearest station, by planned path.
double to_nearest_station_pct(const Scenario& scenario, const PathPlanner& planner,
                              std::size_t robot, Vec2 p, bool carrying) {
  const ScenarioDef& def = scenario.def();
  double best_m = std::numeric_limits<double>::infinity();
  for (const StationDef& s : def.sites.stations)
    best_m = std::min(best_m, planner.path_length_m(p, s.position_m));
  if (!std::isfinite(best_m)) return std::numeric_limits<double>::infinity();
  return travel_energy_pct(scenario.robot(robot), best_m, cruise_speed_mps(scenario, robot),
                           def.dt_s, carrying);
}

}  // namespace

namespace energy_planning_detail {

TreasureOption evaluate_treasure(const Scenario& scenario, const PathPlanner& planner,
                                 std::size_t robot, Vec2 position, double energy_pct,
                                 double extra_reserve_pct, std::size_t j) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& params = scenario.robot(robot);
  const double speed = cruise_speed_mps(scenario, robot);
  // Without obstacles the legs that do not depend on the robot's position are the straight
  // lines Scenario measured once (path_length_m is then the same distance()).
  const bool straight = !planner.has_obstacles();
  const TreasureDef& t = def.sites.treasures[j];
  const std::size_t bin_index = scenario.treasure_bin(j).index();
  const Vec2 bin = def.sites.bins[bin_index].position_m;
  const double reach_m = planner.path_length_m(position, t.position_m);
  const double carry_m =
      straight ? scenario.treasure_carry_m(j) : planner.path_length_m(t.position_m, bin);
  TreasureOption o;
  o.treasure = TreasureId{j};
  o.tau_pct = travel_energy_pct(params, reach_m, speed, def.dt_s, false);
  o.carry_pct = travel_energy_pct(params, carry_m, speed, def.dt_s, true);
  o.reserve_pct = straight ? travel_energy_pct(params, scenario.bin_to_station_m(bin_index), speed,
                                               def.dt_s, false)
                           : to_nearest_station_pct(scenario, planner, robot, bin, false);
  o.utility = scenario.value_weight_pct(robot) * t.value - (o.tau_pct + o.carry_pct);
  o.task_iterations = travel_iterations(reach_m + carry_m, speed, def.dt_s);
  // At or below E_min a robot takes no task (paper Sec. 3); above it, a task must leave the
  // way to a station, the arrival reserve and the expected wait there.
  o.feasible = std::isfinite(o.utility) && energy_pct > def.policy.min_energy_pct &&
               energy_pct >= o.tau_pct + o.carry_pct + o.reserve_pct +
                                 def.policy.arrival_reserve_pct + extra_reserve_pct;
  return o;
}

}  // namespace energy_planning_detail

void evaluate_treasures(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                        Vec2 position, double energy_pct, double extra_reserve_pct,
                        std::vector<TreasureOption>& out) {
  out.resize(scenario.def().sites.treasures.size());
  for (std::size_t j = 0; j < out.size(); ++j)
    out[j] =
        evaluate_treasure(scenario, planner, robot, position, energy_pct, extra_reserve_pct, j);
}

void evaluate_treasure_list(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                            Vec2 position, double energy_pct, double extra_reserve_pct,
                            std::span<const std::int32_t> treasures,
                            std::vector<TreasureOption>& out) {
  out.resize(treasures.size());
  for (std::size_t m = 0; m < treasures.size(); ++m)
    out[m] = evaluate_treasure(scenario, planner, robot, position, energy_pct, extra_reserve_pct,
                               static_cast<std::size_t>(treasures[m]));
}

SiteUtilityBound site_utility_bound(const Scenario& scenario) {
  const ScenarioDef& def = scenario.def();
  SiteUtilityBound b;
  b.max_value = -std::numeric_limits<double>::infinity();
  b.min_carry_m = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < def.sites.treasures.size(); ++j) {
    b.max_value = std::max(b.max_value, def.sites.treasures[j].value);
    b.min_carry_m = std::min(b.min_carry_m, scenario.treasure_carry_m(j));
  }
  if (def.sites.treasures.empty()) b.min_carry_m = 0.0;
  return b;
}

double energy_reach_m(const Scenario& scenario, std::size_t robot, double energy_pct) {
  // travel_energy_pct is linear in the distance: (alpha / (v dt) + beta) per metre.
  const RobotParamsDef& params = scenario.robot(robot);
  const double per_m =
      params.static_drain_pct / (cruise_speed_mps(scenario, robot) * scenario.def().dt_s) +
      params.move_drain_pct_per_m;
  if (!(per_m > 0.0)) return std::numeric_limits<double>::infinity();
  // Widened by a relative 1e-9 and 1 nm so rounding never drops a site just within reach.
  return std::max(0.0, energy_pct) / per_m * (1.0 + 1e-9) + 1e-9;
}

namespace energy_planning_detail {

std::pair<StationChoice, double> station_cost(
    const Scenario& scenario, const PathPlanner& planner, const RobotParamsDef& params,
    double speed, Vec2 position, StationId id,
    const std::function<double(StationId)>& wait_iterations) {
  const ScenarioDef& def = scenario.def();
  const double path_m = planner.path_length_m(position, def.sites.stations[id.index()].position_m);
  const double wait = wait_iterations(id);
  const double travel_pct = travel_energy_pct(params, path_m, speed, def.dt_s, false);
  return {StationChoice{id, travel_pct, wait}, travel_pct + wait * params.static_drain_pct};
}

}  // namespace energy_planning_detail

StationChoice cheapest_station(const Scenario& scenario, const PathPlanner& planner,
                               std::size_t robot, Vec2 position,
                               const std::function<double(StationId)>& wait_iterations,
                               const std::function<bool(StationId)>& usable,
                               std::span<const std::int32_t> candidates) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& params = scenario.robot(robot);
  const double speed = cruise_speed_mps(scenario, robot);
  StationChoice best;
  double best_cost = std::numeric_limits<double>::infinity();
  const std::size_t count = candidates.empty() ? def.sites.stations.size() : candidates.size();
  for (std::size_t m = 0; m < count; ++m) {
    const std::size_t s = candidates.empty() ? m : static_cast<std::size_t>(candidates[m]);
    const StationId id{s};
    if (usable && !usable(id)) continue;
    const auto [choice, cost] =
        station_cost(scenario, planner, params, speed, position, id, wait_iterations);
    if (cost < best_cost) best_cost = cost, best = choice;
  }
  return best;
}

std::int64_t best_option(const std::vector<TreasureOption>& options,
                         const std::vector<std::uint8_t>& allowed) {
  std::int64_t best = -1;
  for (std::size_t j = 0; j < options.size(); ++j) {
    if (!options[j].feasible || (!allowed.empty() && !allowed[j])) continue;
    if (best < 0 || options[j].utility > options[static_cast<std::size_t>(best)].utility)
      best = static_cast<std::int64_t>(j);
  }
  return best;
}

void EnergyEstimates::add_task(double energy_pct, double iterations) {
  // Running means; the model seed counts as one observation so early tasks do not swing it.
  const auto n = static_cast<double>(tasks + 1);
  avg_task_energy_pct += (energy_pct - avg_task_energy_pct) / (n + 1.0);
  avg_task_iterations += (iterations - avg_task_iterations) / (n + 1.0);
  ++tasks;
}

void EnergyEstimates::add_recharge(double iterations) {
  const auto n = static_cast<double>(recharges + 1);
  avg_recharge_iterations += (iterations - avg_recharge_iterations) / (n + 1.0);
  ++recharges;
}

void EstimateTracker::observe(Task::Kind task, RobotState state, double energy_pct,
                              std::int64_t now) {
  if (task == Task::Kind::kTreasure && task_start_iteration < 0) {
    task_start_iteration = now;
    task_start_energy_pct = energy_pct;
  } else if (task != Task::Kind::kTreasure && task_start_iteration >= 0) {
    // Only a delivery completes a task; a released claim does not.
    if (last_state == RobotState::kGoToBin || last_state == RobotState::kEscapingDeadlock)
      estimates.add_task(task_start_energy_pct - energy_pct,
                         static_cast<double>(now - task_start_iteration));
    task_start_iteration = -1;
  }
  if (state == RobotState::kCharging && last_state != RobotState::kCharging)
    charge_start_iteration = now;
  if (state != RobotState::kCharging && last_state == RobotState::kCharging &&
      charge_start_iteration >= 0)
    estimates.add_recharge(static_cast<double>(now - charge_start_iteration));
  last_state = state;
}

EnergyEstimates seed_estimates(const Scenario& scenario, const PathPlanner& planner,
                               std::size_t robot) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& params = scenario.robot(robot);
  const double speed = cruise_speed_mps(scenario, robot);
  EnergyEstimates e;
  double energy = 0.0, iterations = 0.0;
  std::size_t trips = 0;
  for (const BinDef& from : def.sites.bins) {
    for (std::size_t j = 0; j < def.sites.treasures.size(); ++j) {
      const TreasureDef& t = def.sites.treasures[j];
      const Vec2 bin = def.sites.bins[scenario.treasure_bin(j).index()].position_m;
      const double reach_m = planner.path_length_m(from.position_m, t.position_m);
      const double carry_m = planner.path_length_m(t.position_m, bin);
      energy += travel_energy_pct(params, reach_m, speed, def.dt_s, false) +
                travel_energy_pct(params, carry_m, speed, def.dt_s, true);
      iterations += travel_iterations(reach_m + carry_m, speed, def.dt_s);
      ++trips;
    }
  }
  if (trips > 0) {
    e.avg_task_energy_pct = energy / static_cast<double>(trips);
    e.avg_task_iterations = std::max(1.0, iterations / static_cast<double>(trips));
  }
  const double net_gain = params.charge_pct - params.static_drain_pct;
  e.avg_recharge_iterations =
      net_gain > 0.0 ? (params.battery_capacity_pct - def.policy.min_energy_pct) / net_gain : 1.0;
  return e;
}

RechargeDecision plan_recharge(const RechargeInputs& in) {
  RechargeDecision d;
  const std::int64_t stations = std::max<std::int64_t>(1, in.stations);
  const std::int64_t episodes =
      (std::max<std::int64_t>(1, in.alive_robots) + stations - 1) / stations;
  const double ratio = std::max(1.0, std::ceil(in.estimates.avg_recharge_iterations /
                                               std::max(1.0, in.estimates.avg_task_iterations)));
  d.episode_energy_pct = ratio * in.estimates.avg_task_energy_pct;
  d.episode = in.rank < in.free_stations ? 0 : 1 + (in.rank - in.free_stations) / stations;
  d.predicted_pct = in.energy_pct - static_cast<double>(d.episode) * d.episode_energy_pct;
  d.charge_to_pct =
      std::min(in.capacity_pct, in.min_energy_pct + in.to_station_pct +
                                    static_cast<double>(episodes) * d.episode_energy_pct);
  // No task fits any more: charge now if its turn has come (episode 0: a station is free for
  // it, so waiting would waste the station), else park until the last safe moment, when
  // waiting longer would leave too little to reach a station and wait there. E_min always
  // sends a robot to charge (paper Sec. 3).
  const double must_leave_pct =
      in.to_station_pct + in.arrival_reserve_pct + in.wait_pct + kParkMarginPct;
  d.forced = in.energy_pct <= in.min_energy_pct ||
             (!in.any_feasible_task && in.energy_pct <= must_leave_pct);
  d.charge_now = d.forced || (!in.any_feasible_task && d.episode == 0 &&
                              in.energy_pct < in.capacity_pct - kParkMarginPct);
  d.park = !d.charge_now && !in.any_feasible_task;
  return d;
}

std::vector<EnergyEstimates> seed_estimates_for_team(const Scenario& scenario,
                                                     const PathPlanner& planner) {
  std::vector<EnergyEstimates> out;
  std::vector<std::size_t> computed;  // robots whose parameter set was computed
  for (std::size_t i = 0; i < scenario.robot_count(); ++i) {
    const auto it = std::find_if(computed.begin(), computed.end(), [&](std::size_t k) {
      return scenario.robot(k) == scenario.robot(i);
    });
    if (it != computed.end()) {
      out.push_back(out[*it]);
    } else {
      computed.push_back(i);
      out.push_back(seed_estimates(scenario, planner, i));
    }
  }
  return out;
}

}  // namespace endure
