// Design note. The policy object only hosts the robots' agents and the message network; every
// decision of robot i reads robot i's own columns of the world (its own state), the immutable
// scenario (the static map) and books_[i].known(*) (what reached it over the graph), never
// another robot's columns. The world view is used beyond that only to count metrics
// (deadlocks resolved), which robots cannot know and which change no decision.
//
// An iteration: (1) each agent updates its estimates and runs the recharging planner on what it
// knew at the end of the last iteration; (2) each agent publishes its record, then
// `rounds_per_iteration` exchange rounds run, and between rounds every bidding agent re-bids on
// what it has heard (the auction: the highest (utility, -id) per treasure wins, losers exclude
// it and bid again; with nothing heard a robot assigns itself); (3) agents turn their standing
// claims into commands, detect deadlocks and keep connectivity.
#include "endure/policy/energy_aware.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/comms/comm_graph.hpp"
#include "endure/energy/energy.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

namespace {

// States in which a robot drives toward a goal. Waiting robots move up their queue too, so
// they count: two robots swapping places at a station deadlock like any other pair.
bool is_moving(RobotState s) {
  return s == RobotState::kGoToTreasure || s == RobotState::kGoToBin ||
         s == RobotState::kGoToCharger || s == RobotState::kReconnecting ||
         s == RobotState::kWaitForCharger;
}

// Who goes first when two robots block each other: a robot driving to a station (it can least
// afford a delay) before one on any other errand, which goes before one waiting at a slot (it
// has nowhere to be); then the one with less energy; then the lower id. True if a goes first.
bool right_of_way(RobotState state_a, double energy_a, std::size_t id_a, RobotState state_b,
                  double energy_b, std::size_t id_b) {
  const auto rank = [](RobotState s) {
    return s == RobotState::kGoToCharger ? 0 : s == RobotState::kWaitForCharger ? 2 : 1;
  };
  if (rank(state_a) != rank(state_b)) return rank(state_a) < rank(state_b);
  return energy_a < energy_b || (energy_a == energy_b && id_a < id_b);
}

// (utility, lower id) order of bids: true if bid a beats bid b.
bool beats(double utility_a, std::size_t id_a, double utility_b, std::size_t id_b) {
  return utility_a > utility_b || (utility_a == utility_b && id_a < id_b);
}

bool is_fresh(const RobotRecord& rec, std::int64_t now) {
  return rec.stamp >= 0 && now - rec.stamp <= kStaleRecordIterations;
}

bool is_believed_alive(const RobotRecord& rec) {
  return rec.stamp >= 0 && rec.state != RobotState::kDead && rec.energy_pct > 0.0;
}

Vec2 clamp_to_arena(Vec2 p, const ArenaDef& arena, double margin_m) {
  return {std::clamp(p.x, arena.x_min_m + margin_m, arena.x_max_m - margin_m),
          std::clamp(p.y, arena.y_min_m + margin_m, arena.y_max_m - margin_m)};
}

// Escape goals keep this far (m) from the arena walls.
constexpr double kEscapeWallMarginM = 0.15;

// The point `reach_m` from p at heading `heading_rad`, kept inside the arena.
Vec2 escape_goal(Vec2 p, double heading_rad, double reach_m, const ArenaDef& arena) {
  return clamp_to_arena(p + reach_m * Vec2{std::cos(heading_rad), std::sin(heading_rad)}, arena,
                        kEscapeWallMarginM);
}

// A step aside: perpendicular to the line from the other robot (at heading `away_rad` from it),
// plus `noise_rad`, on whichever side the walls cut short less (ties: the left).
Vec2 sidestep_goal(Vec2 p, double away_rad, double noise_rad, double reach_m,
                   const ArenaDef& arena) {
  const Vec2 left = escape_goal(p, away_rad + 0.5 * kPi + noise_rad, reach_m, arena);
  const Vec2 right = escape_goal(p, away_rad - 0.5 * kPi + noise_rad, reach_m, arena);
  return norm_sq(right - p) > norm_sq(left - p) ? right : left;
}

}  // namespace

EnergyAwarePolicy::EnergyAwarePolicy(const Model& model, std::uint64_t seed)
    : network_(model.scenario().robot_count(), model.def().comms, seed) {
  const std::size_t n = model.scenario().robot_count();
  const std::vector<EnergyEstimates> seeds =
      seed_estimates_for_team(model.scenario(), model.planner());
  agents_.reserve(n);
  books_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) books_.emplace_back(i);
  for (std::size_t i = 0; i < n; ++i)
    agents_.emplace_back(Rng(seed, RngPurpose::kDeadlockNoise, i));
  for (std::size_t i = 0; i < n; ++i) agents_[i].estimates = seeds[i];
}

