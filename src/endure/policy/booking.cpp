// The booking agent's iteration: (1) begin: it merges the bookings it holds into the station
// timeline, plans its task options with the charge after each, charges if none is feasible,
// and broadcasts its record with its booking; (2) between exchange rounds it re-bids on the
// claims it heard (highest rate per site wins, ties: the lower id); (3) finish: its claim
// becomes a command, then deadlock escape and connectivity (agent_rules.hpp).
#include "endure/policy/booking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/energy/budget.hpp"
#include "endure/energy/energy.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/energy_planning_internal.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

namespace {

// Squared distance, as Scenario::treasures_within() measures it.
double dist_sq(Vec2 a, Vec2 b) {
  const Vec2 d = a - b;
  return d.x * d.x + d.y * d.y;
}

// Bids within this relative margin of each other tie.
constexpr double kBidTieMargin = 0.05;

// True if bid a beats bid b: a rate more than kBidTieMargin higher, or one within the margin of
// the other and the lower id. For any two bids exactly one beats the other, and rates that
// drift a little as robots move and the timeline changes do not swap the winner every round.
bool beats(double rate_a, std::size_t id_a, double rate_b, std::size_t id_b) {
  const double margin = kBidTieMargin * std::max(std::abs(rate_a), std::abs(rate_b));
  if (std::abs(rate_a - rate_b) > margin) return rate_a > rate_b;
  return id_a < id_b;
}

}  // namespace

StationBooking booking_of(const Scenario& scenario, std::size_t robot, const RobotRecord& rec,
                          std::int64_t now) {
  StationBooking b;
  if (rec.booked_start < 0 || !rec.station.valid() || rec.stamp < 0 ||
      rec.state == RobotState::kDead || now - rec.stamp > kBookingExpiryIterations)
    return b;
  const ScenarioDef& def = scenario.def();
  const Vec2 pad = def.sites.stations[rec.station.index()].position_m;
  b.robot = static_cast<std::int32_t>(robot);
  b.station = static_cast<std::int32_t>(rec.station.index());
  b.start = rec.booked_start;
  b.end = rec.booked_end;
  b.on_pad = rec.state == RobotState::kCharging;
  b.slack_pct =
      rec.energy_pct - travel_energy_pct(scenario.robot(robot), distance(rec.position_m, pad),
                                         cruise_speed_mps(scenario, robot), def.dt_s, false);
  return b;
}

void BookingOptions::start(const AgentView& view, const StationTimeline& timeline) {
  scenario_ = &view.scenario;
  planner_ = &view.planner;
  robot_ = view.self;
  position_ = view.own.pose.position();
  energy_pct_ = view.own.energy_pct;
  now_ = view.iteration;
  timeline_ = &timeline;
  reach_m_ = energy_reach_m(view.scenario, view.self, view.own.energy_pct);
  radius_m_ = -1.0;
  scored_.clear();
}

TaskChargePlan BookingOptions::score(std::size_t j) const {
  thread_local std::vector<TreasureOption> option;
  const auto site = static_cast<std::int32_t>(j);
  evaluate_treasure_list(*scenario_, *planner_, robot_, position_, energy_pct_, 0.0,
                         std::span<const std::int32_t>(&site, 1), option);
  const std::size_t bin = scenario_->treasure_bin(j).index();
  return plan_task_then_charge(*scenario_, *planner_, robot_, option.front(), energy_pct_, now_,
                               *timeline_, kBookingMarginPct, (*bin_station_)[bin]);
}

double BookingOptions::bound() const {
  if (radius_m_ < 0.0 || planner_->has_obstacles()) return std::numeric_limits<double>::infinity();
  const double speed = cruise_speed_mps(*scenario_, robot_);
  const double trip =
      std::max(1.0, travel_iterations(radius_m_ + min_carry_m_, speed, scenario_->def().dt_s));
  const double rate = max_value_ / trip;
  return rate + 1e-9 * (1.0 + std::abs(rate));
}

