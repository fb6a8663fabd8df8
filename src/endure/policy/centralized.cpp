// Design note. The centralized planner reads the whole world (it is the reference for what
// distribution costs), but decides with the energy-aware policy's own rules, so the two differ
// only in knowledge and in how tasks are matched:
//   (1) per alive robot, Algorithm 1 (plan_recharge) on exact inputs: alive robots, stations in
//       service, free stations, its rank by energy, and the charging still owed at each station;
//   (2) the idle robots without a charge order (and robots whose treasure became unaffordable)
//       get an optimal assignment to the free treasures on U_ij over feasible pairs. Weights are
//       U_ij plus a shift larger than any spread of totals, so the assignment (the Hungarian
//       method's, solved on the feasible pairs only: max_weight_assignment_sparse) first keeps the
//       most robots busy (as energy-aware does: any feasible task beats idling, even one of
//       negative utility) and then maximises total utility;
//   (3) deadlocks (paper Sec. 2.3) by energy-aware's rule on the true poses: two moving robots
//       closer than deadlock_distance_m for deadlock_time_s, neither of which moved
//       deadlock_distance_m in that time; the one without right of way steps aside for
//       escape_time_s;
//   (4) the station schedule on the true bookings: the energy-sufficiency rule
//       (safety/energy_sufficiency.hpp) over the commands of (1)-(3), so that no robot is left
//       unable to reach a station with E_min and a robot waiting in danger gets the pad. This
//       is what energy-aware's give-way, yield and stranded-load rules approximate from records.
#include "endure/policy/centralized.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/energy/energy.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/deadlock_rules.hpp"
#include "endure/policy/hungarian.hpp"
#include "endure/policy/station_rules.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"

