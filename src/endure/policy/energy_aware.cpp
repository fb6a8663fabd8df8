// An iteration of the energy-aware agent: (1) begin: it updates its estimates and runs the
// recharging planner on what it knew at the end of the last iteration, then broadcasts its
// record; (2) between the host's exchange rounds it re-bids on what it has heard (the auction:
// the highest (utility, -id) per treasure wins, losers exclude it and bid again; with nothing
// heard a robot assigns itself); (3) finish: its standing claim becomes a command, then it
// detects deadlocks and keeps connectivity. Every decision reads only its AgentView (its own
// robot, the static model, the stations' status, its neighbours) and its own record book.
#include "endure/policy/energy_aware.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "endure/comms/comm_graph.hpp"
#include "endure/energy/budget.hpp"
#include "endure/energy/energy.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

EnergyAwareAgent::EnergyAwareAgent(std::size_t self, const EnergyEstimates& seed_estimates,
                                   Rng noise, const SiteUtilityBound& bound,
                                   std::shared_ptr<const PointCounter> station_counter,
                                   std::int64_t work_robots)
    : self_(self),
      work_robots_(work_robots),
      book_(self),
      bound_(bound),
      station_counter_(std::move(station_counter)),
      deadlocks_(noise) {
  tracker_.estimates = seed_estimates;
}

const std::vector<std::int32_t>& EnergyAwareAgent::planned_stations(const AgentView& view) const {
  if (plan_all_stations_) {
    stations_.resize(view.scenario.def().sites.stations.size());
    for (std::size_t s = 0; s < stations_.size(); ++s) stations_[s] = static_cast<std::int32_t>(s);
  } else if (station_fallback_) {
    stations_.assign(1, fallback_station_);
  } else {
    view.scenario.stations_within(view.own.pose.position(), reach_m_, stations_);
  }
  return stations_;
}

bool EnergyAwareAgent::plans_with(const AgentView& view, StationId s) const {
  if (plan_all_stations_) return true;
  if (station_fallback_) return s.index() == static_cast<std::size_t>(fallback_station_);
  // Within reach, measured as Scenario::stations_within() measures it.
  const Vec2 d =
      view.scenario.def().sites.stations[s.index()].position_m - view.own.pose.position();
  return d.x * d.x + d.y * d.y <= reach_m_ * reach_m_;
}

std::size_t EnergyAwareAgent::planned_in_service(const AgentView& view) const {
  const std::span<const std::uint8_t> in_service = view.stations_in_service;
  if (station_fallback_) return in_service[static_cast<std::size_t>(fallback_station_)] ? 1 : 0;
  std::size_t out = 0;  // planned stations out of service: few, found by a scan for zeros
  const std::uint8_t* const first = in_service.data();
  const std::uint8_t* const last = first + in_service.size();
  for (const std::uint8_t* at = first;
       (at = static_cast<const std::uint8_t*>(
            std::memchr(at, 0, static_cast<std::size_t>(last - at)))) != nullptr;
       ++at)
    if (plans_with(view, StationId{static_cast<std::size_t>(at - first)})) ++out;
  const std::size_t planned =
      plan_all_stations_ ? in_service.size()
                         : station_counter_->count_within(view.own.pose.position(), reach_m_);
  return planned - out;
}

RobotRecord EnergyAwareAgent::own_record(const AgentView& view) const {
  RobotRecord rec;
  rec.stamp = view.iteration;
  rec.position_m = view.own.pose.position();
  rec.energy_pct = view.own.energy_pct;
  rec.state = view.own.state;
  rec.claim = claim_;
  rec.bid_utility = claim_utility_;
  if (view.own.task.kind == Task::Kind::kCharge) {
    rec.station = view.own.task.station;
    rec.charge_to_pct = view.own.task.charge_to_pct;
  }
  return rec;
}

void EnergyAwareAgent::start_iteration(const AgentView& view) {
  const std::int64_t now = view.iteration;
  // Running estimates from the robot's own completed tasks and charges (Algorithm 1 inputs).
  tracker_.observe(view.own.task.kind, view.own.state, view.own.energy_pct, now);

  // Whether it takes part in this iteration's auction is settled at its start.
  on_duty_ = on_duty(view);
  bidding_ = is_bidding(view);
  if (!bidding_) {
    claim_ = TreasureId{};
    claim_utility_ = 0.0;
  }
  // Sites out of energy reach cannot be fetched (their options would be infeasible), so only
  // those within reach are scored. With a record horizon the agent also plans only with the
  // stations within reach (the nearest one if none is): the robots it hears are near too.
  const Vec2 p = view.own.pose.position();
  reach_m_ = energy_reach_m(view.scenario, self_, view.own.energy_pct);
  plan_all_stations_ = view.scenario.def().comms.record_horizon_hops <= 0;
  // No station within reach exactly when the nearest one is not (measured as stations_within).
  station_fallback_ = false;
  fallback_station_ = static_cast<std::int32_t>(view.scenario.nearest_station(p).index());
  station_fallback_ = !plan_all_stations_ &&
                      !plans_with(view, StationId{static_cast<std::size_t>(fallback_station_)});
  station_ = best_station(view);
  recharge_ = recharge_inputs(view);
  wait_pct_ = recharge_.wait_pct;
  // A loaded robot and one with a charge task neither bid nor plan a charge from the options:
  // they are scored for them only if needed (give_way_en_route), with the same inputs.
  options_scored_ = false;
  if (!view.own.carrying.valid() && view.own.task.kind != Task::Kind::kCharge) score_options(view);
}

