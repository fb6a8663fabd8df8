// The booking policy's pure parts: the station schedule its agents agree on over the message
// network, and the plan of one task together with the charge after it. Functions of what a
// robot knows, so each can be tested on hand-built situations (docs/booking.md).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "endure/core/ids.hpp"
#include "endure/policy/energy_planning.hpp"

namespace endure {

class Scenario;
class PathPlanner;

/// One robot's booked charge at a station, as its record tells it: the pad for iterations
/// [start, end). `slack_pct` orders conflicts: energy it holds above the way to the station.
struct StationBooking {
  std::int32_t robot = -1;
  std::int32_t station = -1;
  std::int64_t start = 0;
  std::int64_t end = 0;
  double slack_pct = 0.0;
  bool on_pad = false;  ///< it charges there now: its booking is never moved
};

/// The conflict rule: booking a is placed before b when a's robot is on the pad, else when it
/// has less slack; ties: the lower robot id. Every agent applies it to what it heard, so agents
/// that heard the same bookings agree on the schedule.
bool books_first(const StationBooking& a, const StationBooking& b);

/// The agreed per-station timeline. Bookings are placed in books_first() order, each at the
/// earliest start at or after its requested one where it overlaps no booking placed before it.
class StationTimeline {
 public:
  /// Resolves `bookings` (any order; a robot at most once) over `stations` stations. Bookings
  /// that end at or before `now`, or name no station, are dropped.
  void rebuild(std::span<const StationBooking> bookings, std::size_t stations, std::int64_t now);
  /// The resolved booking of `robot`, or null if it has none.
  const StationBooking* resolved(std::int32_t robot) const;
  /// The earliest start at or after `from` at station s where a charge of `duration`
  /// iterations overlaps no resolved booking other than robot `self`'s.
  std::int64_t earliest_start(std::size_t station, std::int64_t from, std::int64_t duration,
                              std::int32_t self) const;
  /// The resolved bookings of station s, by start.
  std::span<const StationBooking> at(std::size_t station) const;

 private:
  std::vector<StationBooking> placed_;  ///< by station, then start (booked stations only)
  std::vector<StationBooking> order_;   ///< scratch: bookings in books_first order
};

/// One task and the charge after it, as robot `robot` plans them.
struct TaskChargePlan {
  TreasureId treasure;
  StationId station;              ///< where it charges after the delivery
  std::int64_t arrival = 0;       ///< iteration it reaches the station
  std::int64_t charge_start = 0;  ///< its slot there: the earliest free one from arrival
  std::int64_t charge_end = 0;
  double start_pct = 0.0;        ///< energy it holds when its charge starts
  double cost_iterations = 0.0;  ///< the time the task costs it, charge share included
  double rate = 0.0;             ///< value per iteration of cost_iterations
  bool feasible = false;         ///< it starts its charge with at least the arrival reserve
};

/// Task `option` (from evaluate_treasure_list) for robot `robot` holding `energy_pct` at
/// iteration `now`, then a charge to full at the station nearest the bin, in the first slot the
/// timeline leaves free. The cost: the trip's iterations, plus its energy converted to time at
/// the station's net charge rate, plus its share (its energy over the charge's) of the drive to
/// the station and the wait there. Feasible if the robot starts its charge with at least
/// arrival_reserve_pct and `margin_pct`, and holds more than E_min now.
TaskChargePlan plan_task_then_charge(const Scenario& scenario, const PathPlanner& planner,
                                     std::size_t robot, const TreasureOption& option,
                                     double energy_pct, std::int64_t now,
                                     const StationTimeline& timeline, double margin_pct);
/// The same with the station after the delivery given: `after` is the station nearest the
/// option's bin (nearest_station() of it; callers may keep it per bin).
TaskChargePlan plan_task_then_charge(const Scenario& scenario, const PathPlanner& planner,
                                     std::size_t robot, const TreasureOption& option,
                                     double energy_pct, std::int64_t now,
                                     const StationTimeline& timeline, double margin_pct,
                                     StationId after);

/// Per bin, its nearest station (nearest_station() of each bin).
std::vector<StationId> bin_stations(const Scenario& scenario);

/// A charge now: the station and slot robot `robot` at `position` with `energy_pct` reaches
/// first (its slot's start, ties: the lower station), among the stations in service
/// (`in_service[s]` != 0). Infeasible (feasible false) if it starts no charge with energy left.
TaskChargePlan plan_charge_now(const Scenario& scenario, const PathPlanner& planner,
                               std::size_t robot, Vec2 position, double energy_pct,
                               std::int64_t now, const StationTimeline& timeline,
                               std::span<const std::uint8_t> in_service);

/// Iterations a charge from `from_pct` to the robot's capacity takes at its net charge rate
/// (at least 1; a large number if charging does not outpace the static drain).
std::int64_t charge_iterations(const Scenario& scenario, std::size_t robot, double from_pct);

}  // namespace endure