bool BookingOptions::extend() {
  const ScenarioDef& def = scenario_->def();
  if (radius_m_ >= reach_m_) return false;
  double next_m = radius_m_ < 0.0 ? energy_planning_detail::first_ring_m(def) : 2.0 * radius_m_;
  if (planner_->has_obstacles() || !(next_m < reach_m_)) next_m = reach_m_;
  const Vec2 p = position_;
  scenario_->treasures_within(p, next_m, ring_);
  const double inner_sq = radius_m_ * radius_m_;
  std::sort(ring_.begin(), ring_.end());
  for (const std::int32_t j : ring_) {
    if (radius_m_ >= 0.0 &&
        dist_sq(def.sites.treasures[static_cast<std::size_t>(j)].position_m, p) <= inner_sq)
      continue;
    const TaskChargePlan plan = score(static_cast<std::size_t>(j));
    if (plan.feasible) scored_.push_back(plan);
  }
  radius_m_ = next_m;
  return true;
}

const TaskChargePlan* BookingOptions::plan(TreasureId j) {
  const Vec2 site = scenario_->def().sites.treasures[j.index()].position_m;
  const double d_sq = dist_sq(site, position_);
  if (d_sq > reach_m_ * reach_m_) return nullptr;
  if (radius_m_ >= 0.0 && d_sq <= radius_m_ * radius_m_) {
    for (const TaskChargePlan& p : scored_)
      if (p.treasure == j) return &p;
    return nullptr;
  }
  single_ = score(j.index());
  return single_.feasible ? &single_ : nullptr;
}

BookingAgent::BookingAgent(std::size_t self, Rng noise, double max_value, double min_carry_m,
                           double avg_task_pct, std::int64_t work_robots, bool roster_from_start,
                           std::shared_ptr<const std::vector<StationId>> bin_station)
    : self_(self),
      avg_task_pct_(avg_task_pct),
      work_robots_(work_robots),
      roster_from_start_(roster_from_start),
      book_(self),
      deadlocks_(noise),
      options_(max_value, min_carry_m, std::move(bin_station)) {}

RobotRecord BookingAgent::own_record(const AgentView& view) const {
  RobotRecord rec;
  rec.stamp = view.iteration;
  rec.position_m = view.own.pose.position();
  rec.energy_pct = view.own.energy_pct;
  rec.state = view.own.state;
  rec.claim = claim_;
  rec.bid_utility = claim_rate_;
  if (view.own.task.kind == Task::Kind::kCharge) rec.charge_to_pct = view.own.task.charge_to_pct;
  rec.station = booked_station_;
  rec.booked_start = booked_start_;
  rec.booked_end = booked_end_;
  return rec;
}

void BookingAgent::merge_bookings(const AgentView& view) {
  heard_.clear();
  for (const HeardRecord& e : book_.records()) {
    const StationBooking b =
        booking_of(view.scenario, static_cast<std::size_t>(e.about), e.record, view.iteration);
    if (b.station >= 0) heard_.push_back(b);
  }
  timeline_.rebuild(heard_, view.scenario.def().sites.stations.size(), view.iteration);
}