bool EnergyAwarePolicy::fresh(std::size_t i, std::size_t k, std::int64_t now) const {
  return is_fresh(books_[i].known(k), now);
}

std::int64_t EnergyAwarePolicy::option_slot(const Agent& a, TreasureId j) {
  const auto it =
      std::lower_bound(a.options.begin(), a.options.end(), j,
                       [](const TreasureOption& o, TreasureId t) { return o.treasure < t; });
  return it != a.options.end() && it->treasure == j ? it - a.options.begin() : -1;
}

bool EnergyAwarePolicy::feasible(const Agent& a, TreasureId j) {
  const std::int64_t m = option_slot(a, j);
  return m >= 0 && a.options[static_cast<std::size_t>(m)].feasible;
}

std::size_t EnergyAwarePolicy::station_count(const PolicyView& view, const Agent& a) {
  return a.stations.empty() ? view.scenario.def().sites.stations.size() : a.stations.size();
}

std::size_t EnergyAwarePolicy::station_at(const Agent& a, std::size_t m) {
  return a.stations.empty() ? m : static_cast<std::size_t>(a.stations[m]);
}

std::int64_t EnergyAwarePolicy::station_slot(const Agent& a, StationId s) {
  if (a.stations.empty()) return static_cast<std::int64_t>(s.index());
  const auto id = static_cast<std::int32_t>(s.index());
  const auto it = std::lower_bound(a.stations.begin(), a.stations.end(), id);
  return it != a.stations.end() && *it == id ? it - a.stations.begin() : -1;
}

RobotRecord EnergyAwarePolicy::own_record(const PolicyView& view, std::size_t i) const {
  const RobotColumns& r = view.world.robots;
  const Agent& a = agents_[i];
  RobotRecord rec;
  rec.stamp = view.world.iteration;
  rec.position_m = r.pose[i].position();
  rec.energy_pct = r.energy_pct[i];
  rec.state = r.state[i];
  rec.claim = a.claim;
  rec.bid_utility = a.claim_utility;
  if (r.task[i].kind == Task::Kind::kCharge) {
    rec.station = r.task[i].station;
    rec.charge_to_pct = r.task[i].charge_to_pct;
  }
  return rec;
}

const std::vector<double>& EnergyAwarePolicy::expected_waits(const PolicyView& view,
                                                             std::size_t i) const {
  // Per station, the time until every robot known to be bound for it has charged: what a
  // newcomer would wait. One pass over robot i's records, each adding to its station's sum
  // (in record order, so the sums are the same as station by station).
  // A robot that hears nobody counts its stale records too, less the time since they were
  // written: a charge lasts hundreds of iterations, so a queue heard of before it was cut off is
  // still mostly there, and a robot alone would otherwise see every queue empty. While it hears
  // others it counts fresh records only: stale ones there (robots in another component, which
  // may have left the station) would make it avoid stations that are free.
  const std::int64_t now = view.world.iteration;
  const Agent& a = agents_[i];
  station_wait_.assign(station_count(view, a), 0.0);
  bool hears_anyone = false;
  for_each_other(books_[i], i, [&](std::size_t, const RobotRecord& rec) {
    hears_anyone = hears_anyone || is_fresh(rec, now);
  });
  for_each_other(books_[i], i, [&](std::size_t k, const RobotRecord& rec) {
    if (rec.stamp < 0 || (hears_anyone && !is_fresh(rec, now))) return;
    if (!rec.station.valid() || rec.state == RobotState::kDead) return;
    const std::int64_t slot = station_slot(a, rec.station);
    if (slot < 0) return;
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
    if (net > 0.0)
      station_wait_[static_cast<std::size_t>(slot)] +=
          std::max(0.0, (rec.charge_to_pct - std::max(0.0, arrival_pct)) / net - age_iterations);
  });
  return station_wait_;
}

StationChoice EnergyAwarePolicy::best_station(const PolicyView& view, std::size_t i) const {
  // By what robot i knows of the queues. Stations out of service are known to all (they
  // report it, docs/paper-map.md): none is chosen while out.
  const bool planner = view.scenario.def().policy.recharge_planner;
  const std::vector<double>* waits = planner ? &expected_waits(view, i) : nullptr;
  const Agent& a = agents_[i];
  return cheapest_station(
      view.scenario, view.planner, i, view.world.robots.pose[i].position(),
      [&](StationId s) {
        return waits ? (*waits)[static_cast<std::size_t>(station_slot(a, s))] : 0.0;
      },
      [&](StationId s) { return view.world.stations[s.index()].in_service; }, a.stations);
}

