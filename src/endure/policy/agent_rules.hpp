// Rules every record-based agent (energy-aware, booking) applies the same way: when a record is
// fresh enough to trust, deadlock detection and escape (paper Sec. 2.3) and connectivity
// maintenance (paper Sec. 2.4). Each reads only the agent's AgentView and record book.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "endure/core/rng.hpp"
#include "endure/policy/agent.hpp"
#include "endure/policy/robot_records.hpp"

namespace endure {

/// Records older than this many iterations are not trusted for claims or station plans: the
/// robot that wrote them may have moved on, died or been cut off.
inline constexpr std::int64_t kStaleRecordIterations = 30;
/// With a record horizon (comms.record_horizon_hops > 0), records older than this are forgotten,
/// so an agent holds what it heard in the last 10 s near it, not everyone it ever met. Longer
/// than kStaleRecordIterations: connectivity maintenance drives back to robots no longer heard.
inline constexpr std::int64_t kForgetIterations = 10 * kStaleRecordIterations;

/// A record recent enough to trust.
inline bool is_fresh(const RobotRecord& rec, std::int64_t now) {
  return rec.stamp >= 0 && now - rec.stamp <= kStaleRecordIterations;
}

/// A record whose writer was alive and had energy when it wrote it.
inline bool is_believed_alive(const RobotRecord& rec) {
  return rec.stamp >= 0 && rec.state != RobotState::kDead && rec.energy_pct > 0.0;
}

/// A claim an agent heard: robot `robot` bids `bid` for treasure site `site`.
struct HeardClaim {
  std::int32_t site;
  std::int32_t robot;
  double bid;
};

/// The claims of others an agent trusts (fresh records of robots not dead) into `out`, sorted by
/// site; returns whether it holds any fresh record of another robot at all.
bool gather_claims(const RecordBook& book, std::size_t self, std::int64_t now,
                   std::vector<HeardClaim>& out);

/// The claims on `site` among `claims` (sorted by site).
std::span<const HeardClaim> claims_on(std::span<const HeardClaim> claims, std::int32_t site);

/// The duty roster's ranking (energy-aware, booking): whether robot `self` is among the
/// `work_robots` fullest robots it hears fresh and believes alive, itself included (ties: lower
/// id), or hears no more than `work_robots` robots. In iteration 0 no record has been exchanged
/// yet, so with `rank_at_start` it ranks by the scenario's starting energies instead: else every
/// robot hears nobody and counts itself on duty.
bool among_fullest(const AgentView& view, const RecordBook& book, std::size_t self,
                   std::int64_t work_robots, bool rank_at_start);

/// Energy (pct) robot `self`, loaded, needs to carry its load to its bin, then drive to the
/// station nearest that bin and arrive with policy.arrival_reserve_pct.
double finish_delivery_pct(const AgentView& view, std::size_t self);

/// One agent's deadlock detection and escape (paper Sec. 2.3): a moving robot that stays within
/// deadlock_distance_m of a moving neighbour for deadlock_time_s is deadlocked with it; the one
/// without right of way (deadlock_rules.hpp) steps aside for escape_time_s.
class DeadlockWatch {
 public:
  explicit DeadlockWatch(Rng noise) : noise_(noise) {}

  /// Checks robot `self` (whose book is `book`) on this iteration's `command`, which becomes an
  /// escape if it yields. Returns the robot it is deadlocked with, or -1.
  std::int32_t check(const AgentView& view, const RecordBook& book, std::size_t self,
                     Command& command);

 private:
  /// A robot too close to this one, and the iteration it came too close.
  struct CloseSince {
    std::int32_t robot;
    std::int64_t since;
  };
  std::vector<CloseSince> near_;         ///< scratch: robots too close this iteration
  std::vector<CloseSince> close_since_;  ///< robots too close at its last check
  Rng noise_;
};

/// One agent's connectivity maintenance (paper Sec. 2.4): an idle agent cut off from robots it
/// believes alive drives to the last known position of the closest one until it hears it again,
/// and gives up on a robot it cannot find there.
class Reconnector {
 public:
  /// The closest robot it believes alive but has not heard from lately, or -1.
  std::int32_t closest_unheard(const AgentView& view, const RecordBook& book,
                               std::size_t self) const;
  /// For an idle robot without a claim (`has_claim` false) whose command is kKeep: starts,
  /// keeps or ends a reconnection drive.
  void maintain(const AgentView& view, const RecordBook& book, std::size_t self, bool has_claim,
                Command& command);
  std::int64_t reconnections_started() const { return reconnections_started_; }

 private:
  std::int32_t reconnect_target_ = -1;
  /// Iterations it may search for reconnect_target_, and those it has spent, summed over
  /// attempts: a search a charge interrupts resumes with what is left, not afresh.
  std::int64_t reconnect_budget_iterations_ = 0;
  std::int64_t reconnect_spent_iterations_ = 0;
  Vec2 reconnect_anchor_m_;  ///< where the search last made headway (moved deadlock_distance_m)
  std::int64_t reconnect_anchor_spent_ = 0;  ///< reconnect_spent_iterations_ then
  std::vector<std::int32_t> lost_;  ///< robots given up on after a failed reconnection, sorted
  std::int64_t reconnections_started_ = 0;
};

}  // namespace endure
