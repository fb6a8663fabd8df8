// Shared by the plain planning functions (energy_planning.cpp) and their nearest-first variants
// (energy_planning_nearest.cpp); not part of the library's interface.
#pragma once

#include <cstddef>
#include <functional>
#include <utility>

#include "endure/core/vec2.hpp"
#include "endure/policy/energy_planning.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure::energy_planning_detail {

/// Treasure site j as robot `robot` at `position` sees it (paper eqs. 1-2).
TreasureOption evaluate_treasure(const Scenario& scenario, const PathPlanner& planner,
                                 std::size_t robot, Vec2 position, double energy_pct,
                                 double extra_reserve_pct, std::size_t j);

/// Station `id` as a robot with `params` at `position` sees it, and what it costs: travel energy
/// plus alpha times the expected wait.
std::pair<StationChoice, double> station_cost(
    const Scenario& scenario, const PathPlanner& planner, const RobotParamsDef& params,
    double speed, Vec2 position, StationId id,
    const std::function<double(StationId)>& wait_iterations);

/// The first ring of a nearest-first site search: about two site spacings at the scenario's
/// site density.
double first_ring_m(const ScenarioDef& def);

}  // namespace endure::energy_planning_detail