StationId EnergyAwarePolicy::home_station(const PolicyView& view, std::size_t i) const {
  const ScenarioDef& def = view.scenario.def();
  const RobotParamsDef& params = view.scenario.robot(i);
  const Vec2 p = view.world.robots.pose[i].position();
  const double speed = cruise_speed_mps(view.scenario, i);
  StationId best = nearest_station(view.scenario, p);
  double best_score = std::numeric_limits<double>::infinity();
  const Agent& a = agents_[i];
  for (std::size_t m = 0; m < station_count(view, a); ++m) {
    const std::size_t s = station_at(a, m);
    if (!view.world.stations[s].in_service) continue;
    const Vec2 pad = def.sites.stations[s].position_m;
    const double travel_pct =
        travel_energy_pct(params, view.planner.path_length_m(p, pad), speed, def.dt_s, false);
    if (travel_pct + def.policy.min_energy_pct > view.world.robots.energy_pct[i]) continue;
    double residents = 0.0;
    for_each_other(books_[i], i, [&](std::size_t, const RobotRecord& rec) {
      if (is_believed_alive(rec) &&
          (rec.station == StationId{s} || distance(rec.position_m, pad) < kResidentRadiusM))
        residents += 1.0;
    });
    // A resident costs about one charge of waiting (20% of static drain at the paper's rates);
    // travel is paid once.
    const double score = residents * 20.0 + travel_pct;
    if (score < best_score) best_score = score, best = StationId{s};
  }
  return best;
}

Vec2 EnergyAwarePolicy::park_spot(const PolicyView& view, std::size_t i, StationId s) const {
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
  const std::int64_t now = view.world.iteration;
  const auto bearing = [&](Vec2 q) { return std::atan2(q.y - pad.y, q.x - pad.x); };
  const auto apart_rad = [](double a, double b) {
    return std::abs(std::remainder(a - b, 2.0 * kPi));
  };
  std::size_t best = i % kParkSpotsPerStation;
  double best_clearance = -1.0;
  for (std::size_t n = 0; n < kParkSpotsPerStation; ++n) {
    const std::size_t k_spot = (i + n) % kParkSpotsPerStation;
    const double spot = bearing(park_position(view.scenario, s, k_spot));
    double clearance = kPi;
    for_each_other(books_[i], i, [&](std::size_t, const RobotRecord& rec) {
      if (is_fresh(rec, now) && rec.station == s && rec.state != RobotState::kDead &&
          rec.state != RobotState::kCharging)
        clearance = std::min(clearance, apart_rad(spot, bearing(rec.position_m)));
    });
    if (clearance > best_clearance) best_clearance = clearance, best = k_spot;
  }
  return park_position(view.scenario, s, best);
}

RechargeInputs EnergyAwarePolicy::recharge_inputs(const PolicyView& view, std::size_t i) const {
  const RobotColumns& r = view.world.robots;
  const ScenarioDef& def = view.scenario.def();
  const std::int64_t now = view.world.iteration;
  const Agent& a = agents_[i];
  const RobotParamsDef& params = view.scenario.robot(i);
  RechargeInputs in;
  in.energy_pct = r.energy_pct[i];
  in.capacity_pct = params.battery_capacity_pct;
  in.min_energy_pct = def.policy.min_energy_pct;
  in.arrival_reserve_pct = def.policy.arrival_reserve_pct;
  in.stations = 0;      // in service
  in.alive_robots = 1;  // itself
  in.rank = 0;
  // A station is busy if another robot, by a fresh record, is bound for it.
  station_busy_.assign(station_count(view, a), 0);
  for_each_other(books_[i], i, [&](std::size_t k, const RobotRecord& rec) {
    const std::int64_t slot = rec.station.valid() ? station_slot(a, rec.station) : -1;
    if (is_fresh(rec, now) && slot >= 0) station_busy_[static_cast<std::size_t>(slot)] = 1;
    if (!is_believed_alive(rec)) return;
    ++in.alive_robots;
    if (!rec.station.valid() &&
        (rec.energy_pct < in.energy_pct || (rec.energy_pct == in.energy_pct && k < i)))
      ++in.rank;
  });
  in.free_stations = 0;
  for (std::size_t m = 0; m < station_count(view, a); ++m) {
    if (!view.world.stations[station_at(a, m)].in_service) continue;
    ++in.stations;
    in.free_stations += station_busy_[m] ? 0 : 1;
  }
  const StationChoice station = best_station(view, i);
  in.to_station_pct = station.travel_pct;
  const double queue_wait = station.wait_iterations;
  in.estimates = a.estimates;
  // The wait to plan for: the queue it knows of, or its place in the recharge plan (episode k
  // waits k recharges), whichever is longer.
  const RechargeDecision plan = plan_recharge(in);
  const double planned_wait = def.policy.recharge_planner ? static_cast<double>(plan.episode) *
                                                                a.estimates.avg_recharge_iterations
                                                          : 0.0;
  in.wait_pct = std::max(queue_wait, planned_wait) * params.static_drain_pct;
  return in;
}

