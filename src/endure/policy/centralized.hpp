// The centralized reference policy: what global knowledge buys. Every
// iteration a central planner that sees the whole world gives the idle robots an optimal
// assignment to the free treasures on the energy-aware policy's utilities (paper eq. 2,
// Hungarian method), and runs the same recharging planner (paper Algorithm 1) on exact inputs.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "endure/policy/energy_planning.hpp"
#include "endure/policy/policy.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

/// Among the assignments that keep the most idle robots busy, the one with the highest total
/// utility; robots left without a feasible task park beside a station (as energy-aware does).
class CentralizedPolicy final : public WholeWorldPolicy {
 public:
  explicit CentralizedPolicy(const Model& model);
  std::string_view name() const override { return "centralized"; }
  void decide(const PolicyView& view, std::vector<Command>& commands) override;
  PolicyCounters counters() const override;

 private:
  /// What the planner tracks per robot to keep Algorithm 1's running estimates.
  using Track = EstimateTracker;

  void update_estimates(const PolicyView& view, std::size_t i);
  StationChoice best_station(const PolicyView& view, std::size_t i) const;
  RechargeInputs recharge_inputs(const PolicyView& view, std::size_t i) const;
  void maybe_recharge(const PolicyView& view, std::size_t i, const RechargeInputs& in,
                      std::vector<Command>& commands);
  void assign_treasures(const PolicyView& view, const std::vector<std::size_t>& pool,
                        std::vector<Command>& commands);

  /// What every robot's decision reads of the team, gathered once per iteration.
  struct TeamState {
    std::int64_t alive_robots = 0;
    std::int64_t stations = 0;       ///< in service
    std::int64_t free_stations = 0;  ///< in service and nobody bound to them
    /// Alive robots without a charge task, by (energy, index): Algorithm 1's ranking.
    std::vector<std::pair<double, std::size_t>> by_energy;
    /// Per station, the robots bound to it (ascending) and the iterations of charging each is
    /// owed; owed_iterations sums them in that order.
    std::vector<std::vector<std::pair<std::size_t, double>>> bound;
    std::vector<double> owed_iterations;
  };
  void gather_team_state(const PolicyView& view);
  double owed_wait(std::size_t i, StationId s) const;

  TeamState team_;
  mutable std::vector<std::int32_t> near_stations_;  ///< scratch of best_station()
  std::vector<Track> tracks_;
  /// Whether robot i's option on treasure j is feasible this iteration (false beyond reach).
  bool feasible(std::size_t i, TreasureId j) const;

  std::vector<std::vector<std::int32_t>> near_;       ///< per robot, sites within energy reach
  std::vector<std::vector<TreasureOption>> options_;  ///< per robot, one per near_ site
  std::int64_t assignments_solved_ = 0;
  std::int64_t planned_recharges_ = 0;
  std::int64_t forced_recharges_ = 0;
};

}  // namespace endure