namespace endure {

namespace {

// A task leaves room for one more robot to book ahead of it at the station while it works: one
// capped pad hold at the robot's idle drain. Without it the schedule sent robots to charge
// while they carried a load, and the load was dropped.
double booking_headroom_pct(const Scenario& scenario, std::size_t i) {
  return booked_hold_iterations(scenario, i, std::numeric_limits<double>::infinity()) *
         scenario.robot(i).static_drain_pct;
}

}  // namespace

CentralizedPolicy::CentralizedPolicy(const Model& model, std::uint64_t seed)
    : tracks_(model.scenario().robot_count()),
      near_(model.scenario().robot_count()),
      options_(model.scenario().robot_count()),
      close_since_(model.scenario().robot_count()),
      planned_charge_(model.scenario().robot_count(), 0) {
  const std::vector<EnergyEstimates> seeds =
      seed_estimates_for_team(model.scenario(), model.planner());
  for (std::size_t i = 0; i < tracks_.size(); ++i) tracks_[i].estimates = seeds[i];
  noise_.reserve(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    noise_.emplace_back(seed, RngPurpose::kDeadlockNoise, i);
}

void CentralizedPolicy::part_deadlocks(const PolicyView& view, std::vector<Command>& commands) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const std::int64_t now = view.world.iteration;
  const auto hold_iterations =
      static_cast<std::int64_t>(std::ceil(def.policy.deadlock_time_s / def.dt_s));
  detections_.clear();
  anchor_m_.resize(r.size());
  anchor_iteration_.resize(r.size(), -1);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec2 p = r.pose[i].position();
    if (anchor_iteration_[i] < 0 || distance(p, anchor_m_[i]) >= def.policy.deadlock_distance_m)
      anchor_m_[i] = p, anchor_iteration_[i] = now;
  }
  const auto stuck = [&](std::size_t k) { return now - anchor_iteration_[k] >= hold_iterations; };
  std::vector<std::pair<std::int32_t, std::int64_t>> near;
  for (std::size_t i = 0; i < r.size(); ++i) {
    std::vector<std::pair<std::int32_t, std::int64_t>>& close = close_since_[i];
    if (!def.policy.deadlock_avoidance || !r.alive[i] || !is_moving(r.state[i]) ||
        commands[i].kind != Command::Kind::kKeep) {
      close.clear();
      continue;
    }
    const Vec2 p = r.pose[i].position();
    near.clear();
    bool escaped = false;
    // Every robot within the deadlock distance is within the communication range too when the
    // range is the longer (the whole world is read either way; this only finds them fast).
    const auto check = [&](std::size_t k) {
      if (escaped || k == i || !r.alive[k] || !is_moving(r.state[k]) ||
          distance(p, r.pose[k].position()) >= def.policy.deadlock_distance_m)
        return;
      const auto k32 = static_cast<std::int32_t>(k);
      const auto before =
          std::find_if(close.begin(), close.end(), [&](const auto& c) { return c.first == k32; });
      const std::int64_t since = before != close.end() ? before->second : now;
      near.emplace_back(k32, since);
      // Two robots that kept close while both made way (side by side) are not deadlocked.
      if (now - since < hold_iterations || !stuck(i) || !stuck(k)) return;
      detections_.emplace_back(std::min(static_cast<std::int32_t>(i), k32),
                               std::max(static_cast<std::int32_t>(i), k32));
      escaped = true;
      if (!right_of_way(r.state[k], r.energy_pct[k], k, r.state[i], r.energy_pct[i], i)) return;
      const double escape_s = def.policy.escape_time_s;
      const double reach_m = cruise_speed_mps(view.scenario, i) * escape_s;
      const double noise =
          noise_[i].uniform(-def.policy.deadlock_noise_rad, def.policy.deadlock_noise_rad);
      const Vec2 away = p - r.pose[k].position();
      commands[i] =
          Command::escape(sidestep_goal(p, std::atan2(away.y, away.x), noise, reach_m, def.arena),
                          static_cast<std::int64_t>(std::ceil(escape_s / def.dt_s)));
    };
    if (def.comms.comm_range_m >= def.policy.deadlock_distance_m) {
      for (const std::int32_t k : view.graph.neighbors_of(i)) check(static_cast<std::size_t>(k));
    } else {
      for (std::size_t k = 0; k < r.size(); ++k) check(k);
    }
    if (escaped)
      close.clear();
    else
      std::swap(close, near);
  }
  deadlocks_.observe(view, detections_);
}

bool CentralizedPolicy::feasible(std::size_t i, TreasureId j) const {
  const std::vector<std::int32_t>& near = near_[i];
  const auto it = std::lower_bound(near.begin(), near.end(), static_cast<std::int32_t>(j.index()));
  return it != near.end() && *it == static_cast<std::int32_t>(j.index()) &&
         options_[i][static_cast<std::size_t>(it - near.begin())].feasible;
}

void CentralizedPolicy::update_estimates(const PolicyView& view, std::size_t i) {
  // Running estimates from each robot's completed tasks and charges, as each energy-aware agent
  // keeps its own (Algorithm 1's avg task energy and time, avg recharge time).
  const RobotColumns& r = view.world.robots;
  tracks_[i].observe(r.task[i].kind, r.state[i], r.energy_pct[i], view.world.iteration);
}