void EnergyAwarePolicy::start_iteration(const PolicyView& view, std::size_t i) {
  const RobotColumns& r = view.world.robots;
  const std::int64_t now = view.world.iteration;
  Agent& a = agents_[i];
  // Running estimates from the robot's own completed tasks and charges (Algorithm 1 inputs).
  a.observe(r.task[i].kind, r.state[i], r.energy_pct[i], now);

  // Whether it takes part in this iteration's auction is settled at its start.
  a.bidding = is_bidding(view, i);
  if (!a.bidding) {
    a.claim = TreasureId{};
    a.claim_utility = 0.0;
  }
  // Sites out of energy reach cannot be fetched (their options would be infeasible), so only
  // those within reach are scored. With a record horizon the agent also plans only with the
  // stations within reach (the nearest one if none is): the robots it hears are near too.
  const Vec2 p = r.pose[i].position();
  const double reach_m = energy_reach_m(view.scenario, i, r.energy_pct[i]);
  if (view.scenario.def().comms.record_horizon_hops > 0) {
    view.scenario.stations_within(p, reach_m, a.stations);
    if (a.stations.empty())
      a.stations.push_back(static_cast<std::int32_t>(view.scenario.nearest_station(p).index()));
  }
  a.recharge = recharge_inputs(view, i);
  a.wait_pct = a.recharge.wait_pct;
  // A loaded robot and one with a charge task neither bid nor plan a charge from the options:
  // they are scored for them only if needed (give_way_en_route), with the same inputs.
  a.options.clear();
  a.options_scored = false;
  if (!r.carrying[i].valid() && r.task[i].kind != Task::Kind::kCharge) score_options(view, i);
}

void EnergyAwarePolicy::score_options(const PolicyView& view, std::size_t i) {
  const RobotColumns& r = view.world.robots;
  Agent& a = agents_[i];
  const Vec2 p = r.pose[i].position();
  view.scenario.treasures_within(p, energy_reach_m(view.scenario, i, r.energy_pct[i]),
                                 a.treasures_near);
  evaluate_treasure_list(view.scenario, view.planner, i, p, r.energy_pct[i], a.wait_pct,
                         a.treasures_near, a.options);
  // Only feasible options are kept: an infeasible one is never bid on, and a claim on it is
  // dropped as one on a site out of reach is (option_slot -1), so the auction is unchanged while
  // every pass over the options reads a fraction of them.
  std::erase_if(a.options, [](const TreasureOption& o) { return !o.feasible; });
  a.options_scored = true;
}

void EnergyAwarePolicy::maybe_recharge(const PolicyView& view, std::size_t i,
                                       std::vector<Command>& commands) {
  const RobotColumns& r = view.world.robots;
  const ScenarioDef& def = view.scenario.def();
  Agent& a = agents_[i];
  if (r.state[i] == RobotState::kEscapingDeadlock) return;
  if (r.task[i].kind == Task::Kind::kCharge) return give_way_en_route(view, i, commands);
  if (r.carrying[i].valid()) return abandon_if_stranded(view, i, commands);
  const RobotParamsDef& params = view.scenario.robot(i);
  RechargeInputs in = a.recharge;  // gathered this iteration by start_iteration()
  const bool heading_to_treasure = r.task[i].kind == Task::Kind::kTreasure;
  in.any_feasible_task =
      heading_to_treasure ? feasible(a, r.task[i].treasure) : best_option(a.options) >= 0;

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
    if (r.task[i].kind != Task::Kind::kNone || r.detour[i] == Detour::kPark) return;
    commands[i] = Command::park(park_spot(view, i, home_station(view, i)));
  };
  if (d.park) return park();
  if (!d.charge_now) return;

  // The station that costs least to reach and wait at. A planned (not forced) charge only
  // goes where nobody else is bound: that free station is why its turn came; else it parks.
  const StationChoice station = best_station(view, i);
  if (!station.station.valid()) return park();  // every station out of service
  if (!d.forced && station.wait_iterations > 0.0) return park();
  const StationId best = station.station;
  commands[i] = Command::charge(best, std::max(d.charge_to_pct, in.energy_pct));
  a.claim = TreasureId{};
  a.claim_utility = 0.0;
  a.planned_charge = !d.forced;
  (d.forced ? forced_recharges_ : planned_recharges_) += 1;
}