void BookingAgent::update_booking(const AgentView& view) {
  const ScenarioDef& def = view.scenario.def();
  const RobotParamsDef& params = view.scenario.robot(self_);
  const double speed = cruise_speed_mps(view.scenario, self_);
  const Vec2 p = view.own.pose.position();
  const std::int64_t now = view.iteration;
  const auto self = static_cast<std::int32_t>(self_);
  booked_station_ = StationId{};
  booked_start_ = booked_end_ = -1;
  // A charge task: its slot from its arrival (now, on the pad).
  const auto book_slot = [&](StationId s, std::int64_t arrival, double arrival_pct) {
    const std::int64_t duration = charge_iterations(view.scenario, self_, arrival_pct);
    booked_station_ = s;
    booked_start_ =
        view.own.holds_pad ? now : timeline_.earliest_start(s.index(), arrival, duration, self);
    booked_end_ = booked_start_ + duration;
  };
  // A robot books the charge after its delivery when it will then hold too little for another
  // average task above E_min.
  const double book_below_pct = def.policy.min_energy_pct + avg_task_pct_;
  if (begun_charge_ || view.own.task.kind == Task::Kind::kCharge || waiting_for_.valid()) {
    const StationId s = begun_charge_                               ? pending_station_
                        : view.own.task.kind == Task::Kind::kCharge ? view.own.task.station
                                                                    : waiting_for_;
    if (!s.valid()) return;
    const double drive_m = view.planner.path_length_m(p, def.sites.stations[s.index()].position_m);
    const auto arrival =
        now + static_cast<std::int64_t>(std::ceil(travel_iterations(drive_m, speed, def.dt_s)));
    book_slot(s, arrival,
              view.own.energy_pct - travel_energy_pct(params, drive_m, speed, def.dt_s, false));
    return;
  }
  if (view.own.carrying.valid()) {
    const Vec2 bin = def.sites.bins[view.own.bin.index()].position_m;
    const StationId s = nearest_station(view.scenario, bin);
    const double carry_m = view.planner.path_length_m(p, bin);
    const double drive_m =
        view.planner.path_length_m(bin, def.sites.stations[s.index()].position_m);
    const double arrival_pct = view.own.energy_pct -
                               travel_energy_pct(params, carry_m, speed, def.dt_s, true) -
                               travel_energy_pct(params, drive_m, speed, def.dt_s, false);
    if (arrival_pct >= book_below_pct) return;
    book_slot(s,
              now + static_cast<std::int64_t>(
                        std::ceil(travel_iterations(carry_m + drive_m, speed, def.dt_s))),
              arrival_pct);
    return;
  }
  if (!claim_.valid()) return;
  const TaskChargePlan* plan = options_.plan(claim_);
  if (plan == nullptr) return;
  const double arrival_pct =
      plan->start_pct +
      static_cast<double>(plan->charge_start - plan->arrival) * params.static_drain_pct;
  if (arrival_pct >= book_below_pct) return;
  booked_station_ = plan->station;
  booked_start_ = plan->charge_start;
  booked_end_ = plan->charge_end;
}

bool BookingAgent::is_bidding(const AgentView& view) const {
  if (view.own.carrying.valid()) return false;
  if (view.own.task.kind == Task::Kind::kTreasure) return true;
  if (view.own.task.kind != Task::Kind::kNone || view.own.detour == Detour::kReconnect)
    return false;
  return !view.scenario.def().policy.connectivity_maintenance ||
         reconnector_.closest_unheard(view, book_, self_) < 0;
}

void BookingAgent::charge_now(const AgentView& view, Command& command, bool forced) {
  const TaskChargePlan plan =
      plan_charge_now(view.scenario, view.planner, self_, view.own.pose.position(),
                      view.own.energy_pct, view.iteration, timeline_, view.stations_in_service);
  if (!plan.station.valid()) return;  // every station out of service
  claim_ = TreasureId{};
  claim_rate_ = 0.0;
  // Its slot comes later: it parks beside the station rather than queue at it (a queue's
  // robots shuffle and escape one another), unless it cannot afford to wait for the slot.
  if (plan.feasible && plan.charge_start > plan.arrival + kSlotLeadIterations) {
    waiting_for_ = plan.station;
    command =
        Command::park(park_position(view.scenario, plan.station, self_ % kParkSpotsPerStation));
    return;
  }
  command = Command::charge(plan.station, view.scenario.robot(self_).battery_capacity_pct);
  pending_station_ = plan.station;
  (forced ? forced_charges_ : charges_booked_) += 1;
}

void BookingAgent::wait_for_slot(const AgentView& view, Command& command) {
  const ScenarioDef& def = view.scenario.def();
  const RobotParamsDef& params = view.scenario.robot(self_);
  const double speed = cruise_speed_mps(view.scenario, self_);
  const StationId s = waiting_for_;
  const double drive_m = view.planner.path_length_m(view.own.pose.position(),
                                                    def.sites.stations[s.index()].position_m);
  const std::int64_t arrival =
      view.iteration +
      static_cast<std::int64_t>(std::ceil(travel_iterations(drive_m, speed, def.dt_s)));
  const double arrival_pct =
      view.own.energy_pct - travel_energy_pct(params, drive_m, speed, def.dt_s, false);
  const std::int64_t duration = charge_iterations(view.scenario, self_, arrival_pct);
  const std::int64_t start =
      timeline_.earliest_start(s.index(), arrival, duration, static_cast<std::int32_t>(self_));
  const double start_pct =
      arrival_pct - static_cast<double>(start - arrival) * params.static_drain_pct;
  // Its slot has come, it was moved out of service, or it can no longer afford to wait.
  if (start <= arrival + kSlotLeadIterations || !view.stations_in_service[s.index()] ||
      start_pct < def.policy.arrival_reserve_pct) {
    waiting_for_ = StationId{};
    if (!view.stations_in_service[s.index()]) return charge_now(view, command, true);
    command = Command::charge(s, params.battery_capacity_pct);
    pending_station_ = s;
    ++charges_booked_;
  }
}