void CentralizedPolicy::gather_team_state(const PolicyView& view) {
  const RobotColumns& r = view.world.robots;
  TeamState& t = team_;
  t.alive_robots = 0;
  t.by_energy.clear();
  t.bound.assign(view.world.stations.size(), {});
  t.hold_iterations.assign(view.world.stations.size(), 0.0);
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (!r.alive[k]) continue;
    ++t.alive_robots;
    if (r.task[k].kind != Task::Kind::kCharge) {
      t.by_energy.emplace_back(r.energy_pct[k], k);
      continue;
    }
    if (!r.task[k].station.valid()) continue;
    const RobotParamsDef& pk = view.scenario.robot(k);
    const double net = pk.charge_pct - pk.static_drain_pct;
    if (!(net > 0.0)) continue;
    const std::size_t s = r.task[k].station.index();
    // The schedule's yield rule caps how long a booking holds the pad, so a newcomer waits out
    // the capped holds (booked_hold_iterations), not every charge owed in full.
    const double owed = std::max(0.0, r.task[k].charge_to_pct - r.energy_pct[k]) / net;
    const double hold = booked_hold_iterations(view.scenario, k, owed);
    t.bound[s].emplace_back(k, hold);
    t.hold_iterations[s] += hold;
  }
  std::sort(t.by_energy.begin(), t.by_energy.end());
  // Residents of each station, as energy-aware's home station counts them from records.
  t.residents.assign(view.world.stations.size(), 0.0);
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (!r.alive[k]) continue;
    view.scenario.stations_within(r.pose[k].position(), kResidentRadiusM, near_stations_);
    for (const std::int32_t s : near_stations_)
      if (resides_at(view, k, static_cast<std::size_t>(s)))
        t.residents[static_cast<std::size_t>(s)] += 1.0;
    const StationId bound = r.task[k].kind == Task::Kind::kCharge ? r.task[k].station : StationId{};
    if (bound.valid() && std::find(near_stations_.begin(), near_stations_.end(), bound.value) ==
                             near_stations_.end())
      t.residents[bound.index()] += 1.0;
  }
  t.stations = 0;
  t.free_stations = 0;
  const std::vector<std::uint8_t> free = free_stations(view.world);
  for (std::size_t s = 0; s < view.world.stations.size(); ++s) {
    if (!view.world.stations[s].in_service) continue;
    ++t.stations;
    t.free_stations += free[s];
  }
}

bool CentralizedPolicy::resides_at(const PolicyView& view, std::size_t k, std::size_t s) const {
  const RobotColumns& r = view.world.robots;
  const Vec2 pad = view.scenario.def().sites.stations[s].position_m;
  return (r.task[k].kind == Task::Kind::kCharge && r.task[k].station == StationId{s}) ||
         distance(r.pose[k].position(), pad) < kResidentRadiusM;
}

StationId CentralizedPolicy::home_station(const PolicyView& view, std::size_t i) const {
  // Only the stations within straight-line reach of its energy above E_min can qualify.
  const RobotColumns& r = view.world.robots;
  const Vec2 p = r.pose[i].position();
  const double spare_pct = r.energy_pct[i] - view.scenario.def().policy.min_energy_pct;
  view.scenario.stations_within(p, energy_reach_m(view.scenario, i, spare_pct), near_stations_);
  const auto in_service = [&](std::size_t s) { return view.world.stations[s].in_service; };
  const auto residents = [&](std::size_t s) {
    return team_.residents[s] - (resides_at(view, i, s) ? 1.0 : 0.0);
  };
  return endure::home_station(view.scenario, view.planner, i, p, r.energy_pct[i], near_stations_,
                              nearest_station(view.scenario, p), in_service, residents);
}

void CentralizedPolicy::give_way_en_route(const PolicyView& view, std::size_t i,
                                          std::vector<Command>& commands) {
  const RobotColumns& r = view.world.robots;
  const StationId s = r.task[i].station;
  if (!planned_charge_[i] || !view.scenario.def().policy.recharge_planner || !s.valid() ||
      r.state[i] != RobotState::kGoToCharger ||
      view.world.stations[s.index()].occupant == RobotId{i})
    return;
  const auto& bound = team_.bound[s.index()];
  const bool lower_bound_there = std::any_of(bound.begin(), bound.end(), [&](const auto& b) {
    return b.first != i && gives_way_to(r.energy_pct[i], i, r.energy_pct[b.first], b.first);
  });
  if (!lower_bound_there) return;
  RechargeInputs in = recharge_inputs(view, i);
  score_treasures(view, i, in);
  in.any_feasible_task = best_option(options_[i]) >= 0;
  if (plan_recharge(in).forced) return;
  commands[i] = Command::release();  // parks from the next iteration
  planned_charge_[i] = 0;
  ++turned_back_;
}