Command EnergyAwareAgent::begin(const AgentView& view) {
  if (view.scenario.def().comms.record_horizon_hops > 0)
    book_.forget_before(view.iteration - kForgetIterations);
  deadlock_with_ = -1;
  Command command;
  start_iteration(view);
  maybe_recharge(view, command);
  yield_station(view, command);
  // Its record tells of a charge it sets out on now.
  RobotRecord rec = own_record(view);
  if (command.kind == Command::Kind::kCharge) {
    rec.station = command.station;
    rec.charge_to_pct = command.charge_to_pct;
    rec.state = RobotState::kGoToCharger;
  }
  book_.publish(rec);
  // A re-bid on the same options and the same claims heard returns the claim it returned
  // before, so it re-bids only when it has heard a claim, bid or state change, or a robot it
  // did not hear fresh before (same results, far fewer passes over its records).
  book_.watch_claims(std::max<std::int64_t>(0, view.iteration - kStaleRecordIterations));
  begun_charge_ = command.kind == Command::Kind::kCharge;
  return command;
}

bool EnergyAwareAgent::rebid(const AgentView& view) {
  if (begun_charge_ || !book_.take_claim_news() || !auction_step(view)) return false;
  book_.publish(own_record(view));
  return true;
}

Command EnergyAwareAgent::finish(const AgentView& view, Command begun) {
  Command command = begun;
  if (command.kind != Command::Kind::kKeep) return command;
  const Task& task = view.own.task;
  const bool holds_world_claim = task.kind == Task::Kind::kTreasure && !view.own.carrying.valid();
  if (claim_.valid() && !(holds_world_claim && task.treasure == claim_))
    command = Command::fetch(claim_);
  else if (!claim_.valid() && holds_world_claim)
    command = Command::release();
  deadlock_with_ = deadlocks_.check(view, book_, self_, command);
  reconnector_.maintain(view, book_, self_, claim_.valid(), command);
  return command;
}

void EnergyAwareAgent::add_counters(PolicyCounters& total) const {
  total["claim_changes"] += static_cast<double>(claim_changes_);
  total["self_assignments"] += static_cast<double>(self_assignments_);
  total["reconnections"] += static_cast<double>(reconnector_.reconnections_started());
  total["planned_recharges"] += static_cast<double>(planned_recharges_);
  total["forced_recharges"] += static_cast<double>(forced_recharges_);
  total["station_yields"] += static_cast<double>(yields_);
  total["turned_back"] += static_cast<double>(turned_back_);
}

namespace {

// How many robots may take tasks at once: duty_robots() where the stations can keep the whole
// team alive but not all of it working; else everyone (where the team cannot be kept alive,
// resting robots die all the same and only the value they would have delivered is lost).
std::int64_t roster_size(const EnergyBudget& budget) {
  if (!budget.feasible) return std::numeric_limits<std::int64_t>::max();
  return duty_robots(budget);
}

}  // namespace

EnergyAwarePolicy::EnergyAwarePolicy(const Model& model, std::uint64_t seed)
    : AgentHost("energy-aware", model, seed,
                [seeds = seed_estimates_for_team(model.scenario(), model.planner()),
                 bound = site_utility_bound(model.scenario()),
                 stations = std::make_shared<const PointCounter>(station_counter(model.scenario())),
                 work = roster_size(analyze_energy_budget(model.scenario(), model.planner())),
                 seed](std::size_t i) {
                  return EnergyAwareAgent(i, seeds[i], Rng(seed, RngPurpose::kDeadlockNoise, i),
                                          bound, stations, work);
                }) {}

void EnergyAwarePolicy::observe(const PolicyView& view, const std::vector<Command>&) {
  deadlocks_.observe_agents(view, [&](std::size_t i) { return agent(i).deadlock_with(); });
}

void EnergyAwarePolicy::add_world_counters(PolicyCounters& total) const {
  deadlocks_.add_counters(total);
}

}  // namespace endure
