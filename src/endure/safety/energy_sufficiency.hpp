// The energy-sufficiency layer (`safety.energy_sufficiency`): beneath every policy, as the
// collision barrier is, it overrides a robot's task only when the robot could otherwise no longer
// reach a station with its reserve E_min, given the stations' bookings. A discrete-time energy
// barrier in the sense of Notomista and Egerstedt's persistification and Fouad and Beltrame's
// energy sufficiency; the guarantee and its assumptions are in docs/energy-sufficiency.md.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "endure/core/ids.hpp"
#include "endure/core/vec2.hpp"
#include "endure/world/command.hpp"

namespace endure {

class Scenario;
class PathPlanner;
struct WorldState;

/// Energy (pct) an occupant must hold above the critical waiting robot before it gives the pad
/// up to it: the hysteresis that stops two robots handing the pad back and forth every iteration.
inline constexpr double kSufficiencyYieldHysteresisPct = 10.0;
/// Iterations a robot leaving the pad takes to clear it (about 0.15 m at cruise); the next one's
/// drive from its waiting slot is counted on top.
inline constexpr double kSufficiencyPadClearIterations = 30.0;

/// What the layer did, summed over a run.
struct SufficiencyStats {
  std::int64_t sent_to_charge = 0;  ///< commands replaced by a charge at the safest station
  std::int64_t kept_booking = 0;    ///< commands that would have dropped a needed booking, dropped
  std::int64_t yields = 0;          ///< occupants stopped early for a waiting robot in danger
  std::int64_t overrides() const { return sent_to_charge + kept_booking + yields; }
};

/// The most robot `robot`'s slack (below) can fall in one iteration while it is not bound for a
/// station: its worst drain (alpha + gamma + beta v_max dt) plus the growth of its way to a
/// station when it drives v_max dt away from it, doubled for the iteration the override takes.
double sufficiency_margin_pct(const Scenario& scenario, std::size_t robot);

/// Iterations a booking ahead of a robot keeps the pad from it at most: the charge it is owed,
/// capped by the hysteresis the yield rule allows (kSufficiencyYieldHysteresisPct at the net
/// charge rate), plus the swap (the pad clearing and the drive from a waiting slot).
double booked_hold_iterations(const Scenario& scenario, std::size_t robot, double owed_iterations);

/// Per station, the iterations a newcomer expects to wait by its bookings: the robots whose task
/// is a charge there (on the pad, queued or on their way), each for booked_hold_iterations().
/// Stations out of service get infinity.
void booked_waits(const Scenario& scenario, const WorldState& world,
                  std::vector<double>& wait_iterations);

/// Robot `robot`'s slack (pct) toward station s from `position`: energy_pct less E_min, less the
/// energy to drive there along the planned path at cruise speed, less alpha times the wait.
double station_slack_pct(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                         Vec2 position, double energy_pct, StationId s, double wait_iterations);

/// The station with the most slack for the robot (ties: the lower index), and that slack.
/// Invalid station and -infinity if none is in service (wait_iterations infinite).
struct SafestStation {
  StationId station;
  double slack_pct = 0.0;
};
/// Only the stations within the distance the nearest station's slack leaves can beat it, so
/// only those are planned (found from the scenario's station grid).
SafestStation safest_station(const Scenario& scenario, const PathPlanner& planner,
                             std::size_t robot, Vec2 position, double energy_pct,
                             std::span<const double> wait_iterations);
/// The same answer by planning every station: the reference safest_station() is tested against.
SafestStation safest_station_reference(const Scenario& scenario, const PathPlanner& planner,
                                       std::size_t robot, Vec2 position, double energy_pct,
                                       std::span<const double> wait_iterations);

/// Whether `command` leaves robot i bound for a station in service (a charge task that names
/// one and is not ending on the pad this iteration).
bool leaves_robot_booked(const WorldState& world, std::size_t i, const Command& command);

/// The layer: filter() rewrites the policy's commands before the world applies them.
///  1. Yield: an occupant charging at station s stops (charge to its present level) when the
///     waiting robot the pad would go to next cannot wait out its charge with E_min left, and the
///     occupant holds at least kSufficiencyYieldHysteresisPct more energy.
///  2. Per alive robot in index order: a command that leaves it bound for a station in service
///     passes. Otherwise, if its slack at the safest station (bookings as of this iteration,
///     including the ones this filter made) is below sufficiency_margin_pct(), the command is
///     dropped when the robot already holds a booking (it keeps it), else replaced by a charge to
///     full at that station (a carried load is then dropped, as any charge command does).
class EnergySufficiencyFilter {
 public:
  void filter(const Scenario& scenario, const PathPlanner& planner, const WorldState& world,
              std::span<Command> commands);
  const SufficiencyStats& stats() const { return stats_; }

 private:
  void yield_pads(const Scenario& scenario, const PathPlanner& planner, const WorldState& world,
                  std::span<Command> commands);

  SufficiencyStats stats_;
  std::vector<double> wait_iterations_;  ///< per station, scratch
  std::vector<std::size_t> yielded_;     ///< occupants yield_pads() stopped this iteration
};

}  // namespace endure