double CentralizedPolicy::queue_wait(std::size_t i, StationId s) const {
  // By the true queues: the pad holds of every other robot bound for the station, summed in
  // robot order.
  const std::vector<std::pair<std::size_t, double>>& bound = team_.bound[s.index()];
  const bool mine =
      std::any_of(bound.begin(), bound.end(), [&](const auto& b) { return b.first == i; });
  if (!mine) return team_.hold_iterations[s.index()];
  double wait = 0.0;
  for (const auto& [k, iterations] : bound)
    if (k != i) wait += iterations;
  return wait;
}

StationChoice CentralizedPolicy::best_station(const PolicyView& view, std::size_t i) const {
  const Vec2 p = view.world.robots.pose[i].position();
  const auto wait = [&](StationId s) { return queue_wait(i, s); };
  const auto usable = [&](StationId s) { return view.world.stations[s.index()].in_service; };
  // A station costs at least the energy to drive to it in a straight line, so only those within
  // reach of the nearest station's cost can beat it; they are tried in index order, as all are.
  const StationId nearest = view.scenario.nearest_station(p);
  if (!usable(nearest)) return cheapest_station(view.scenario, view.planner, i, p, wait, usable);
  const std::int32_t only = nearest.value;
  const StationChoice first = cheapest_station(view.scenario, view.planner, i, p, wait, usable,
                                               std::span<const std::int32_t>(&only, 1));
  const double bound_pct =
      first.travel_pct + first.wait_iterations * view.scenario.robot(i).static_drain_pct;
  view.scenario.stations_within(p, energy_reach_m(view.scenario, i, bound_pct), near_stations_);
  return cheapest_station(view.scenario, view.planner, i, p, wait, usable, near_stations_);
}

RechargeInputs CentralizedPolicy::recharge_inputs(const PolicyView& view, std::size_t i) const {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const RobotParamsDef& params = view.scenario.robot(i);
  RechargeInputs in;
  in.energy_pct = r.energy_pct[i];
  in.capacity_pct = params.battery_capacity_pct;
  in.min_energy_pct = def.policy.min_energy_pct;
  in.arrival_reserve_pct = def.policy.arrival_reserve_pct;
  in.alive_robots = team_.alive_robots;
  // Robots without a charge task below i by (energy, index).
  const auto& by_energy = team_.by_energy;
  in.rank = std::lower_bound(by_energy.begin(), by_energy.end(), std::pair{in.energy_pct, i}) -
            by_energy.begin();
  in.stations = team_.stations;
  in.free_stations = team_.free_stations;
  const StationChoice station = best_station(view, i);
  in.to_station_pct = station.travel_pct;
  in.estimates = tracks_[i].estimates;
  // As energy-aware: plan for the longer of the true queue and the robot's place in the
  // recharge plan (episode k waits k recharges).
  const RechargeDecision plan = plan_recharge(in);
  const double planned_wait = def.policy.recharge_planner ? static_cast<double>(plan.episode) *
                                                                in.estimates.avg_recharge_iterations
                                                          : 0.0;
  in.wait_pct = std::max(station.wait_iterations, planned_wait) * params.static_drain_pct;
  return in;
}