void EnergyAwarePolicy::give_way_en_route(const PolicyView& view, std::size_t i,
                                          std::vector<Command>& commands) {
  // Never more robots heading to a station than it can serve (Algorithm 1): a robot on its way
  // to a planned charge turns back to park when it learns that a robot with less energy (ties:
  // lower id) is bound for the same station, unless it can no longer afford to wait. Robots
  // that set out in the same iteration, before hearing one another, sort themselves out so.
  const RobotColumns& r = view.world.robots;
  Agent& a = agents_[i];
  const StationId s = r.task[i].station;
  if (!a.planned_charge || !view.scenario.def().policy.recharge_planner || !s.valid() ||
      r.state[i] != RobotState::kGoToCharger ||
      view.world.stations[s.index()].occupant == RobotId{i})
    return;
  const std::int64_t now = view.world.iteration;
  bool lower_bound_there = false;
  for_each_other(books_[i], i, [&](std::size_t k, const RobotRecord& rec) {
    lower_bound_there =
        lower_bound_there ||
        (is_fresh(rec, now) && rec.station == s && rec.state != RobotState::kDead &&
         (rec.energy_pct < r.energy_pct[i] || (rec.energy_pct == r.energy_pct[i] && k < i)));
  });
  if (!lower_bound_there) return;
  if (!a.options_scored) score_options(view, i);
  RechargeInputs in = a.recharge;
  in.any_feasible_task = best_option(a.options) >= 0;
  if (plan_recharge(in).forced) return;
  commands[i] = Command::release();  // parks from the next iteration
  a.planned_charge = false;
  ++turned_back_;
}

void EnergyAwarePolicy::abandon_if_stranded(const PolicyView& view, std::size_t i,
                                            std::vector<Command>& commands) {
  // A loaded robot slowed down (a crowd at the bin, an escape) may no longer afford the rest
  // of its trip. At the last moment it can still reach a station, it drops the load.
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const RobotParamsDef& params = view.scenario.robot(i);
  const Vec2 p = r.pose[i].position();
  const Vec2 bin = def.sites.bins[r.bin[i].index()].position_m;
  const double speed = cruise_speed_mps(view.scenario, i);
  const StationId after = nearest_station(view.scenario, bin);
  const double finish_pct =
      travel_energy_pct(params, view.planner.path_length_m(p, bin), speed, def.dt_s, true) +
      travel_energy_pct(
          params, view.planner.path_length_m(bin, def.sites.stations[after.index()].position_m),
          speed, def.dt_s, false) +
      def.policy.arrival_reserve_pct;
  const StationChoice station = best_station(view, i);
  if (!station.station.valid()) return;  // every station out of service: keep the load
  const double must_leave_pct = station.travel_pct + def.policy.arrival_reserve_pct +
                                station.wait_iterations * params.static_drain_pct + kParkMarginPct;
  if (r.energy_pct[i] >= finish_pct || r.energy_pct[i] > must_leave_pct) return;
  commands[i] = Command::charge(station.station, params.battery_capacity_pct);
  agents_[i].planned_charge = false;
  ++forced_recharges_;
}

