// The deadlock rules energy-aware's agents and the centralized planner share (paper Sec. 2.3):
// which robots can deadlock, which of two goes first, and where the other steps aside to.
#pragma once

#include <cstddef>

#include "endure/core/vec2.hpp"
#include "endure/scenario/scenario_def.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

/// States in which a robot drives toward a goal. Waiting robots move up their queue too, so
/// they count: two robots swapping places at a station deadlock like any other pair.
bool is_moving(RobotState s);

/// Who goes first when two robots block each other: a robot driving to a station (it can least
/// afford a delay) before one on any other errand, which goes before one waiting at a slot (it
/// has nowhere to be); then the one with less energy; then the lower id. True if a goes first.
bool right_of_way(RobotState state_a, double energy_a, std::size_t id_a, RobotState state_b,
                  double energy_b, std::size_t id_b);

/// A step aside `reach_m` long from p: perpendicular to the line from the other robot (at
/// heading `away_rad` from it), plus `noise_rad`, on whichever side the walls cut short less
/// (ties: the left); kept 0.15 m inside the arena.
Vec2 sidestep_goal(Vec2 p, double away_rad, double noise_rad, double reach_m,
                   const ArenaDef& arena);

}  // namespace endure
