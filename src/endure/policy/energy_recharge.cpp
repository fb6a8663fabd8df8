// The energy-aware agent's recharge advisor: where and when to charge (Algorithm 1 on what the
// robot knows), the queues it expects from its records, where to park, when to give a pad up.
// Station service status comes from the stations' own report (AgentView::stations_in_service);
// who else is bound for a station only from records.
#include "endure/policy/energy_aware.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/comms/comm_graph.hpp"
#include "endure/energy/energy.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/station_rules.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

namespace {

// Scratch of expected_waits() and recharge_inputs() (no allocation per call; one thread-local
// lookup per call, not per access).
std::vector<StationWait>& station_wait_scratch() {
  thread_local std::vector<StationWait> scratch;
  return scratch;
}
// A charging robot this much fuller than one waiting for its pad gives the pad up.
constexpr double kHogMarginPct = 40.0;

std::vector<std::int32_t>& station_busy_scratch() {
  thread_local std::vector<std::int32_t> scratch;
  return scratch;
}

// The wait of station s in `waits` (0 if no record is bound for it).
double wait_at(const std::vector<StationWait>& waits, StationId s) {
  for (const StationWait& w : waits)
    if (static_cast<std::size_t>(w.station) == s.index()) return w.wait_iterations;
  return 0.0;
}

}  // namespace

const std::vector<StationWait>& EnergyAwareAgent::expected_waits(const AgentView& view) const {
  // Per station, the time until every robot known to be bound for it has charged: what a
  // newcomer would wait. One pass over its robot's records, each adding to its station's sum
  // (in record order, so the sums are the same as station by station); only the stations some
  // record is bound for are listed (the others wait 0).
  // A robot that hears nobody counts its stale records too, less the time since they were
  // written: a charge lasts hundreds of iterations, so a queue heard of before it was cut off is
  // still mostly there, and a robot alone would otherwise see every queue empty. While it hears
  // others it counts fresh records only: stale ones there (robots in another component, which
  // may have left the station) would make it avoid stations that are free.
  const std::int64_t now = view.iteration;
  std::vector<StationWait>& station_wait = station_wait_scratch();
  station_wait.clear();
  bool hears_anyone = false;
  for_each_other(book_, self_, [&](std::size_t, const RobotRecord& rec) {
    hears_anyone = hears_anyone || is_fresh(rec, now);
  });
  for_each_other(book_, self_, [&](std::size_t k, const RobotRecord& rec) {
    if (rec.stamp < 0 || (hears_anyone && !is_fresh(rec, now))) return;
    if (!rec.station.valid() || rec.state == RobotState::kDead) return;
    if (!plans_with(view, rec.station)) return;
    const double age_iterations = static_cast<double>(now - rec.stamp);
    const RobotParamsDef& p = view.scenario.robot(k);
    const double net = p.charge_pct - p.static_drain_pct;
    // A robot still driving there arrives with less than it has now.
    double arrival_pct = rec.energy_pct;
    if (rec.state == RobotState::kGoToCharger) {
      const double path_m = view.planner.path_length_m(
          rec.position_m, view.scenario.def().sites.stations[rec.station.index()].position_m);
      arrival_pct -= travel_energy_pct(p, path_m, cruise_speed_mps(view.scenario, k),
                                       view.scenario.def().dt_s, false);
    }
    if (net <= 0.0) return;
    const auto s = static_cast<std::int32_t>(rec.station.index());
    auto at = std::find_if(station_wait.begin(), station_wait.end(),
                           [&](const StationWait& w) { return w.station == s; });
    if (at == station_wait.end()) at = station_wait.insert(at, StationWait{s, 0.0});
    at->wait_iterations +=
        std::max(0.0, (rec.charge_to_pct - std::max(0.0, arrival_pct)) / net - age_iterations);
  });
  return station_wait;
}

