// The world's rules: applying policy commands, arrivals (pick-up, delivery, charging, queues),
// respawns and deaths. Each is a free function over WorldState; the simulation calls them in order.
#pragma once

#include <optional>
#include <span>

#include "endure/world/command.hpp"
#include "endure/world/events.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

class Scenario;

/// Distance (m) from a busy station within which an arriving robot joins its queue.
inline constexpr double kQueueJoinDistanceM = 0.5;
/// Radius (m) of the arc of waiting slots around a station.
inline constexpr double kQueueSlotSpacingM = 0.45;
/// Radius (m) of the arc of parking spots around a station.
inline constexpr double kParkSpacingM = 0.85;
/// Angle between neighbouring spots on an arc, and spots per arc before the next ring.
inline constexpr double kSpotArcStepDeg = 30.0;
inline constexpr std::size_t kSpotsPerArc = 3;
/// Waiting slots and parking spots keep this much (m) more than the obstacle clearance.
inline constexpr double kSpotObstacleMarginM = 0.05;
/// Parking spots per station.
inline constexpr std::size_t kParkSpotsPerStation = 3;

/// Applies one command per robot (dead robots ignore theirs). Commands that break a rule
/// (fetching while carrying, charging while carrying) are ignored and asserted in debug builds.
void apply_commands(const Scenario& scenario, WorldState& world, std::span<const Command> commands);

/// Pick-ups, deliveries, arrivals at stations, queue moves, end of charging and of escapes,
/// treasure respawns. Call after motion and energy, before the clock advances.
void resolve_arrivals(const Scenario& scenario, WorldState& world, StepEvents& events);

/// Marks robot i dead for the rest of the run: it stops, drops its claim, its load and its
/// place at a station (paper-spec.md, energy).
void kill_robot(WorldState& world, std::size_t i, StepEvents& events);

/// Sends robot i away from the station it charges at, queues at or heads to (an outage): its
/// charge task ends and the next robot in the queue is called. No-op without a charge task.
void release_from_station(WorldState& world, std::size_t i);

/// Recomputes robot i's state from its task, detours and station position.
void refresh_state(WorldState& world, std::size_t i);

/// Where robot i should drive now (m), or nothing to hold still.
std::optional<Vec2> robot_target(const Scenario& scenario, const WorldState& world, std::size_t i);

/// Position (m) of waiting slot k of station s: on an arc around it, facing away from the walls.
Vec2 queue_slot_position(const Scenario& scenario, StationId s, std::size_t k);

/// Position (m) of parking spot k of station s: on a wider arc, between the waiting slots'
/// radii, so neither blocks the other's way to the pad.
Vec2 park_position(const Scenario& scenario, StationId s, std::size_t k);

/// Index of the station nearest to p.
StationId nearest_station(const Scenario& scenario, Vec2 p);

/// Index of the bin nearest to p.
BinId nearest_bin(const Scenario& scenario, Vec2 p);

}  // namespace endure
