// The centralized reference policy: what global knowledge buys. Every iteration a central
// planner that sees the whole world makes energy-aware's decisions on exact inputs: the
// recharging planner (paper Algorithm 1), an optimal assignment of the idle robots to the free
// treasures on the energy-aware utilities (paper eq. 2, Hungarian method), deadlock escapes
// (paper Sec. 2.3) from the true poses, and a station schedule from the true bookings (the
// energy-sufficiency rule, safety/energy_sufficiency.hpp).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "endure/core/rng.hpp"
#include "endure/policy/energy_aware.hpp"
#include "endure/policy/energy_planning.hpp"
#include "endure/policy/policy.hpp"
#include "endure/safety/energy_sufficiency.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

/// Among the assignments that keep the most idle robots busy, the one with the highest total
/// utility; robots left without a feasible task park beside a station (as energy-aware does).
/// Then two robots blocking each other for deadlock_time_s are parted (the one without right of
/// way steps aside, as energy-aware's agents do), and the commands pass the station schedule:
/// a robot that could no longer reach a station with E_min given every booking is sent to the
/// safest one, and an occupant gives the pad up to a waiting robot in danger.
class CentralizedPolicy final : public WholeWorldPolicy {
 public:
  explicit CentralizedPolicy(const Model& model, std::uint64_t seed = 0);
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
  /// Robot i's options on every site within its energy reach (near_[i], options_[i]).
  void score_treasures(const PolicyView& view, std::size_t i, const RechargeInputs& in);
  /// Robot i's option on the treasure of its task only.
  void score_own_treasure(const PolicyView& view, std::size_t i, const RechargeInputs& in);
  /// energy-aware's give-way rule on the true bookings: robot i, driving to a planned charge,
  /// turns back to park when a robot with less energy is bound for the same station.
  void give_way_en_route(const PolicyView& view, std::size_t i, std::vector<Command>& commands);
  /// The station robot i parks beside: energy-aware's home station on the true residents.
  StationId home_station(const PolicyView& view, std::size_t i) const;
  /// Deadlock escapes on the true poses and states (energy-aware's rule, whole-world).
  void part_deadlocks(const PolicyView& view, std::vector<Command>& commands);

  /// What every robot's decision reads of the team, gathered once per iteration.
  struct TeamState {
    std::int64_t alive_robots = 0;
    std::int64_t stations = 0;       ///< in service
    std::int64_t free_stations = 0;  ///< in service and nobody bound to them
    /// Alive robots without a charge task, by (energy, index): Algorithm 1's ranking.
    std::vector<std::pair<double, std::size_t>> by_energy;
    /// Per station, the robots bound to it (ascending) and the iterations each may hold the pad
    /// under the station schedule (booked_hold_iterations); hold_iterations sums them in order.
    std::vector<std::vector<std::pair<std::size_t, double>>> bound;
    std::vector<double> hold_iterations;
    /// Per station, the alive robots bound to it or within kResidentRadiusM of its pad.
    std::vector<double> residents;
  };
  void gather_team_state(const PolicyView& view);
  double queue_wait(std::size_t i, StationId s) const;

  TeamState team_;
  mutable std::vector<std::int32_t> near_stations_;  ///< scratch of best_station()
  std::vector<Track> tracks_;
  /// Whether robot i's option on treasure j is feasible this iteration (false beyond reach).
  bool feasible(std::size_t i, TreasureId j) const;

  std::vector<std::vector<std::int32_t>> near_;       ///< per robot, sites within energy reach
  std::vector<std::vector<TreasureOption>> options_;  ///< per robot, one per near_ site
  /// Per robot, the robots too close to it and the iteration each came too close.
  std::vector<std::vector<std::pair<std::int32_t, std::int64_t>>> close_since_;
  /// Per robot, where it was when it last moved deadlock_distance_m, and when: a robot still
  /// near that spot deadlock_time_s later is stuck (the true poses tell it; agents cannot).
  std::vector<Vec2> anchor_m_;
  std::vector<std::int64_t> anchor_iteration_;
  std::vector<Rng> noise_;  ///< per robot, the escape angle's noise
  std::vector<std::pair<std::int32_t, std::int32_t>> detections_;  ///< this iteration's
  DeadlockMonitor deadlocks_;
  EnergySufficiencyFilter schedule_;
  std::int64_t assignments_solved_ = 0;
  std::int64_t planned_recharges_ = 0;
  std::int64_t forced_recharges_ = 0;
  std::int64_t turned_back_ = 0;
  /// Per robot, 1 while its charge task is a planned (not forced) one of maybe_recharge().
  std::vector<std::uint8_t> planned_charge_;
  /// Per robot, 1 if it counts in team_.residents of station s: bound to s or near its pad.
  bool resides_at(const PolicyView& view, std::size_t k, std::size_t s) const;
};

}  // namespace endure
