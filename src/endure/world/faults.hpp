// Fault injection: robots that fail at a given time or at random, stations out of
// service for a while. The scenario's faults section becomes a FaultSchedule once per run;
// apply_faults() is the first stage of every iteration. Message loss and delay live in comms/.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "endure/core/ids.hpp"
#include "endure/world/events.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

class Scenario;

/// Iteration index meaning "never".
inline constexpr std::int64_t kNeverIteration = std::numeric_limits<std::int64_t>::max();

/// The run's faults in iterations, fixed before the first step.
struct FaultSchedule {
  struct Outage {
    StationId station;
    std::int64_t from_iteration = 0;   ///< out of service from this iteration...
    std::int64_t until_iteration = 0;  ///< ...until just before this one
  };
  /// Per robot: the iteration at whose start it fails, or kNeverIteration.
  std::vector<std::int64_t> failure_iteration;
  std::vector<Outage> outages;
};

/// The schedule of `scenario`'s faults for a run keyed by `seed`. A time t_s maps to the first
/// iteration starting at or after it. A random failure time is drawn once per robot from the
/// stream (seed, kFaults, robot) as an exponential of rate faults.robot_failure_rate_per_s, so
/// a higher rate fails the same robots earlier; with several failure times the earliest counts.
FaultSchedule make_fault_schedule(const Scenario& scenario, std::uint64_t seed);

/// Stage, first in an iteration: robots due to fail die (kill_robot, so their claims, loads and
/// places at stations go as for an energy death; listed in events.failures as well as
/// events.deaths), and each station's in_service follows the outages. A station out of service
/// releases every robot on its pad, in its queue or heading to it. No-op for an empty schedule.
void apply_faults(const FaultSchedule& schedule, WorldState& world, StepEvents& events);

}  // namespace endure
