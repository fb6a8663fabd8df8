// The paper's energy-aware policy (Latif et al., SWARM 2022), all four parts: the recharging
// planner (Algorithm 1), the utility-based distributed auction with consensus (eq. 2,
// Algorithm 2), deadlock detection and escape (Sec. 2.3) and connectivity maintenance
// (Sec. 2.4). Each robot runs its own agent that sees only its own state, the static map and
// the records that reached it over the communication graph (policy/robot_records.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "endure/comms/message_network.hpp"
#include "endure/core/rng.hpp"
#include "endure/policy/energy_planning.hpp"
#include "endure/policy/policy.hpp"
#include "endure/policy/robot_records.hpp"

namespace endure {

/// Records older than this many iterations are not trusted for claims or station plans: the
/// robot that wrote them may have moved on, died or been cut off.
inline constexpr std::int64_t kStaleRecordIterations = 30;
/// With a record horizon (comms.record_horizon_hops > 0), records older than this are forgotten,
/// so an agent holds what it heard in the last 10 s near it, not everyone it ever met. Longer
/// than kStaleRecordIterations: connectivity maintenance drives back to robots no longer heard.
inline constexpr std::int64_t kForgetIterations = 10 * kStaleRecordIterations;

/// Iterations a robot leaving the pad takes to clear it for the next one (about 0.15 m at
/// cruise); the next robot's drive from its slot is counted on top.
inline constexpr double kPadClearIterations = 30.0;
/// Robots within this distance (m) of a station count as living off it.
inline constexpr double kResidentRadiusM = 0.8;

class EnergyAwarePolicy final : public Policy {
 public:
  EnergyAwarePolicy(const Model& model, std::uint64_t seed);
  std::string_view name() const override { return "energy-aware"; }
  void decide(const PolicyView& view, std::vector<Command>& commands) override;
  PolicyCounters counters() const override;

  /// What robot i knows of robot k (for tests and recordings).
  const RobotRecord& known(std::size_t i, std::size_t k) const { return books_[i].known(k); }

 private:
  /// A robot too close to an agent's robot, and the iteration it came too close.
  struct CloseSince {
    std::int32_t robot;
    std::int64_t since;
  };
  /// One robot's private memory: what its own agent remembers between iterations. Its per-robot
  /// lists hold only the few robots concerned, so an agent's size does not grow with N.
  struct Agent : EstimateTracker {
    explicit Agent(Rng noise_stream) : noise(noise_stream) {}
    std::vector<TreasureOption> options;  ///< this iteration's feasible options, by site id
    bool options_scored = false;          ///< options hold this iteration's (see score_options)
    std::vector<std::int32_t> treasures_near;  ///< scratch: treasure sites within energy reach
    /// Stations it plans with, ascending: empty = all (no record horizon), else those within
    /// energy reach this iteration (or the nearest one).
    std::vector<std::int32_t> stations;
    TreasureId claim;  ///< the treasure this agent holds in the auction
    double claim_utility = 0.0;
    double wait_pct = 0.0;    ///< energy the shortest expected station wait would cost
    RechargeInputs recharge;  ///< this iteration's planner inputs (any_feasible_task unset)
    bool bidding = false;     ///< takes part in this iteration's auction
    std::vector<std::uint8_t> allowed;    ///< scratch: treasures it may bid on this round
    std::vector<CloseSince> near;         ///< scratch: robots too close this iteration
    std::vector<CloseSince> close_since;  ///< robots too close at its last check
    std::int32_t reconnect_target = -1;
    std::int64_t reconnect_deadline = 0;  ///< gives up reconnecting at this iteration
    bool planned_charge = false;          ///< its charge task is a planned one (not forced)
    std::vector<std::int32_t> lost;  ///< robots given up on after a failed reconnection, sorted
    Rng noise;
  };

  void start_iteration(const PolicyView& view, std::size_t i);
  /// Scores the treasure sites within robot i's energy reach into its agent's options.
  void score_options(const PolicyView& view, std::size_t i);
  void maybe_recharge(const PolicyView& view, std::size_t i, std::vector<Command>& commands);
  bool auction_step(const PolicyView& view, std::size_t i);
  bool is_bidding(const PolicyView& view, std::size_t i) const;
  /// The closest robot that robot i believes alive but has not heard from lately, or -1.
  std::int32_t closest_unheard(const PolicyView& view, std::size_t i) const;
  void give_way_en_route(const PolicyView& view, std::size_t i, std::vector<Command>& commands);
  void abandon_if_stranded(const PolicyView& view, std::size_t i, std::vector<Command>& commands);
  void yield_station(const PolicyView& view, std::size_t i, std::vector<Command>& commands);
  void detect_deadlock(const PolicyView& view, std::size_t i, std::vector<Command>& commands);
  void maintain_connectivity(const PolicyView& view, std::size_t i, std::vector<Command>& commands);
  RobotRecord own_record(const PolicyView& view, std::size_t i) const;
  StationChoice best_station(const PolicyView& view, std::size_t i) const;
  /// The station robot i parks beside: fewest robots around it, among those it can reach.
  StationId home_station(const PolicyView& view, std::size_t i) const;
  /// Where robot i parks beside station s: off the way of the robots bound for it.
  Vec2 park_spot(const PolicyView& view, std::size_t i, StationId s) const;
  /// Algorithm 1's inputs for robot i from what it knows (any_feasible_task left true).
  RechargeInputs recharge_inputs(const PolicyView& view, std::size_t i) const;
  bool fresh(std::size_t i, std::size_t k, std::int64_t now) const;
  /// Index into a.options of treasure j's option, -1 if j is out of reach or infeasible.
  static std::int64_t option_slot(const Agent& a, TreasureId j);
  static bool feasible(const Agent& a, TreasureId j);
  /// The stations agent a plans with: how many, the m-th one, and where station s is (-1: not
  /// among them). Per-station scratch (station_wait_, station_busy_) is indexed so.
  static std::size_t station_count(const PolicyView& view, const Agent& a);
  static std::size_t station_at(const Agent& a, std::size_t m);
  static std::int64_t station_slot(const Agent& a, StationId s);
  /// Expected wait (iterations) at each of robot i's stations (station_at order) by its
  /// records; valid until the next call.
  const std::vector<double>& expected_waits(const PolicyView& view, std::size_t i) const;
  void track_deadlock_resolution(const PolicyView& view);

  struct PendingDeadlock {
    std::int32_t a, b;
    std::int64_t check_from, check_until;
  };

  MessageNetwork<SentRecord> network_;
  std::vector<RecordBook> books_;  ///< what each robot knows of the others
  std::vector<Agent> agents_;
  std::vector<PendingDeadlock> pending_;
  std::vector<std::pair<std::int32_t, std::int32_t>> detections_;
  std::int64_t auction_rounds_ = 0;
  std::int64_t claim_changes_ = 0;
  std::int64_t deadlocks_detected_ = 0;
  std::int64_t deadlocks_resolved_ = 0;
  std::int64_t self_assignments_ = 0;
  std::int64_t reconnections_started_ = 0;
  std::int64_t planned_recharges_ = 0;
  std::int64_t forced_recharges_ = 0;
  std::int64_t yields_ = 0;
  std::int64_t turned_back_ = 0;
  // Per-station scratch of expected_waits() and recharge_inputs() (no allocation per call).
  mutable std::vector<double> station_wait_;
  mutable std::vector<std::uint8_t> station_busy_;
};

}  // namespace endure
