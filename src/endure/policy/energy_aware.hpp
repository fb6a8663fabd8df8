// The paper's energy-aware policy (Latif et al., SWARM 2022), all four parts: the recharging
// planner (Algorithm 1), the utility-based distributed auction with consensus (eq. 2,
// Algorithm 2), deadlock detection and escape (Sec. 2.3) and connectivity maintenance
// (Sec. 2.4). Each robot runs an EnergyAwareAgent that sees only its AgentView (agent.hpp) and
// the records that reached it (policy/robot_records.hpp); AgentHost runs them.
//
// The agent's parts, one file each: energy_aware.cpp (an iteration's phases and bookkeeping),
// energy_recharge.cpp (the recharge advisor: stations, queues, parking, Algorithm 1's inputs),
// energy_auction.cpp (scoring and bidding), energy_deadlock.cpp (the world's count of deadlocks
// resolved); detection, escape and reconnecting are agent_rules.cpp's, shared with other agents.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "endure/core/rng.hpp"
#include "endure/policy/agent.hpp"
#include "endure/policy/agent_host.hpp"
#include "endure/policy/agent_rules.hpp"
#include "endure/policy/energy_planning.hpp"
#include "endure/policy/robot_records.hpp"

namespace endure {

/// Iterations a robot leaving the pad takes to clear it for the next one (about 0.15 m at
/// cruise); the next robot's drive from its slot is counted on top.
inline constexpr double kPadClearIterations = 30.0;

/// A station some record is bound for, and the wait (iterations) its robots add up to there.
struct StationWait {
  std::int32_t station;
  double wait_iterations;
};

/// One robot's mind: its record book, its estimates, its claim in the auction and what it
/// remembers between iterations. Its per-robot lists hold only the few robots concerned, so an
/// agent's size does not grow with N.
class EnergyAwareAgent {
 public:
  using Item = SentRecord;

  /// `bound` is site_utility_bound(scenario), for its nearest-first search, `station_counter`
  /// station_counter(scenario), and `work_robots` how many robots the stations can keep working
  /// at once (duty_robots(); the team or more: no roster).
  EnergyAwareAgent(std::size_t self, const EnergyEstimates& seed_estimates, Rng noise,
                   const SiteUtilityBound& bound,
                   std::shared_ptr<const PointCounter> station_counter,
                   std::int64_t work_robots = std::numeric_limits<std::int64_t>::max());

  /// Estimates, the recharging planner and station yields, on last iteration's knowledge; then
  /// it broadcasts its record.
  Command begin(const AgentView& view);
  void collect(std::vector<SentRecord>& out) { book_.collect_fresh(out); }
  void receive(std::span<const SentRecord> message) { book_.learn(message); }
  /// Between exchange rounds: re-bids when it has heard claim news; true if its claim changed.
  bool rebid(const AgentView& view);
  /// Its standing claim becomes a command; then deadlocks and connectivity.
  Command finish(const AgentView& view, Command begun);
  void add_counters(PolicyCounters& total) const;

  const RecordBook& book() const { return book_; }
  /// The robot it found itself deadlocked with this iteration, or -1 (the world counts them).
  std::int32_t deadlock_with() const { return deadlock_with_; }

 private:
  RobotRecord own_record(const AgentView& view) const;
  void start_iteration(const AgentView& view);
  bool fresh(std::size_t k, std::int64_t now) const { return is_fresh(book_.known(k), now); }

  // The recharge advisor (energy_recharge.cpp).
  void maybe_recharge(const AgentView& view, Command& command);
  void give_way_en_route(const AgentView& view, Command& command);
  void abandon_if_stranded(const AgentView& view, Command& command);
  void yield_station(const AgentView& view, Command& command);
  StationChoice best_station(const AgentView& view) const;
  /// The station it parks beside: fewest robots around it, among those it can reach.
  StationId home_station(const AgentView& view) const;
  /// Where it parks beside station s: off the way of the robots bound for it.
  Vec2 park_spot(const AgentView& view, StationId s) const;
  /// Algorithm 1's inputs from what it knows (any_feasible_task left true), with station_ set.
  RechargeInputs recharge_inputs(const AgentView& view) const;
  /// Expected wait at each station it plans with that some record is bound for, by its records
  /// (the others: none); valid until the next call on this thread.
  const std::vector<StationWait>& expected_waits(const AgentView& view) const;
  /// The stations it plans with: all without a record horizon, else those within energy reach
  /// (or the nearest station if none is), ascending; valid until the next call.
  const std::vector<std::int32_t>& planned_stations(const AgentView& view) const;
  /// Whether station s is among the stations it plans with.
  bool plans_with(const AgentView& view, StationId s) const;
  /// How many of the stations it plans with report being in service.
  std::size_t planned_in_service(const AgentView& view) const;