void CentralizedPolicy::maybe_recharge(const PolicyView& view, std::size_t i,
                                       const RechargeInputs& base, std::vector<Command>& commands) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  if (r.carrying[i].valid() || r.task[i].kind == Task::Kind::kCharge ||
      r.state[i] == RobotState::kEscapingDeadlock)
    return;
  RechargeInputs in = base;
  const bool heading_to_treasure = r.task[i].kind == Task::Kind::kTreasure;
  in.any_feasible_task =
      heading_to_treasure ? feasible(i, r.task[i].treasure) : best_option(options_[i]) >= 0;
  RechargeDecision d;
  if (def.policy.recharge_planner) {
    d = plan_recharge(in);
    if (heading_to_treasure && !d.forced) d.charge_now = false;  // turn back only when it must
  } else {
    // The same ablation as energy-aware: fixed threshold, charge to full.
    d.forced = !in.any_feasible_task;
    d.charge_now =
        d.forced || (!heading_to_treasure && in.energy_pct < def.policy.greedy_low_battery_pct);
    d.charge_to_pct = view.scenario.robot(i).battery_capacity_pct;
  }
  const auto park = [&] {
    if (r.task[i].kind == Task::Kind::kNone && r.detour[i] != Detour::kPark)
      commands[i] = Command::park(
          park_position(view.scenario, home_station(view, i), i % kParkSpotsPerStation));
  };
  if (d.park) return park();
  if (!d.charge_now) return;
  // A planned (not forced) charge only goes to a station nobody else is bound to.
  const StationChoice station = best_station(view, i);
  if (!station.station.valid()) return park();
  if (!d.forced && station.wait_iterations > 0.0) return park();
  commands[i] = Command::charge(station.station, std::max(d.charge_to_pct, in.energy_pct));
  planned_charge_[i] = d.forced ? 0 : 1;
  (d.forced ? forced_recharges_ : planned_recharges_) += 1;
}

void CentralizedPolicy::assign_treasures(const PolicyView& view,
                                         const std::vector<std::size_t>& pool,
                                         std::vector<Command>& commands) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const std::size_t sites = def.sites.treasures.size();
  // Free treasures: on offer and claimed by no robot outside the pool.
  std::vector<std::uint8_t> in_pool(r.size(), 0);
  for (std::size_t i : pool) in_pool[i] = 1;
  std::vector<std::uint8_t> claimed(sites, 0);
  for (std::size_t k = 0; k < r.size(); ++k)
    if (!in_pool[k] && r.task[k].kind == Task::Kind::kTreasure && !r.carrying[k].valid())
      claimed[r.task[k].treasure.index()] = 1;
  std::vector<std::size_t> free;
  std::vector<std::int64_t> column(sites, -1);
  for (std::size_t j = 0; j < sites; ++j) {
    if (!view.world.treasures[j].available || claimed[j]) continue;
    column[j] = static_cast<std::int64_t>(free.size());
    free.push_back(j);
  }
  // The feasible pairs only (each robot's options are the sites within its energy reach): the
  // sparse solver gives the dense Hungarian method's assignment on them.
  SparseCandidates pairs;
  pairs.cols = free.size();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t a = 0; a < pool.size(); ++a) {
    for (const TreasureOption& o : options_[pool[a]]) {
      const std::int64_t b = column[o.treasure.index()];
      if (!o.feasible || b < 0) continue;
      pairs.add(static_cast<std::size_t>(b), o.utility);
      lo = std::min(lo, o.utility);
      hi = std::max(hi, o.utility);
    }
    pairs.end_row();
  }
  if (lo <= hi) {
    // One more busy robot must outweigh any gain in utility among the others.
    const double shift = (hi - lo) * static_cast<double>(pool.size()) + 1.0 - lo;
    for (double& w : pairs.weights) w += shift;
  }
  const std::vector<std::int64_t> match = max_weight_assignment_sparse(pairs);
  ++assignments_solved_;
  for (std::size_t a = 0; a < pool.size(); ++a) {
    const std::size_t i = pool[a];
    const bool heading = r.task[i].kind == Task::Kind::kTreasure;
    if (match[a] >= 0) {
      const TreasureId j{free[static_cast<std::size_t>(match[a])]};
      if (!(heading && r.task[i].treasure == j)) commands[i] = Command::fetch(j);
    } else if (heading) {
      commands[i] = Command::release();  // its treasure is no longer affordable
    }
  }
}