void EnergyAwarePolicy::yield_station(const PolicyView& view, std::size_t i,
                                      std::vector<Command>& commands) {
  // Charge only as much as needed: a charging robot stops early when a robot waiting for its
  // station would otherwise run dry before the pad frees (it has at least E_min itself).
  const RobotColumns& r = view.world.robots;
  const ScenarioDef& def = view.scenario.def();
  if (r.state[i] != RobotState::kCharging || !def.policy.recharge_planner) return;
  const Task& task = r.task[i];
  const RobotParamsDef& mine = view.scenario.robot(i);
  const double net = mine.charge_pct - mine.static_drain_pct;
  if (net <= 0.0) return;
  const double remaining_iterations = std::max(0.0, task.charge_to_pct - r.energy_pct[i]) / net;
  const std::int64_t now = view.world.iteration;
  const Vec2 pad = def.sites.stations[task.station.index()].position_m;
  for (const HeardRecord& e : books_[i].records()) {
    const auto k = static_cast<std::size_t>(e.about);
    const RobotRecord& rec = e.record;
    if (k == i || !is_fresh(rec, now) || rec.station != task.station ||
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
    if (critical && r.energy_pct[i] > rec.energy_pct + 10.0) {
      commands[i] = Command::charge(task.station, r.energy_pct[i]);
      ++yields_;
      return;
    }
  }
}

std::int32_t EnergyAwarePolicy::closest_unheard(const PolicyView& view, std::size_t i) const {
  // Cut off: a robot it believes alive (and has not given up on) has not been heard lately.
  // While it still hears others, only a lost neighbour counts: one last heard within comm range
  // of where it is now. Paper Sec. 2.4 drives to "the previously-closest robot", assumed still
  // within one comm radius of its last position. Chasing a robot across the arena while
  // connected to the rest (with the paper's 1 m range, one charging at the far station) costs
  // about a tenth of the team's time on the paper scenario.
  // Heard by no one, it goes after the closest robot wherever that was last heard.
  const std::int64_t now = view.world.iteration;
  const Vec2 p = view.world.robots.pose[i].position();
  const Agent& a = agents_[i];
  const double range_m = view.scenario.def().comms.comm_range_m;
  bool hears_anyone = false;
  std::int32_t closest = -1;
  double closest_m = std::numeric_limits<double>::infinity();
  for_each_other(books_[i], i, [&](std::size_t k, const RobotRecord& rec) {
    if (is_fresh(rec, now)) {
      hears_anyone = true;
      return;
    }
    if (!is_believed_alive(rec) ||
        std::binary_search(a.lost.begin(), a.lost.end(), static_cast<std::int32_t>(k)))
      return;
    const double d = distance(p, rec.position_m);
    if (d < closest_m) closest = static_cast<std::int32_t>(k), closest_m = d;
  });
  return hears_anyone && closest_m > range_m ? -1 : closest;
}

bool EnergyAwarePolicy::is_bidding(const PolicyView& view, std::size_t i) const {
  // Bidders: robots heading to a treasure, and idle ones; with connectivity maintenance an idle
  // robot that is cut off reconnects first (paper Sec. 2.4) and bids once it hears the others.
  const RobotColumns& r = view.world.robots;
  if (r.carrying[i].valid()) return false;
  if (r.task[i].kind == Task::Kind::kTreasure) return true;
  if (r.task[i].kind != Task::Kind::kNone || r.detour[i] == Detour::kReconnect) return false;
  return !view.scenario.def().policy.connectivity_maintenance || closest_unheard(view, i) < 0;
}

bool EnergyAwarePolicy::auction_step(const PolicyView& view, std::size_t i) {
  const std::int64_t now = view.world.iteration;
  Agent& a = agents_[i];
  if (!a.bidding) return false;
  const std::size_t treasures = a.options.size();
  std::vector<std::uint8_t>& allowed = a.allowed;
  allowed.assign(treasures, 1);
  bool heard_anyone = false;
  for_each_other(books_[i], i, [&](std::size_t k, const RobotRecord& rec) {
    if (!is_fresh(rec, now)) return;
    heard_anyone = true;
    if (!rec.claim.valid() || rec.state == RobotState::kDead) return;
    const std::int64_t m = option_slot(a, rec.claim);  // out of reach: not competing for it
    if (m >= 0 && beats(rec.bid_utility, k, a.options[static_cast<std::size_t>(m)].utility, i))
      allowed[static_cast<std::size_t>(m)] = 0;
  });
  const TreasureId before = a.claim;
  if (a.claim.valid()) {
    const std::int64_t m = option_slot(a, a.claim);
    if (m < 0 || !allowed[static_cast<std::size_t>(m)] ||
        !a.options[static_cast<std::size_t>(m)].feasible)
      a.claim = TreasureId{};  // outbid (or no longer affordable): exclude it and bid again
  }
  if (!a.claim.valid()) {
    const std::int64_t b = best_option(a.options, allowed);
    if (b >= 0) {
      a.claim = a.options[static_cast<std::size_t>(b)].treasure;
      if (!heard_anyone) ++self_assignments_;
    }
  }
  a.claim_utility =
      a.claim.valid() ? a.options[static_cast<std::size_t>(option_slot(a, a.claim))].utility : 0.0;
  if (a.claim != before) ++claim_changes_;
  return a.claim != before;
}

void EnergyAwarePolicy::detect_deadlock(const PolicyView& view, std::size_t i,
                                        std::vector<Command>& commands) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const std::int64_t now = view.world.iteration;
  Agent& a = agents_[i];
  if (!def.policy.deadlock_avoidance || !is_moving(r.state[i]) ||
      commands[i].kind != Command::Kind::kKeep) {
    a.close_since.clear();
    return;
  }
  const Vec2 p = r.pose[i].position();
  const auto hold_iterations =
      static_cast<std::int64_t>(std::ceil(def.policy.deadlock_time_s / def.dt_s));
  // The robots too close now, each with the iteration it came too close (kept from last
  // iteration's list if it was already there); robots no longer close drop out.
  std::vector<CloseSince>& near = a.near;
  near.clear();
  for (std::int32_t k32 : view.graph.neighbors_of(i)) {
    const auto k = static_cast<std::size_t>(k32);
    const RobotRecord& rec = books_[i].known(k);
    if (!is_fresh(rec, now) || !is_moving(rec.state) ||
        distance(p, rec.position_m) >= def.policy.deadlock_distance_m)
      continue;
    const auto before = std::find_if(a.close_since.begin(), a.close_since.end(),
                                     [&](const CloseSince& c) { return c.robot == k32; });
    const std::int64_t since = before != a.close_since.end() ? before->since : now;
    near.push_back({k32, since});
    if (now - since < hold_iterations) continue;
    // Deadlocked (paper Sec. 2.3). Two robots that both back away meet again on the same line
    // (a robot called to a pad and one leaving it, in a corner, did so until the caller ran
    // dry), so only one escapes: the one without right of way (see right_of_way()) yields,
    // moving away from the other plus a random angle around a step aside (perpendicular to the
    // line between them, on the side the walls cut short less), for escape_time_s. The
    // other keeps its way.
    const bool yields = right_of_way(rec.state, rec.energy_pct, k, r.state[i], r.energy_pct[i], i);
    detections_.emplace_back(static_cast<std::int32_t>(std::min(i, k)),
                             static_cast<std::int32_t>(std::max(i, k)));
    a.close_since.clear();
    if (!yields) return;
    const double escape_s = def.policy.escape_time_s;
    const double reach_m = cruise_speed_mps(view.scenario, i) * escape_s;
    const double noise =
        a.noise.uniform(-def.policy.deadlock_noise_rad, def.policy.deadlock_noise_rad);
    const Vec2 away = p - rec.position_m;
    const Vec2 goal = sidestep_goal(p, std::atan2(away.y, away.x), noise, reach_m, def.arena);
    commands[i] = Command::escape(goal, static_cast<std::int64_t>(std::ceil(escape_s / def.dt_s)));
    return;
  }
  std::swap(a.close_since, near);
}

