// The booking policy's station timeline and its task-then-charge plans.
#include "endure/policy/booking_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/energy/energy.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"

namespace endure {

namespace {

// A charge that never completes is booked for this long (iterations): long enough to keep
// others planning around it, short enough to stay far from overflow.
constexpr std::int64_t kEndlessChargeIterations = 1'000'000;

// The earliest start >= from in `placed` (one station's bookings, by start) for `duration`
// iterations, skipping robot `self`'s own booking.
std::int64_t first_gap(std::span<const StationBooking> placed, std::int64_t from,
                       std::int64_t duration, std::int32_t self) {
  std::int64_t start = from;
  for (const StationBooking& b : placed) {
    if (b.robot == self || b.end <= start) continue;
    if (b.start >= start + duration) break;  // the gap before b fits
    start = b.end;
  }
  return start;
}

}  // namespace

bool books_first(const StationBooking& a, const StationBooking& b) {
  if (a.on_pad != b.on_pad) return a.on_pad;
  if (a.slack_pct != b.slack_pct) return a.slack_pct < b.slack_pct;
  return a.robot < b.robot;
}

void StationTimeline::rebuild(std::span<const StationBooking> bookings, std::size_t stations,
                              std::int64_t now) {
  order_.clear();
  for (const StationBooking& b : bookings)
    if (b.station >= 0 && static_cast<std::size_t>(b.station) < stations && b.end > now &&
        b.end > b.start)
      order_.push_back(b);
  std::sort(order_.begin(), order_.end(), [](const StationBooking& a, const StationBooking& b) {
    if (a.station != b.station) return a.station < b.station;
    return books_first(a, b);
  });
  // Station by station (order_ holds them in runs), each run placed in books_first order.
  placed_.clear();
  for (std::size_t first = 0; first < order_.size();) {
    const std::int32_t s = order_[first].station;
    const auto begin = static_cast<std::ptrdiff_t>(placed_.size());
    for (; first < order_.size() && order_[first].station == s; ++first) {
      StationBooking b = order_[first];
      const std::span<const StationBooking> here(placed_.data() + begin,
                                                 placed_.size() - static_cast<std::size_t>(begin));
      const std::int64_t duration = b.end - b.start;
      b.start = first_gap(here, b.start, duration, b.robot);
      b.end = b.start + duration;
      const auto at = std::upper_bound(
          placed_.begin() + begin, placed_.end(), b,
          [](const StationBooking& x, const StationBooking& y) { return x.start < y.start; });
      placed_.insert(at, b);
    }
  }
}

const StationBooking* StationTimeline::resolved(std::int32_t robot) const {
  for (const StationBooking& b : placed_)
    if (b.robot == robot) return &b;
  return nullptr;
}

std::span<const StationBooking> StationTimeline::at(std::size_t station) const {
  const auto s = static_cast<std::int32_t>(station);
  const auto first =
      std::lower_bound(placed_.begin(), placed_.end(), s,
                       [](const StationBooking& b, std::int32_t x) { return b.station < x; });
  auto last = first;
  while (last != placed_.end() && last->station == s) ++last;
  return {placed_.data() + (first - placed_.begin()), static_cast<std::size_t>(last - first)};
}

std::int64_t StationTimeline::earliest_start(std::size_t station, std::int64_t from,
                                             std::int64_t duration, std::int32_t self) const {
  return first_gap(at(station), from, duration, self);
}

std::int64_t charge_iterations(const Scenario& scenario, std::size_t robot, double from_pct) {
  const RobotParamsDef& p = scenario.robot(robot);
  const double net = p.charge_pct - p.static_drain_pct;
  if (!(net > 0.0)) return kEndlessChargeIterations;
  const double owed = std::max(0.0, p.battery_capacity_pct - std::max(0.0, from_pct));
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(owed / net)), 1,
                                  kEndlessChargeIterations);
}

TaskChargePlan plan_task_then_charge(const Scenario& scenario, const PathPlanner& planner,
                                     std::size_t robot, const TreasureOption& option,
                                     double energy_pct, std::int64_t now,
                                     const StationTimeline& timeline, double margin_pct) {
  const Vec2 bin_m =
      scenario.def().sites.bins[scenario.treasure_bin(option.treasure.index()).index()].position_m;
  return plan_task_then_charge(scenario, planner, robot, option, energy_pct, now, timeline,
                               margin_pct, nearest_station(scenario, bin_m));
}

std::vector<StationId> bin_stations(const Scenario& scenario) {
  std::vector<StationId> out;
  for (const BinDef& bin : scenario.def().sites.bins)
    out.push_back(nearest_station(scenario, bin.position_m));
  return out;
}

