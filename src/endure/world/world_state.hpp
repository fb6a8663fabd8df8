// WorldState: everything that changes during a run, as one column per robot (Robotarium style),
// beside the immutable Scenario. Only the simulation's stages write it; policies read it.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "endure/core/ids.hpp"
#include "endure/core/vec2.hpp"

namespace endure {

class Scenario;

/// The robot state machine of paper-spec.md. Every iteration counts in exactly one state.
enum class RobotState : std::uint8_t {
  kIdle,
  kGoToTreasure,
  kGoToBin,
  kGoToCharger,
  kWaitForCharger,
  kCharging,
  kEscapingDeadlock,
  kReconnecting,
  kDead,
};
inline constexpr std::size_t kRobotStateCount = 9;

/// snake_case name, as used in JSON keys and CSV columns ("go_to_charger").
std::string_view to_string(RobotState state);

/// What a robot is committed to. Escaping a deadlock and reconnecting are detours on top of it.
struct Task {
  enum class Kind : std::uint8_t {
    kNone,      ///< available for allocation
    kTreasure,  ///< fetch from `treasure`, then deliver to the nearest bin
    kCharge,    ///< charge at `station` up to `charge_to_pct`; no station yet: wait in place
  };
  Kind kind = Kind::kNone;
  TreasureId treasure;
  StationId station;
  double charge_to_pct = 0.0;
};

/// A drive to a point while a robot has no task: to reconnect (paper Sec. 2.4), or to park
/// off a station's pad and out of the way while it has nothing feasible to do.
enum class Detour : std::uint8_t { kNone, kReconnect, kPark };

/// Per-robot columns. Index i is RobotId{i}.
struct RobotColumns {
  std::vector<Pose> pose;
  std::vector<double> energy_pct;
  std::vector<RobotState> state;
  std::vector<Task> task;
  std::vector<TreasureId> carrying;   ///< treasure site the carried item came from, or invalid
  std::vector<double> carried_value;  ///< value of the carried item (fixed at pick-up)
  std::vector<BinId> bin;             ///< delivery bin chosen at pick-up (nearest)
  std::vector<std::int64_t> escape_until_iteration;  ///< escaping while iteration < this
  std::vector<Vec2> escape_goal_m;
  std::vector<Detour> detour;  ///< a drive to detour_goal_m while the robot has no task
  std::vector<Vec2> detour_goal_m;
  std::vector<std::uint8_t> alive;  ///< 1 until the battery first reaches 0

  std::size_t size() const { return pose.size(); }
  void resize(std::size_t n);
};

/// A treasure site's changing part: whether it offers a treasure now (paper: persistent source).
struct TreasureSiteState {
  bool available = true;
  std::int64_t respawn_at_iteration = 0;  ///< when unavailable: offers again at this iteration
  std::int64_t picked_up = 0;             ///< pick-ups so far
  std::int64_t delivered = 0;             ///< of those, delivered to a bin
};

/// A recharging station serves one robot at a time; the others queue near it (FIFO).
struct StationState {
  RobotId occupant;  ///< charging now, or called from the queue and approaching the pad
  bool occupant_charging = false;  ///< occupant has reached the pad and is charging
  std::vector<RobotId>
      queue;               ///< arrived and waiting, in arrival order; served lowest energy first
  bool in_service = true;  ///< false during a scenario's faults.station_outages
};

struct WorldState {
  std::int64_t iteration = 0;
  RobotColumns robots;
  std::vector<TreasureSiteState> treasures;
  std::vector<StationState> stations;
  // Running totals the invariants check against (delivered value == sum of delivered values).
  std::int64_t treasures_delivered = 0;
  double treasure_value_delivered = 0.0;
  std::int64_t treasures_dropped = 0;  ///< loads abandoned by robots sent to charge
  std::int64_t treasures_lost = 0;     ///< loads lost with robots that died carrying them
};

/// A fresh world at iteration 0: poses from the scenario (or drawn from `seed`), full batteries.
/// Throws InputError if random poses cannot be placed.
WorldState make_world(const Scenario& scenario, std::uint64_t seed);

/// Robots that go to site `j` now (task kTreasure on j, not yet carrying): the site's claimants.
std::vector<RobotId> claimants_of(const WorldState& world, TreasureId j);

/// For every station, 1 if it is in service and no robot charges at, queues at or is heading to
/// it; one pass over the robots.
std::vector<std::uint8_t> free_stations(const WorldState& world);
/// Per treasure, 1 if claimants_of() it is non-empty, in one pass over the robots.
std::vector<std::uint8_t> claimed_treasures(const WorldState& world);

}  // namespace endure