  // The auction (energy_auction.cpp).
  /// Starts this iteration's scoring of the treasure sites within its energy reach (sites_).
  void score_options(const AgentView& view);
  bool is_bidding(const AgentView& view) const;
  /// Whether it may take new tasks: among the work_robots_ fullest robots it hears (ties: the
  /// lower id), or holding a claim, or the stations can keep the whole team working.
  bool on_duty(const AgentView& view) const;
  bool auction_step(const AgentView& view);
  /// Whether treasure j is within reach and feasible.
  bool feasible(TreasureId j) { return sites_.option(j) != nullptr; }

  std::size_t self_;
  std::int64_t work_robots_;
  bool on_duty_ = true;  ///< on_duty() at this iteration's start
  RecordBook book_;
  EstimateTracker tracker_;
  bool begun_charge_ = false;  ///< its command this iteration is a charge
  SiteUtilityBound bound_;
  NearestSites sites_;           ///< this iteration's options, scored nearest first on demand
  bool options_scored_ = false;  ///< sites_ started this iteration (see score_options)
  /// Counts the stations within a radius (shared by the team's agents, built with the policy).
  std::shared_ptr<const PointCounter> station_counter_;
  bool plan_all_stations_ = true;  ///< no record horizon: it plans with every station
  bool station_fallback_ = false;  ///< no station within reach: it plans with the nearest one
  std::int32_t fallback_station_ = -1;
  double reach_m_ = 0.0;                        ///< this iteration's energy reach (m)
  mutable std::vector<std::int32_t> stations_;  ///< scratch of planned_stations()
  TreasureId claim_;                            ///< the treasure it holds in the auction
  double claim_utility_ = 0.0;
  double wait_pct_ = 0.0;    ///< energy the shortest expected station wait would cost
  RechargeInputs recharge_;  ///< this iteration's planner inputs (any_feasible_task unset)
  /// best_station() of this iteration's start: its inputs (records, reach, stations' status)
  /// do not change until the exchange rounds, so begin() asks once.
  StationChoice station_;
  bool bidding_ = false;  ///< takes part in this iteration's auction
  /// Scratch of auction_step: the fresh claims of others it heard, by site.
  std::vector<HeardClaim> claims_;
  DeadlockWatch deadlocks_;  ///< deadlock detection and escape (agent_rules.hpp)
  Reconnector reconnector_;  ///< connectivity maintenance (agent_rules.hpp)
  std::int32_t deadlock_with_ = -1;
  bool planned_charge_ = false;  ///< its charge task is a planned one (not forced)
  std::int64_t claim_changes_ = 0;
  std::int64_t self_assignments_ = 0;
  std::int64_t planned_recharges_ = 0;
  std::int64_t forced_recharges_ = 0;
  std::int64_t yields_ = 0;
  std::int64_t turned_back_ = 0;
};

/// The world's count of deadlocks (metrics only, no decision reads it): a deadlock an agent
/// detected is resolved if, within deadlock_time_s after the escape, the pair is apart or one
/// of them no longer drives toward a goal.
class DeadlockMonitor {
 public:
  /// Takes this iteration's detections (pairs, any order, duplicates allowed) and checks the
  /// pending ones on the true world.
  void observe(const PolicyView& view, std::vector<std::pair<std::int32_t, std::int32_t>>& pairs);
  /// observe() of the pairs agents found this iteration: `deadlock_with(i)` is the robot alive
  /// agent i found itself deadlocked with, or -1.
  template <class DeadlockWith>
  void observe_agents(const PolicyView& view, DeadlockWith&& deadlock_with);
  /// Adds deadlocks_detected and deadlocks_resolved to `total`.
  void add_counters(PolicyCounters& total) const;
  std::int64_t detected() const { return detected_; }
  std::int64_t resolved() const { return resolved_; }

 private:
  struct Pending {
    std::int32_t a, b;
    std::int64_t check_from, check_until;
  };
  std::vector<Pending> pending_;
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs_;  ///< scratch of observe_agents()
  std::int64_t detected_ = 0;
  std::int64_t resolved_ = 0;
};

template <class DeadlockWith>
void DeadlockMonitor::observe_agents(const PolicyView& view, DeadlockWith&& deadlock_with) {
  pairs_.clear();
  for (std::size_t i = 0; i < view.world.robots.size(); ++i) {
    const std::int32_t k = deadlock_with(i);
    if (!view.world.robots.alive[i] || k < 0) continue;
    const auto me = static_cast<std::int32_t>(i);
    pairs_.emplace_back(std::min(me, k), std::max(me, k));
  }
  observe(view, pairs_);
}

/// The energy-aware policy: one EnergyAwareAgent per robot, and the world's deadlock count.
class EnergyAwarePolicy final : public AgentHost<EnergyAwareAgent> {
 public:
  EnergyAwarePolicy(const Model& model, std::uint64_t seed);

  /// What robot i knows of robot k (for tests and recordings).
  const RobotRecord& known(std::size_t i, std::size_t k) const { return agent(i).book().known(k); }

 private:
  void observe(const PolicyView& view, const std::vector<Command>& commands) override;
  void add_world_counters(PolicyCounters& total) const override;

  DeadlockMonitor deadlocks_;
};

}  // namespace endure