TaskChargePlan plan_task_then_charge(const Scenario& scenario, const PathPlanner& planner,
                                     std::size_t robot, const TreasureOption& option,
                                     double energy_pct, std::int64_t now,
                                     const StationTimeline& timeline, double margin_pct,
                                     StationId after) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& params = scenario.robot(robot);
  const std::size_t j = option.treasure.index();
  const std::size_t bin = scenario.treasure_bin(j).index();
  const Vec2 bin_m = def.sites.bins[bin].position_m;
  TaskChargePlan plan;
  plan.treasure = option.treasure;
  plan.station = after;
  const Vec2 pad = def.sites.stations[plan.station.index()].position_m;
  const double speed = cruise_speed_mps(scenario, robot);
  const double drive_m =
      planner.has_obstacles() ? planner.path_length_m(bin_m, pad) : scenario.bin_to_station_m(bin);
  const double drive_iterations = travel_iterations(drive_m, speed, def.dt_s);
  const double drive_pct = travel_energy_pct(params, drive_m, speed, def.dt_s, false);
  const double trip_pct = option.tau_pct + option.carry_pct;
  const double arrival_pct = energy_pct - trip_pct - drive_pct;
  plan.arrival =
      now + static_cast<std::int64_t>(std::ceil(option.task_iterations + drive_iterations));
  const std::int64_t duration = charge_iterations(scenario, robot, arrival_pct);
  plan.charge_start = timeline.earliest_start(plan.station.index(), plan.arrival, duration,
                                              static_cast<std::int32_t>(robot));
  plan.charge_end = plan.charge_start + duration;
  const auto wait = static_cast<double>(plan.charge_start - plan.arrival);
  plan.start_pct = arrival_pct - wait * params.static_drain_pct;
  const double net = params.charge_pct - params.static_drain_pct;
  const double owed_pct = std::max(trip_pct, params.battery_capacity_pct - arrival_pct);
  const double share = owed_pct > 0.0 ? trip_pct / owed_pct : 1.0;
  const double energy_iterations = net > 0.0 ? (trip_pct + share * drive_pct) / net : 0.0;
  plan.cost_iterations =
      std::max(1.0, option.task_iterations + energy_iterations + share * (drive_iterations + wait));
  plan.rate = def.sites.treasures[j].value / plan.cost_iterations;
  plan.feasible = std::isfinite(plan.rate) && energy_pct > def.policy.min_energy_pct &&
                  plan.start_pct >= def.policy.arrival_reserve_pct + margin_pct;
  return plan;
}

TaskChargePlan plan_charge_now(const Scenario& scenario, const PathPlanner& planner,
                               std::size_t robot, Vec2 position, double energy_pct,
                               std::int64_t now, const StationTimeline& timeline,
                               std::span<const std::uint8_t> in_service) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& params = scenario.robot(robot);
  const double speed = cruise_speed_mps(scenario, robot);
  // The stations within energy reach (the nearest one if none is).
  thread_local std::vector<std::int32_t> candidates;
  scenario.stations_within(position, energy_reach_m(scenario, robot, energy_pct), candidates);
  if (candidates.empty())
    candidates.assign(1, static_cast<std::int32_t>(nearest_station(scenario, position).index()));
  TaskChargePlan best;
  best.start_pct = -std::numeric_limits<double>::infinity();
  for (const std::int32_t s32 : candidates) {
    const auto s = static_cast<std::size_t>(s32);
    if (!in_service[s]) continue;
    const double drive_m = planner.path_length_m(position, def.sites.stations[s].position_m);
    const double drive_pct = travel_energy_pct(params, drive_m, speed, def.dt_s, false);
    TaskChargePlan plan;
    plan.station = StationId{s};
    plan.arrival =
        now + static_cast<std::int64_t>(std::ceil(travel_iterations(drive_m, speed, def.dt_s)));
    const double arrival_pct = energy_pct - drive_pct;
    const std::int64_t duration = charge_iterations(scenario, robot, arrival_pct);
    plan.charge_start =
        timeline.earliest_start(s, plan.arrival, duration, static_cast<std::int32_t>(robot));
    plan.charge_end = plan.charge_start + duration;
    plan.start_pct = arrival_pct - static_cast<double>(plan.charge_start - plan.arrival) *
                                       params.static_drain_pct;
    plan.feasible = plan.start_pct > 0.0;
    // First the stations it reaches alive, then the earliest slot; none alive: the most energy.
    const bool better = plan.feasible != best.feasible
                            ? plan.feasible
                            : (plan.feasible ? plan.charge_start < best.charge_start
                                             : plan.start_pct > best.start_pct);
    if (!best.station.valid() || better) best = plan;
  }
  return best;
}

}  // namespace endure