void EnergyAwarePolicy::maintain_connectivity(const PolicyView& view, std::size_t i,
                                              std::vector<Command>& commands) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const std::int64_t now = view.world.iteration;
  Agent& a = agents_[i];
  if (!def.policy.connectivity_maintenance || r.task[i].kind != Task::Kind::kNone ||
      commands[i].kind != Command::Kind::kKeep || a.claim.valid() || r.detour[i] == Detour::kPark)
    return;
  const Vec2 p = r.pose[i].position();
  const std::int32_t closest = closest_unheard(view, i);
  std::erase_if(a.lost, [&](std::int32_t k) {  // heard again: no longer lost
    return fresh(i, static_cast<std::size_t>(k), now);
  });
  if (r.detour[i] == Detour::kReconnect) {
    const bool target_heard =
        a.reconnect_target < 0 || fresh(i, static_cast<std::size_t>(a.reconnect_target), now);
    if (closest < 0 || target_heard) {
      commands[i] = Command::release();  // reconnected: rejoin the auction
      a.reconnect_target = -1;
      return;
    }
    // Reached the last known position and still unheard: give up on that robot. Also when
    // the drive takes twice as long as it should: a robot that failed there still occupies
    // the spot, and the barrier keeps the searcher a safety radius away from it for good.
    if (distance(p, r.detour_goal_m[i]) > def.sites.arrival_radius_m && now < a.reconnect_deadline)
      return;
    a.lost.insert(std::upper_bound(a.lost.begin(), a.lost.end(), a.reconnect_target),
                  a.reconnect_target);
    commands[i] = Command::release();
    a.reconnect_target = -1;
    return;
  }
  if (closest < 0) return;
  a.reconnect_target = closest;
  const Vec2 goal = books_[i].known(static_cast<std::size_t>(closest)).position_m;
  const double drive_iterations = travel_iterations(view.planner.path_length_m(p, goal),
                                                    cruise_speed_mps(view.scenario, i), def.dt_s);
  a.reconnect_deadline = now + static_cast<std::int64_t>(std::ceil(
                                   2.0 * drive_iterations + def.policy.deadlock_time_s / def.dt_s));
  commands[i] = Command::reconnect(goal);
  ++reconnections_started_;
}