double BookingAgent::top_up_level(const AgentView& view) const {
  const ScenarioDef& def = view.scenario.def();
  const std::int64_t now = view.iteration;
  double robots = 1.0;
  for_each_other(book_, self_, [&](std::size_t, const RobotRecord& rec) {
    if (is_fresh(rec, now) && is_believed_alive(rec)) robots += 1.0;
  });
  double stations = 0.0;
  for (const std::uint8_t up : view.stations_in_service) stations += up ? 1.0 : 0.0;
  const double per_station = stations > 0.0 ? robots / stations : 0.0;
  if (per_station <= 1.0) return def.policy.min_energy_pct;
  const double capacity = view.scenario.robot(self_).battery_capacity_pct;
  return capacity - (capacity - def.policy.min_energy_pct) / per_station;
}

bool BookingAgent::on_duty(const AgentView& view) const {
  // The whole team may work: nothing to count. A robot that has won a site stays on duty until
  // it has fetched it: the ranking below moves as energies do, and a claim dropped between
  // winning and fetching delivers nothing.
  if (work_robots_ >= static_cast<std::int64_t>(view.scenario.robot_count()) || claim_.valid())
    return true;
  return among_fullest(view, book_, self_, work_robots_, roster_from_start_);
}

bool BookingAgent::should_top_up(const AgentView& view, bool resting) const {
  if (view.own.task.kind != Task::Kind::kNone) return false;
  const std::int64_t now = view.iteration;
  std::int64_t free_stations = 0;
  for (std::size_t s = 0; s < view.stations_in_service.size(); ++s) {
    if (!view.stations_in_service[s]) continue;
    const std::span<const StationBooking> here = timeline_.at(s);
    if (here.empty() || here.front().start >= now + kTopUpHorizonIterations) ++free_stations;
  }
  if (free_stations == 0) return false;
  const double level = resting ? view.scenario.robot(self_).battery_capacity_pct - kParkMarginPct
                               : top_up_level(view);
  if (view.own.energy_pct >= level) return false;
  std::int64_t rank = 0;  // robots it hears with less energy that book nothing
  for_each_other(book_, self_, [&](std::size_t k, const RobotRecord& rec) {
    if (!is_fresh(rec, now) || !is_believed_alive(rec) || rec.booked_start >= 0) return;
    if (rec.energy_pct < view.own.energy_pct ||
        (rec.energy_pct == view.own.energy_pct && k < self_))
      ++rank;
  });
  return rank < free_stations;
}

void BookingAgent::yield_pad(const AgentView& view, Command& command) {
  const ScenarioDef& def = view.scenario.def();
  const StationId s = view.own.task.station;
  if (!view.own.holds_pad || view.own.state != RobotState::kCharging || !s.valid()) return;
  const std::int64_t now = view.iteration;
  const std::int64_t my_end = now + charge_iterations(view.scenario, self_, view.own.energy_pct);
  const Vec2 pad = def.sites.stations[s.index()].position_m;
  for (const StationBooking& b : timeline_.at(s.index())) {
    if (b.robot == static_cast<std::int32_t>(self_)) continue;
    const auto k = static_cast<std::size_t>(b.robot);
    const RobotRecord& rec = book_.known(k);
    if (!is_fresh(rec, now)) continue;
    const RobotParamsDef& theirs = view.scenario.robot(k);
    const double drive_pct = travel_energy_pct(theirs, distance(rec.position_m, pad),
                                               cruise_speed_mps(view.scenario, k), def.dt_s, false);
    const double at_my_end =
        rec.energy_pct - drive_pct -
        static_cast<double>(my_end - now + static_cast<std::int64_t>(kPadClearIterations)) *
            theirs.static_drain_pct;
    if (at_my_end < def.policy.arrival_reserve_pct + kBookingMarginPct &&
        view.own.energy_pct > rec.energy_pct + 10.0) {
      command = Command::charge(s, view.own.energy_pct);
      pending_station_ = s;
      ++yields_;
    }
    return;  // only the next booking matters
  }
}