StationChoice EnergyAwareAgent::best_station(const AgentView& view) const {
  // By what its robot knows of the queues. Stations out of service are known to all (they
  // report it, docs/paper-map.md): none is chosen while out.
  // The stations it plans with are searched nearest first (all of them without a record horizon,
  // those within reach with one), or its one fallback station.
  const bool planner = view.scenario.def().policy.recharge_planner;
  const std::vector<StationWait>* waits = planner ? &expected_waits(view) : nullptr;
  const auto wait = [&](StationId s) { return waits ? wait_at(*waits, s) : 0.0; };
  const auto usable = [&](StationId s) { return view.stations_in_service[s.index()] != 0; };
  const Vec2 p = view.own.pose.position();
  if (station_fallback_)
    return cheapest_station(view.scenario, view.planner, self_, p, wait, usable,
                            std::span<const std::int32_t>(&fallback_station_, 1));
  return cheapest_station_nearest_first(
      view.scenario, view.planner, self_, p, wait, usable,
      plan_all_stations_ ? std::numeric_limits<double>::infinity() : reach_m_);
}

StationId EnergyAwareAgent::home_station(const AgentView& view) const {
  // Residents by its records: robots believed alive bound for the station or near its pad.
  const ScenarioDef& def = view.scenario.def();
  const Vec2 p = view.own.pose.position();
  const auto in_service = [&](std::size_t s) { return view.stations_in_service[s] != 0; };
  const auto residents = [&](std::size_t s) {
    const Vec2 pad = def.sites.stations[s].position_m;
    double n = 0.0;
    for_each_other(book_, self_, [&](std::size_t, const RobotRecord& rec) {
      if (is_believed_alive(rec) &&
          (rec.station == StationId{s} || distance(rec.position_m, pad) < kResidentRadiusM))
        n += 1.0;
    });
    return n;
  };
  return endure::home_station(view.scenario, view.planner, self_, p, view.own.energy_pct,
                              planned_stations(view), nearest_station(view.scenario, p), in_service,
                              residents);
}

Vec2 EnergyAwareAgent::park_spot(const AgentView& view, StationId s) const {
  // A robot that has just charged leaves the pad to park while the next robot is called to it
  // from its waiting slot. Slots and spots lie on arcs only 15 degrees apart, so the spot picked
  // by id alone could lie on the called robot's way in: the two met head-on, the barrier held
  // both nearly still, and the called robot ran dry 0.2 m from the pad (the queue test). So it
  // takes the spot whose bearing from the pad is farthest from every robot it knows to be bound
  // for that station (ties, and with none bound: the spot of its id). Parking away rather than
  // holding still for the caller to pass: the pad is the caller's goal, so a robot waiting on it
  // would block it for good. Parked and leaving robots are idle, outside deadlock detection.
  const ScenarioDef& def = view.scenario.def();
  const Vec2 pad = def.sites.stations[s.index()].position_m;
  const std::int64_t now = view.iteration;
  const auto bearing = [&](Vec2 q) { return std::atan2(q.y - pad.y, q.x - pad.x); };
  const auto apart_rad = [](double a, double b) {
    return std::abs(std::remainder(a - b, 2.0 * kPi));
  };
  std::size_t best = self_ % kParkSpotsPerStation;
  double best_clearance = -1.0;
  for (std::size_t n = 0; n < kParkSpotsPerStation; ++n) {
    const std::size_t k_spot = (self_ + n) % kParkSpotsPerStation;
    const double spot = bearing(park_position(view.scenario, s, k_spot));
    double clearance = kPi;
    for_each_other(book_, self_, [&](std::size_t, const RobotRecord& rec) {
      if (is_fresh(rec, now) && rec.station == s && rec.state != RobotState::kDead &&
          rec.state != RobotState::kCharging)
        clearance = std::min(clearance, apart_rad(spot, bearing(rec.position_m)));
    });
    if (clearance > best_clearance) best_clearance = clearance, best = k_spot;
  }
  return park_position(view.scenario, s, best);
}