void EnergyAwarePolicy::track_deadlock_resolution(const PolicyView& view) {
  // Metrics only: a detected deadlock is resolved if, within deadlock_time_s after the escape,
  // the pair is apart or one of them no longer drives toward a goal.
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const std::int64_t now = view.world.iteration;
  std::sort(detections_.begin(), detections_.end());
  detections_.erase(std::unique(detections_.begin(), detections_.end()), detections_.end());
  const auto escape_iterations =
      static_cast<std::int64_t>(std::ceil(def.policy.escape_time_s / def.dt_s));
  const auto hold_iterations =
      static_cast<std::int64_t>(std::ceil(def.policy.deadlock_time_s / def.dt_s));
  for (const auto& [a, b] : detections_)
    pending_.push_back({a, b, now + escape_iterations, now + escape_iterations + hold_iterations});
  deadlocks_detected_ += static_cast<std::int64_t>(detections_.size());
  detections_.clear();
  std::erase_if(pending_, [&](const PendingDeadlock& d) {
    if (now < d.check_from) return false;
    const auto a = static_cast<std::size_t>(d.a), b = static_cast<std::size_t>(d.b);
    const bool apart =
        distance(r.pose[a].position(), r.pose[b].position()) >= def.policy.deadlock_distance_m;
    if (apart || !is_moving(r.state[a]) || !is_moving(r.state[b])) {
      ++deadlocks_resolved_;
      return true;
    }
    return now > d.check_until;
  });
}

void EnergyAwarePolicy::decide(const PolicyView& view, std::vector<Command>& commands) {
  const RobotColumns& r = view.world.robots;
  const std::size_t n = r.size();
  if (view.scenario.def().comms.record_horizon_hops > 0)
    for (RecordBook& book : books_) book.forget_before(view.world.iteration - kForgetIterations);
  // (1) Own bookkeeping and the recharging planner, on last iteration's knowledge.
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.alive[i]) continue;
    start_iteration(view, i);
    maybe_recharge(view, i, commands);
    yield_station(view, i, commands);
  }
  // (2) Broadcast, then exchange rounds with re-bidding between them (the auction).
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.alive[i]) continue;
    RobotRecord rec = own_record(view, i);
    if (commands[i].kind == Command::Kind::kCharge) {
      rec.station = commands[i].station;
      rec.charge_to_pct = commands[i].charge_to_pct;
      rec.state = RobotState::kGoToCharger;
    }
    books_[i].publish(rec);
  }
  // A re-bid on the same options and the same claims heard returns the claim it returned
  // before, so an agent re-bids only when it has heard a claim, bid or state change, or a robot
  // it did not hear fresh before (same results, far fewer passes over its records).
  for (RecordBook& book : books_)
    book.watch_claims(std::max<std::int64_t>(0, view.world.iteration - kStaleRecordIterations));
  for (std::int64_t round = 0; round < view.scenario.def().comms.rounds_per_iteration; ++round) {
    network_.exchange_round(
        view.graph, r.alive,
        [&](std::size_t k, std::vector<SentRecord>& out) { books_[k].collect_fresh(out); },
        [&](std::size_t to, std::span<const SentRecord> m) { books_[to].learn(m); });
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!r.alive[i] || commands[i].kind == Command::Kind::kCharge) continue;
      if (!books_[i].take_claim_news()) continue;
      if (auction_step(view, i)) {
        changed = true;
        RobotRecord rec = own_record(view, i);
        books_[i].publish(rec);
      }
    }
    if (changed) ++auction_rounds_;
  }
  // (3) Standing claims become commands; then deadlocks and connectivity.
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.alive[i] || commands[i].kind != Command::Kind::kKeep) continue;
    const Agent& a = agents_[i];
    const Task& task = r.task[i];
    const bool holds_world_claim = task.kind == Task::Kind::kTreasure && !r.carrying[i].valid();
    if (a.claim.valid() && !(holds_world_claim && task.treasure == a.claim))
      commands[i] = Command::fetch(a.claim);
    else if (!a.claim.valid() && holds_world_claim)
      commands[i] = Command::release();
    detect_deadlock(view, i, commands);
    maintain_connectivity(view, i, commands);
  }
  track_deadlock_resolution(view);
}

PolicyCounters EnergyAwarePolicy::counters() const {
  return {{"messages_sent", static_cast<double>(network_.messages_sent())},
          {"message_bytes", static_cast<double>(network_.bytes_sent())},
          {"messages_dropped", static_cast<double>(network_.messages_dropped())},
          {"exchange_rounds", static_cast<double>(network_.rounds())},
          {"auction_rounds", static_cast<double>(auction_rounds_)},
          {"claim_changes", static_cast<double>(claim_changes_)},
          {"self_assignments", static_cast<double>(self_assignments_)},
          {"deadlocks_detected", static_cast<double>(deadlocks_detected_)},
          {"deadlocks_resolved", static_cast<double>(deadlocks_resolved_)},
          {"reconnections", static_cast<double>(reconnections_started_)},
          {"planned_recharges", static_cast<double>(planned_recharges_)},
          {"forced_recharges", static_cast<double>(forced_recharges_)},
          {"station_yields", static_cast<double>(yields_)},
          {"turned_back", static_cast<double>(turned_back_)}};
}

}  // namespace endure
