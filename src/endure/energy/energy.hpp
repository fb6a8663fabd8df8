// Energy: the paper's drain and recharge model (paper eqs. 3 and 4), per robot, in percent of
// battery, and the predictions that policies make from it.
#pragma once

#include <span>

#include "endure/core/vec2.hpp"
#include "endure/world/events.hpp"

namespace endure {

class Scenario;
struct WorldState;
struct RobotParamsDef;

/// One iteration of paper eq. 3 (drain alpha + beta d + gamma carrying) and eq. 4 (+delta while
/// charging) for every alive robot, clamped to [0, E_max]; a robot reaching 0 dies.
/// `previous_poses` are the poses before this iteration's motion, to measure d (m).
/// Adds each robot's distance to `distance_m` (per-robot accumulator, same size).
void apply_energy(const Scenario& scenario, WorldState& world, std::span<const Pose> previous_poses,
                  std::span<double> distance_m, StepEvents& events);

/// Speed (m/s) that energy predictions assume: the SI controller's speed limit, capped by the
/// robot's own limit. Straight-line travel at this speed is what the controller does.
double cruise_speed_mps(const Scenario& scenario, std::size_t robot);

/// Predicted energy (pct) to travel `distance_m` at cruise speed: per iteration alpha (+gamma
/// when carrying) for distance / (speed dt) iterations, plus beta per metre (paper eq. 1).
double travel_energy_pct(const RobotParamsDef& params, double distance_m, double cruise_speed_mps,
                         double dt_s, bool carrying);

/// Predicted iterations to travel `distance_m` at cruise speed.
double travel_iterations(double distance_m, double cruise_speed_mps, double dt_s);

}  // namespace endure