RechargeInputs EnergyAwareAgent::recharge_inputs(const AgentView& view) const {
  const ScenarioDef& def = view.scenario.def();
  const std::int64_t now = view.iteration;
  const RobotParamsDef& params = view.scenario.robot(self_);
  RechargeInputs in;
  in.energy_pct = view.own.energy_pct;
  in.capacity_pct = params.battery_capacity_pct;
  in.min_energy_pct = def.policy.min_energy_pct;
  in.arrival_reserve_pct = def.policy.arrival_reserve_pct;
  in.stations = 0;      // in service
  in.alive_robots = 1;  // itself
  in.rank = 0;
  // A station is busy if another robot, by a fresh record, is bound for it.
  std::vector<std::int32_t>& station_busy = station_busy_scratch();
  station_busy.clear();
  for_each_other(book_, self_, [&](std::size_t k, const RobotRecord& rec) {
    if (rec.station.valid() && is_fresh(rec, now) && plans_with(view, rec.station))
      station_busy.push_back(static_cast<std::int32_t>(rec.station.index()));
    if (!is_believed_alive(rec)) return;
    ++in.alive_robots;
    if (!rec.station.valid() &&
        (rec.energy_pct < in.energy_pct || (rec.energy_pct == in.energy_pct && k < self_)))
      ++in.rank;
  });
  in.stations = static_cast<std::int64_t>(planned_in_service(view));
  // Free: in service and no fresh record bound for it.
  std::sort(station_busy.begin(), station_busy.end());
  station_busy.erase(std::unique(station_busy.begin(), station_busy.end()), station_busy.end());
  in.free_stations = in.stations;
  for (const std::int32_t s : station_busy)
    if (view.stations_in_service[static_cast<std::size_t>(s)]) --in.free_stations;
  const StationChoice station = station_;  // best_station(view), asked at the start
  in.to_station_pct = station.travel_pct;
  const double queue_wait = station.wait_iterations;
  in.estimates = tracker_.estimates;
  // The wait to plan for: the queue it knows of, or its place in the recharge plan (episode k
  // waits k recharges), whichever is longer.
  const RechargeDecision plan = plan_recharge(in);
  const double planned_wait =
      def.policy.recharge_planner
          ? static_cast<double>(plan.episode) * tracker_.estimates.avg_recharge_iterations
          : 0.0;
  in.wait_pct = std::max(queue_wait, planned_wait) * params.static_drain_pct;
  return in;
}

void EnergyAwareAgent::maybe_recharge(const AgentView& view, Command& command) {
  const ScenarioDef& def = view.scenario.def();
  if (view.own.state == RobotState::kEscapingDeadlock) return;
  if (view.own.task.kind == Task::Kind::kCharge) return give_way_en_route(view, command);
  if (view.own.carrying.valid()) return abandon_if_stranded(view, command);
  const RobotParamsDef& params = view.scenario.robot(self_);
  RechargeInputs in = recharge_;  // gathered this iteration by start_iteration()
  const bool heading_to_treasure = view.own.task.kind == Task::Kind::kTreasure;
  in.any_feasible_task =
      heading_to_treasure ? feasible(view.own.task.treasure) : on_duty_ && sites_.any_feasible();

  RechargeDecision d;
  if (def.policy.recharge_planner) {
    d = plan_recharge(in);
    // A robot already on its way to a treasure only turns back when it must.
    if (heading_to_treasure && !d.forced) d.charge_now = false;
  } else {
    // Ablation: fixed threshold, charge to full (no planning, no station awareness).
    d.forced = !in.any_feasible_task;
    d.charge_now =
        d.forced || (!heading_to_treasure && in.energy_pct < def.policy.greedy_low_battery_pct);
    d.charge_to_pct = params.battery_capacity_pct;
  }
  // Parking: beside the station with the fewest robots around it among those it can afford to
  // reach (so stations share the team's charging), on a spot clear of robots bound for it.
  const auto park = [&] {
    if (view.own.task.kind != Task::Kind::kNone || view.own.detour == Detour::kPark) return;
    command = Command::park(park_spot(view, home_station(view)));
  };
  if (d.park) return park();
  if (!d.charge_now) return;

  // The station that costs least to reach and wait at. A planned (not forced) charge only
  // goes where nobody else is bound: that free station is why its turn came; else it parks.
  const StationChoice station = station_;       // best_station(view), asked at the start
  if (!station.station.valid()) return park();  // every station out of service
  if (!d.forced && station.wait_iterations > 0.0) return park();
  const StationId best = station.station;
  command = Command::charge(best, std::max(d.charge_to_pct, in.energy_pct));
  claim_ = TreasureId{};
  claim_utility_ = 0.0;
  planned_charge_ = !d.forced;
  (d.forced ? forced_recharges_ : planned_recharges_) += 1;
}