void CentralizedPolicy::score_treasures(const PolicyView& view, std::size_t i,
                                        const RechargeInputs& in) {
  // Only the sites within energy reach can be feasible (energy_reach_m), so only those are
  // scored.
  const RobotColumns& r = view.world.robots;
  const Vec2 p = r.pose[i].position();
  view.scenario.treasures_within(p, energy_reach_m(view.scenario, i, r.energy_pct[i]), near_[i]);
  evaluate_treasure_list(view.scenario, view.planner, i, p, r.energy_pct[i],
                         in.wait_pct + booking_headroom_pct(view.scenario, i), near_[i],
                         options_[i]);
}

void CentralizedPolicy::score_own_treasure(const PolicyView& view, std::size_t i,
                                           const RechargeInputs& in) {
  // The same option score_treasures() gives the site, by the same within-reach test as the
  // site grid's (squared distance against the squared reach).
  const RobotColumns& r = view.world.robots;
  const Vec2 p = r.pose[i].position();
  const std::size_t j = r.task[i].treasure.index();
  const Vec2 d = view.scenario.def().sites.treasures[j].position_m - p;
  const double reach_m = energy_reach_m(view.scenario, i, r.energy_pct[i]);
  near_[i].clear();
  if (d.x * d.x + d.y * d.y <= reach_m * reach_m) near_[i].push_back(static_cast<std::int32_t>(j));
  evaluate_treasure_list(view.scenario, view.planner, i, p, r.energy_pct[i],
                         in.wait_pct + booking_headroom_pct(view.scenario, i), near_[i],
                         options_[i]);
}

void CentralizedPolicy::decide(const PolicyView& view, std::vector<Command>& commands) {
  const RobotColumns& r = view.world.robots;
  const std::size_t n = r.size();
  gather_team_state(view);
  std::vector<std::size_t> pool;
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.alive[i]) continue;
    update_estimates(view, i);
    const Task& task = r.task[i];
    if (task.kind != Task::Kind::kCharge) planned_charge_[i] = 0;
    if (task.kind == Task::Kind::kCharge) give_way_en_route(view, i, commands);
    // A robot carrying, bound for a station or escaping neither takes a task nor plans a charge
    // (maybe_recharge() passes it by), so nothing is scored for it.
    if (r.carrying[i].valid() || task.kind == Task::Kind::kCharge ||
        r.state[i] == RobotState::kEscapingDeadlock)
      continue;
    const RechargeInputs in = recharge_inputs(view, i);
    // A robot on its way to a treasure needs that one option (is it still affordable?); an idle
    // one, or one whose treasure is no longer affordable, all of them.
    const bool heading = task.kind == Task::Kind::kTreasure;
    if (heading) score_own_treasure(view, i, in);
    if (!heading) score_treasures(view, i, in);
    maybe_recharge(view, i, in, commands);
    if (commands[i].kind == Command::Kind::kCharge) continue;
    const bool unaffordable = heading && !feasible(i, task.treasure);
    if (unaffordable) score_treasures(view, i, in);
    if (!heading || unaffordable) pool.push_back(i);
  }
  if (!pool.empty()) assign_treasures(view, pool, commands);
  part_deadlocks(view, commands);
  schedule_.filter(view.scenario, view.planner, view.world, commands);
}

PolicyCounters CentralizedPolicy::counters() const {
  return {{"assignments_solved", static_cast<double>(assignments_solved_)},
          {"planned_recharges", static_cast<double>(planned_recharges_)},
          {"forced_recharges", static_cast<double>(forced_recharges_)},
          {"turned_back", static_cast<double>(turned_back_)},
          {"deadlocks_detected", static_cast<double>(deadlocks_.detected())},
          {"deadlocks_resolved", static_cast<double>(deadlocks_.resolved())},
          {"station_yields", static_cast<double>(schedule_.stats().yields)},
          {"schedule_overrides", static_cast<double>(schedule_.stats().overrides())}};
}

}  // namespace endure
