// The CBAA reference policy: the Consensus-Based Auction Algorithm of Choi,
// Brunet and How (IEEE T-RO 2009), single assignment, on the energy-aware policy's utilities
// (paper eq. 2) and feasibility, with energy awareness only as a fixed threshold: below
// policy.cbaa_low_battery_pct an idle robot charges at the nearest station up to
// policy.cbaa_charge_target_pct. Each robot runs its own agent: its winning-bid list y, its
// winner list z, and what reached it from its neighbours over the communication graph.
//
// The lists are sparse: an agent holds an entry only for the sites it has heard a bid or a
// release of, sorted by site, and sends only those. In an iteration's later rounds it sends only
// the entries that changed since it last sent, where that reaches the same lists as sending them
// all (cbaa.cpp says when). With comms.record_horizon_hops = H > 0 an
// entry is relayed only within H hops of the bidder that wrote it and forgotten after
// kCbaaForgetIterations without a refresh (docs/architecture.md, "Allocation at scale").
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "endure/comms/message_network.hpp"
#include "endure/core/ids.hpp"
#include "endure/policy/agent.hpp"
#include "endure/policy/agent_host.hpp"
#include "endure/policy/energy_planning.hpp"
#include "endure/policy/policy.hpp"

namespace endure {

/// A winning bid older than this many iterations is not trusted: its winner stopped confirming
/// it (dead, or cut off), so others may bid on the treasure again.
inline constexpr std::int64_t kCbaaStaleIterations = 30;

/// A winner confirms its bid every this many iterations (robot i when (iteration + i) is a
/// multiple), not every iteration: a confirmation is what most rounds carry, and a bid stays held
/// for kCbaaStaleIterations after it.
inline constexpr std::int64_t kCbaaConfirmEveryIterations = 10;

/// With a record horizon (comms.record_horizon_hops > 0), an entry stamped more than this many
/// iterations ago is forgotten, so an agent holds the bids of the last 2 s near it, not of every
/// site it ever heard of. A forgotten entry had stopped counting as a bid 30 iterations before
/// (kCbaaStaleIterations); only its epoch is lost, and a neighbour that still holds a newer
/// epoch overrides a bid made on the older one (docs/architecture.md says why that is safe).
inline constexpr std::int64_t kCbaaForgetIterations = 2 * kCbaaStaleIterations;

/// A robot with no feasible task tops up only when at least this far (pct) below the charge
/// target, so a full robot with nothing to do does not shuttle on and off a pad.
inline constexpr double kCbaaTopUpMarginPct = 5.0;

/// One agent's belief about one treasure: CBAA's y_j (bid) and z_j (winner), plus the
/// auction's epoch (bumped by the winner when it picks the treasure up or gives it up, so a
/// persistent site is auctioned again) and when the winner last confirmed its bid.
struct CbaaEntry {
  std::int64_t epoch = 0;
  double bid = 0.0;          ///< y_j: the winning bid (utility U_ij of the winner)
  std::int64_t stamp = -1;   ///< iteration the winner last confirmed the bid
  std::int32_t winner = -1;  ///< z_j: the winning robot, -1 for none
  std::int32_t hops = 0;     ///< edges it crossed since its writer wrote it (0: the holder did)
};

/// An entry of an agent's sparse list: its belief about treasure site `treasure`.
struct CbaaHeldEntry {
  std::int32_t treasure = -1;
  std::uint8_t unsent = 0;  ///< changed since its holder last sent its list (not on the wire)
  CbaaEntry entry;

  /// Bytes one entry takes on the wire (site 4, epoch 8, bid 8, stamp 8, winner 4, hops 4).
  static constexpr std::int64_t kWireBytes = 36;
};

/// What an agent sends in an exchange round.
enum class CbaaSends {
  kWholeList,  ///< its whole list whenever it changed: the plain protocol
  kChanges,    ///< only what changed since it last sent, wherever that ends in the same lists
};

/// What the agents of one policy share that no agent knows alone: where sending only the
/// changes ends in the same lists as sending whole ones (the simulator's shortcut, not a
/// message; cbaa.cpp says why each case needs it).
struct CbaaSendPlan {
  /// For `robots` agents bidding on `sites` sites.
  CbaaSendPlan(std::size_t robots, std::size_t sites, bool changes)
      : changes_only(changes), send_site_until(sites, -1), busy(robots, 1) {}

  bool changes_only = false;  ///< CbaaSends::kChanges on a lossless, undelayed network
  /// Per site: through this iteration every agent sends its entry for the site whenever it
  /// sends (a robot bid on it again at another value, or some agent's entry went stale or was
  /// forgotten).
  std::vector<std::int64_t> send_site_until;
  /// Per robot: its agent has something to send or to re-bid on (CbaaAgent::mark_busy).
  std::vector<std::uint8_t> busy;
};

/// One robot's CBAA agent: its lists y and z (sparse, by site), its claim, and what it scores.
class CbaaAgent {
 public:
  using Item = CbaaHeldEntry;

