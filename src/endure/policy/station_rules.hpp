// The station rules energy-aware's agents and the centralized planner share: beside which
// station a robot with nothing to do parks, and which of two robots bound for one station on a
// planned charge turns back. Each policy supplies what it knows (records or the true world).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "endure/core/ids.hpp"
#include "endure/core/vec2.hpp"

namespace endure {

class Scenario;
class PathPlanner;

/// Robots within this distance (m) of a station count as living off it.
inline constexpr double kResidentRadiusM = 0.8;
/// What one resident adds to a station's score in home_station(): about one charge of waiting
/// (20% of static drain at the paper's rates), against the travel energy, which is paid once.
inline constexpr double kResidentCostPct = 20.0;

/// The station robot `robot` at `position` with `energy_pct` parks beside: among `candidates`
/// (station indices) in service that it can reach with E_min to spare, the one with the least
/// residents(s) x kResidentCostPct + travel energy (ties: the first), so that stations share the
/// team's charging; `fallback` if none qualifies.
StationId home_station(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                       Vec2 position, double energy_pct, std::span<const std::int32_t> candidates,
                       StationId fallback, const std::function<bool(std::size_t)>& in_service,
                       const std::function<double(std::size_t)>& residents);

/// Never more robots heading to a station than it can serve (Algorithm 1): a robot on its way
/// to a planned charge gives way to another bound for the same station if that one has less
/// energy (ties: the lower id). True if robot `self` with `energy_pct` gives way to `other`.
inline bool gives_way_to(double energy_pct, std::size_t self, double other_energy_pct,
                         std::size_t other) {
  return other_energy_pct < energy_pct || (other_energy_pct == energy_pct && other < self);
}

}  // namespace endure