Command BookingAgent::begin(const AgentView& view) {
  const ScenarioDef& def = view.scenario.def();
  if (def.comms.record_horizon_hops > 0) book_.forget_before(view.iteration - kForgetIterations);
  deadlock_with_ = -1;
  begun_charge_ = false;
  round_ = 0;
  merge_bookings(view);
  Command command;
  bidding_ = is_bidding(view);
  if (!bidding_) {
    claim_ = TreasureId{};
    claim_rate_ = 0.0;
  }
  const RobotParamsDef& params = view.scenario.robot(self_);
  const Task& task = view.own.task;
  options_.start(view, timeline_);  // the options its auction and booking read this iteration
  // Its bid is its claim's rate this iteration (the rate grows as it closes in): every bidder
  // publishes this iteration's, so an auction round compares bids of one moment.
  if (claim_.valid())
    if (const TaskChargePlan* held = options_.plan(claim_)) claim_rate_ = held->rate;
  if (task.kind != Task::Kind::kNone || view.own.detour != Detour::kPark)
    waiting_for_ = StationId{};
  if (waiting_for_.valid()) {
    bidding_ = false;
    claim_ = TreasureId{};
    claim_rate_ = 0.0;
    wait_for_slot(view, command);
  } else if (task.kind == Task::Kind::kCharge) {
    yield_pad(view, command);
  } else if (view.own.state == RobotState::kEscapingDeadlock) {
    // carries on
  } else if (view.own.carrying.valid()) {
    // A loaded robot slowed down may no longer afford the rest of its trip and a charge after:
    // at the last moment it can still reach a station, it drops the load.
    if (view.own.energy_pct < finish_delivery_pct(view, self_)) charge_now(view, command, true);
  } else if (task.kind == Task::Kind::kNone && !on_duty(view)) {
    // Off duty: the stations cannot keep more robots working; it rests beside its station,
    // tops up when that is free, and charges when it must.
    bidding_ = false;
    claim_ = TreasureId{};
    claim_rate_ = 0.0;
    if (view.own.energy_pct <= def.policy.min_energy_pct || should_top_up(view, true))
      charge_now(view, command, view.own.energy_pct <= def.policy.min_energy_pct);
    else if (view.own.detour != Detour::kPark) {
      const StationId home = nearest_station(view.scenario, view.own.pose.position());
      command = Command::park(park_position(view.scenario, home, self_ % kParkSpotsPerStation));
    }
  } else {
    // (Its held claim's plan answers for a robot on its way: the same as a search, cheaper.)
    const bool any = (task.kind == Task::Kind::kTreasure && claim_.valid() &&
                      options_.plan(claim_) != nullptr) ||
                     options_.best([](const TaskChargePlan&) { return true; }) != nullptr;
    // No task it could do and still charge after: it charges now (unless nearly full).
    if (!any && view.own.energy_pct < params.battery_capacity_pct - kParkMarginPct)
      charge_now(view, command, view.own.energy_pct <= def.policy.min_energy_pct);
    else if (any && should_top_up(view, false))
      charge_now(view, command, false);
  }
  begun_charge_ = command.kind == Command::Kind::kCharge;
  update_booking(view);
  RobotRecord rec = own_record(view);
  if (begun_charge_) rec.state = RobotState::kGoToCharger;
  book_.publish(rec);
  book_.watch_claims(std::max<std::int64_t>(0, view.iteration - kStaleRecordIterations));
  return command;
}