  /// `bound` is site_utility_bound(scenario), for its nearest-first search.
  /// `plan` is shared by every agent of the policy and outlives them.
  CbaaAgent(std::size_t self, const SiteUtilityBound& bound, CbaaSendPlan* plan)
      : plan_(plan), self_(self), bound_(bound) {}

  /// The fixed-threshold charge check, then the bundle phase on what it heard before.
  Command begin(const AgentView& view);
  /// Its list (or only what changed in it, CbaaSends), when it changed since it last sent it.
  void collect(std::vector<CbaaHeldEntry>& out);
  /// Max-consensus with one neighbour's list.
  void receive(std::span<const CbaaHeldEntry> entries);
  /// The bundle phase again after a round; true if its claim changed. Skipped when no entry
  /// changed in a way that could change its outcome: it would do what it did last time.
  bool rebid(const AgentView& view) {
    if (!rescore_) return false;
    rescore_ = false;
    const bool moved = bundle_phase(view.iteration);
    mark_busy();
    return moved;
  }
  /// Acts on a claim only once its neighbours have been sent it.
  Command finish(const AgentView& view, Command begun);
  void add_counters(PolicyCounters& total) const;

  /// Its belief about treasure j (a default entry if it holds none).
  const CbaaEntry& belief(std::size_t j) const;
  /// Every entry it holds, by ascending site.
  std::span<const CbaaHeldEntry> entries() const { return list_; }
  /// The treasure it holds in the auction, or invalid.
  TreasureId claim() const { return claim_; }

 private:
  /// One of its own bids: on `site` in auction `epoch`, confirmed last at `last_stamp`.
  struct OwnBid {
    std::int32_t site;
    std::int64_t epoch;
    double bid;
    std::int64_t last_stamp;
  };

  bool bundle_phase(std::int64_t now);
  void give_up_claim(std::int64_t now);
  void note_own_bid(std::int32_t site, std::int64_t epoch, double bid, std::int64_t now);
  void plan_first_send(const AgentView& view);
  void send_site(std::int32_t site, std::int64_t until);
  /// Tells the host whether the next round's collect or rebid could do anything.
  void mark_busy() { plan_->busy[self_] = changed_ || rescore_ ? 1 : 0; }

  // What every exchange round reads first, together (one cache line per agent and visit).
  bool changed_ = true;          ///< list changed since it last sent it
  bool rescore_ = false;         ///< an entry changed since the last bundle phase (moves_bids)
  bool bidding_ = false;         ///< idle (or heading to its claim) and not charging
  bool whole_list_next_ = true;  ///< its next send is its whole list (a new neighbour)
  bool keep_shortest_ = false;   ///< a record horizon: keep the shortest hop count
  TreasureId claim_;             ///< the treasure it believes it won
  TreasureId sent_claim_;        ///< its claim when it last sent its list
  std::int64_t now_ = 0;         ///< the current iteration (set by begin)
  CbaaSendPlan* plan_;
  std::vector<CbaaHeldEntry> list_;  ///< y and z: the entries heard, by ascending site
  std::size_t self_;
  SiteUtilityBound bound_;
  std::vector<OwnBid> own_bids_;  ///< its bids that others may still hold (kCbaaStaleIterations)
  /// Its neighbours in the last iteration it ran (kept inline: one cache miss fewer per agent
  /// and iteration), ascending; neighbour_count_ -1 if there were more than it keeps.
  std::array<std::int32_t, 16> neighbours_{};
  std::int32_t neighbour_count_ = -1;
  std::int64_t last_begin_ = -2;  ///< that iteration
  NearestSites sites_;  ///< this iteration's bids c_ij and feasibility, scored nearest first
  std::int64_t claim_changes_ = 0;
  std::int64_t self_assignments_ = 0;
  std::int64_t recharges_ = 0;
};

/// The hop count the message network advances on an entry it carries.
inline std::int32_t& message_hops(CbaaHeldEntry& sent) {
  return sent.entry.hops;
}

/// The CBAA policy: one CbaaAgent per robot over the message network.
class CbaaPolicy final : public AgentHost<CbaaAgent> {
 public:
  CbaaPolicy(const Model& model, std::uint64_t seed, CbaaSends sends = CbaaSends::kChanges);

  /// Robot i's belief about treasure j (a default entry if it holds none), for tests.
  const CbaaEntry& belief(std::size_t i, std::size_t j) const { return agent(i).belief(j); }
  /// Every entry robot i holds, by ascending site.
  std::span<const CbaaHeldEntry> entries_of(std::size_t i) const { return agent(i).entries(); }
  /// The treasure robot i's agent holds in the auction, or invalid.
  TreasureId claim(std::size_t i) const { return agent(i).claim(); }
  /// When its agents send only their changes, for tests.
  const CbaaSendPlan& send_plan() const { return *plan_; }

 protected:
  std::span<const std::uint8_t> busy_agents() const override { return plan_->busy; }

 private:
  CbaaPolicy(const Model& model, std::uint64_t seed, std::unique_ptr<CbaaSendPlan> plan);

  std::unique_ptr<CbaaSendPlan> plan_;
};

}  // namespace endure