void EnergyAwareAgent::give_way_en_route(const AgentView& view, Command& command) {
  // Never more robots heading to a station than it can serve (Algorithm 1): a robot on its way
  // to a planned charge turns back to park when it learns that a robot with less energy (ties:
  // lower id) is bound for the same station, unless it can no longer afford to wait. Robots
  // that set out in the same iteration, before hearing one another, sort themselves out so.
  const StationId s = view.own.task.station;
  if (!planned_charge_ || !view.scenario.def().policy.recharge_planner || !s.valid() ||
      view.own.state != RobotState::kGoToCharger || view.own.holds_pad)
    return;
  const std::int64_t now = view.iteration;
  bool lower_bound_there = false;
  for_each_other(book_, self_, [&](std::size_t k, const RobotRecord& rec) {
    lower_bound_there = lower_bound_there ||
                        (is_fresh(rec, now) && rec.station == s && rec.state != RobotState::kDead &&
                         gives_way_to(view.own.energy_pct, self_, rec.energy_pct, k));
  });
  if (!lower_bound_there) return;
  if (!options_scored_) score_options(view);
  RechargeInputs in = recharge_;
  in.any_feasible_task = sites_.any_feasible();
  if (plan_recharge(in).forced) return;
  command = Command::release();  // parks from the next iteration
  planned_charge_ = false;
  ++turned_back_;
}

void EnergyAwareAgent::abandon_if_stranded(const AgentView& view, Command& command) {
  // A loaded robot slowed down (a crowd at the bin, an escape) may no longer afford the rest
  // of its trip. At the last moment it can still reach a station, it drops the load.
  const ScenarioDef& def = view.scenario.def();
  const RobotParamsDef& params = view.scenario.robot(self_);
  const double finish_pct = finish_delivery_pct(view, self_);
  const StationChoice station = station_;  // best_station(view), asked at the start
  if (!station.station.valid()) return;    // every station out of service: keep the load
  const double must_leave_pct = station.travel_pct + def.policy.arrival_reserve_pct +
                                station.wait_iterations * params.static_drain_pct + kParkMarginPct;
  if (view.own.energy_pct >= finish_pct || view.own.energy_pct > must_leave_pct) return;
  command = Command::charge(station.station, params.battery_capacity_pct);
  planned_charge_ = false;
  ++forced_recharges_;
}

void EnergyAwareAgent::yield_station(const AgentView& view, Command& command) {
  // Charge only as much as needed: a charging robot stops early when a robot waiting for its
  // station would otherwise run dry before the pad frees (it has at least E_min itself).
  const ScenarioDef& def = view.scenario.def();
  if (view.own.state != RobotState::kCharging || !def.policy.recharge_planner) return;
  const Task& task = view.own.task;
  const RobotParamsDef& mine = view.scenario.robot(self_);
  const double net = mine.charge_pct - mine.static_drain_pct;
  if (net <= 0.0) return;
  const double remaining_iterations = std::max(0.0, task.charge_to_pct - view.own.energy_pct) / net;
  const std::int64_t now = view.iteration;
  const Vec2 pad = def.sites.stations[task.station.index()].position_m;
  for (const HeardRecord& e : book_.records()) {
    const auto k = static_cast<std::size_t>(e.about);
    const RobotRecord& rec = e.record;
    if (k == self_ || !is_fresh(rec, now) || rec.station != task.station ||
        rec.state != RobotState::kWaitForCharger)
      continue;
    // Critical: it could not wait out this charge and the swap, then drive from its slot to the
    // pad, and still arrive with the reserve. The drive is measured from where it waits: a
    // fixed allowance (60 iterations) missed that a slot 0.45 m out is 90 iterations away at
    // cruise, and at the paper's per-iteration rates the called robot arrived dry.
    // It yields only if it is clearly better off than the waiting robot.
    const RobotParamsDef& theirs = view.scenario.robot(k);
    const double drive_m = view.planner.path_length_m(rec.position_m, pad);
    const double drive_pct =
        travel_energy_pct(theirs, drive_m, cruise_speed_mps(view.scenario, k), def.dt_s, false);
    const double left_iterations =
        (rec.energy_pct - def.policy.arrival_reserve_pct - drive_pct) / theirs.static_drain_pct;
    const bool critical = left_iterations < remaining_iterations + kPadClearIterations;
    const bool hogging = view.own.energy_pct > rec.energy_pct + kHogMarginPct;
    if ((critical && view.own.energy_pct > rec.energy_pct + 10.0) || hogging) {
      command = Command::charge(task.station, view.own.energy_pct);
      ++yields_;
      return;
    }
  }
}

}  // namespace endure
