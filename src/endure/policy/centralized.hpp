// The centralized reference policy (issue 3, item 8): what global knowledge buys. Every
// iteration a central planner that sees the whole world gives the idle robots an optimal
// assignment to the free treasures on the energy-aware policy's utilities (paper eq. 2,
// Hungarian method), and runs the same recharging planner (paper Algorithm 1) on exact inputs.
#pragma once

#include <cstdint>
#include <vector>

#include "endure/policy/energy_planning.hpp"
#include "endure/policy/policy.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

/// Among the assignments that keep the most idle robots busy, the one with the highest total
/// utility; robots left without a feasible task park beside a station (as energy-aware does).
class CentralizedPolicy final : public Policy {
 public:
  explicit CentralizedPolicy(const Scenario& scenario);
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

  bool initialized_ = false;
  std::vector<Track> tracks_;
  std::vector<std::vector<TreasureOption>> options_;  ///< per robot, this iteration
  std::int64_t assignments_solved_ = 0;
  std::int64_t planned_recharges_ = 0;
  std::int64_t forced_recharges_ = 0;
};

}  // namespace endure