bool BookingAgent::auction_step(const AgentView& view) {
  const std::int64_t now = view.iteration;
  if (!bidding_) return false;
  const bool heard_anyone = gather_claims(book_, self_, now, claims_);
  const auto allowed = [&](const TaskChargePlan& plan) {
    for (const HeardClaim& c : claims_on(claims_, static_cast<std::int32_t>(plan.treasure.index())))
      if (beats(c.bid, static_cast<std::size_t>(c.robot), plan.rate, self_)) return false;
    return true;
  };
  const TreasureId before = claim_;
  if (claim_.valid()) {
    // A held claim is defended with its rate this iteration, the bid begin() published, so
    // rivals that heard this iteration's records judge the same pair of bids.
    const TaskChargePlan* held = options_.plan(claim_);
    if (held == nullptr || !allowed(*held))
      claim_ = TreasureId{};
    else
      claim_rate_ = held->rate;
  }
  if (!claim_.valid()) claim_rate_ = 0.0;
  if (!claim_.valid()) {
    const TaskChargePlan* best = options_.best(allowed);
    if (best != nullptr) {
      claim_ = best->treasure;
      claim_rate_ = best->rate;
      if (!heard_anyone) ++self_assignments_;
    }
  }
  if (claim_ != before) ++claim_changes_, claim_since_ = now, claim_round_ = round_;
  return claim_ != before;
}

bool BookingAgent::rebid(const AgentView& view) {
  ++round_;
  if (begun_charge_ || !book_.take_claim_news() || !auction_step(view)) return false;
  update_booking(view);
  book_.publish(own_record(view));
  return true;
}

Command BookingAgent::finish(const AgentView& view, Command begun) {
  Command command = begun;
  if (command.kind != Command::Kind::kKeep) return command;
  const Task& task = view.own.task;
  const bool holds_world_claim = task.kind == Task::Kind::kTreasure && !view.own.carrying.valid();
  // A claim won this iteration is fetched from the next one on, once its record has travelled
  // a whole iteration's rounds: rivals a few hops away would otherwise fetch the site too
  // before hearing of it.
  const bool claim_announced = claim_.valid() && claim_since_ < view.iteration;
  if (claim_announced && !(holds_world_claim && task.treasure == claim_))
    command = Command::fetch(claim_);
  else if (holds_world_claim && task.treasure != claim_)
    command = Command::release();
  deadlock_with_ = deadlocks_.check(view, book_, self_, command);
  reconnector_.maintain(view, book_, self_, claim_.valid(), command);
  return command;
}

void BookingAgent::add_counters(PolicyCounters& total) const {
  // In the run summary's counter keys (metrics/run_metrics.cpp): booked charges and early
  // top-ups are its planned recharges.
  total["claim_changes"] += static_cast<double>(claim_changes_);
  total["self_assignments"] += static_cast<double>(self_assignments_);
  total["reconnections"] += static_cast<double>(reconnector_.reconnections_started());
  total["planned_recharges"] += static_cast<double>(charges_booked_);
  total["forced_recharges"] += static_cast<double>(forced_charges_);
  total["station_yields"] += static_cast<double>(yields_);
}

namespace {

// The highest site value and the shortest straight carry leg of `scenario`.
std::pair<double, double> site_bounds(const Scenario& scenario) {
  const ScenarioDef& def = scenario.def();
  double max_value = 0.0;
  double min_carry_m = def.sites.treasures.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < def.sites.treasures.size(); ++j) {
    max_value = std::max(max_value, def.sites.treasures[j].value);
    min_carry_m = std::min(min_carry_m, scenario.treasure_carry_m(j));
  }
  return {max_value, min_carry_m};
}

}  // namespace

BookingPolicy::BookingPolicy(const Model& model, std::uint64_t seed)
    : AgentHost(
          "booking", model, seed,
          [seeds = seed_estimates_for_team(model.scenario(), model.planner()),
           bounds = site_bounds(model.scenario()),
           budget = analyze_energy_budget(model.scenario(), model.planner()),
           bins = std::make_shared<const std::vector<StationId>>(bin_stations(model.scenario())),
           seed](std::size_t i) {
            return BookingAgent(i, Rng(seed, RngPurpose::kDeadlockNoise, i), bounds.first,
                                bounds.second, seeds[i].avg_task_energy_pct, duty_robots(budget),
                                budget.feasible, bins);
          }) {}

void BookingPolicy::observe(const PolicyView& view, const std::vector<Command>&) {
  deadlocks_.observe_agents(view, [&](std::size_t i) { return agent(i).deadlock_with(); });
}

void BookingPolicy::add_world_counters(PolicyCounters& total) const {
  deadlocks_.add_counters(total);
}

}  // namespace endure
