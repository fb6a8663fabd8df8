// Gossip: what each robot knows of the others, learnt only through messages that travel along
// the communication graph's edges, one hop per exchange round (paper Sec. 2.2: each robot
// broadcasts to its neighbours; paper-spec.md "Distributed auction"). Each robot keeps the
// freshest record it has heard of every robot and forwards a record once each time it hears a
// fresher one, so information floods a connected component (max-consensus on freshness) and a
// cut-off robot keeps only what it last heard. Messages can be lost (drop_probability) or
// delayed (delay_rounds); messages, bytes and rounds are counted.
//
// With comms.record_horizon_hops = H > 0 a record is relayed only while it has travelled fewer
// than H hops, so it reaches the robots within H hops of its writer and no farther, and records
// older than a cut-off can be forgotten (forget_before). Each robot stores only the records it
// has heard, sorted by robot id, so memory and a round's work follow what robots hear, not N^2.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "endure/core/ids.hpp"
#include "endure/core/rng.hpp"
#include "endure/core/vec2.hpp"
#include "endure/scenario/scenario_def.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

struct CommGraph;

/// What a robot broadcasts about itself; relayed unchanged by others. Fields are ordered by
/// size, so a record takes 72 bytes with no padding between them (agents stream their held
/// records several times per iteration; at 10000 robots those lists no longer fit the caches).
struct RobotRecord {
  std::int64_t stamp = -1;   ///< iteration the robot wrote it; -1: never heard of
  std::int64_t version = 0;  ///< publications by its robot so far: orders records of one stamp
  Vec2 position_m;
  double energy_pct = 0.0;
  double bid_utility = 0.0;  ///< its utility for `claim` (paper eq. 2), for conflict resolution
  double charge_to_pct = 0.0;
  TreasureId claim;       ///< treasure site it is going to (not yet carrying), if any
  StationId station;      ///< station it heads to, queues at or charges at, if any
  std::int32_t hops = 0;  ///< edges it crossed to reach its holder (0: the holder wrote it)
  RobotState state = RobotState::kIdle;

  /// Bytes this record takes on the wire (fixed-size encoding), for the message_bytes metric.
  static constexpr std::int64_t kWireBytes = 48;
};

class Gossip {
 public:
  Gossip(std::size_t robot_count, const CommsDef& comms, std::uint64_t seed);

  /// Robot i writes its own record (stamped now; its version is set here, so a re-bid between
  /// two rounds of one iteration supersedes the earlier record); it is sent in the next round.
  void publish(std::size_t i, const RobotRecord& record);

  /// Every robot forgets the records of others stamped before `stamp` (its own is kept).
  void forget_before(std::int64_t stamp);

  /// One exchange round over `graph`: every alive robot sends the records it has freshly learnt
  /// to each neighbour (one message per neighbour, if it has anything new), subject to loss and
  /// delay. Returns the number of messages sent.
  std::int64_t exchange_round(const CommGraph& graph);

  /// Starts watching for claim news: from now on robot i has news when it learns a record that
  /// differs from the one it held in claim, bid utility or state, or that is stamped at or after
  /// `fresh_from_stamp` where the held one was not (a robot it now hears). Every robot starts
  /// with news. Lets an auction skip a re-bid whose inputs have not changed.
  void watch_claims(std::int64_t fresh_from_stamp);
  /// Whether robot i has had claim news since the last call for i (or watch_claims); clears it.
  bool take_claim_news(std::size_t i);

  /// One record robot i holds: about robot `about`.
  struct Entry {
    std::int32_t about;
    bool fresh;  ///< robot i must still forward it
    RobotRecord record;
  };

  /// What robot i currently knows about robot k (its own record when k == i); a record with
  /// stamp -1 if it has not heard of k (or forgot it). O(log of what i holds).
  const RobotRecord& known(std::size_t i, std::size_t k) const;
  /// Every record robot i holds, its own included, in ascending robot id.
  const std::vector<Entry>& records_of(std::size_t i) const { return held_[i]; }
  std::size_t robot_count() const { return n_; }

  std::int64_t messages_sent() const { return messages_sent_; }
  std::int64_t messages_dropped() const { return messages_dropped_; }
  std::int64_t bytes_sent() const { return bytes_sent_; }
  std::int64_t rounds() const { return rounds_; }

 private:
  /// A record as sent this round (one hop further than its sender holds it).
  struct Sent {
    std::int32_t about;
    RobotRecord record;
  };
  /// Robot `from` sends sent_[begin, next sender's begin).
  struct Sender {
    std::int32_t from;
    std::size_t begin;
  };
  struct InFlight {
    std::int64_t deliver_round;
    std::int32_t to;
    std::int32_t about;
    RobotRecord record;
  };
  /// Robot i's entry about `about`, inserted (never heard of) if missing.
  Entry& entry(std::size_t i, std::size_t about);
  bool learn(std::size_t i, std::size_t about, const RobotRecord& record);
  /// Robot i's entry takes `record` (fresher than the held one), noting claim news.
  void take(std::size_t i, Entry& mine, const RobotRecord& record);
  /// Robot `to` learns every record of one message (ascending robot id).
  void learn_run(std::size_t to, std::span<const Sent> run);

  std::size_t n_;
  CommsDef comms_;
  std::vector<std::vector<Entry>> held_;  ///< per robot, the records it holds, by robot id
  std::vector<Sent> sent_;                ///< scratch: the records sent this round, by sender
  std::vector<Sender> senders_;           ///< scratch: where each sender's records begin
  std::vector<InFlight> in_flight_;
  std::vector<Rng> drop_rng_;             ///< one loss stream per sending robot
  std::vector<std::uint8_t> claim_news_;  ///< per robot, see watch_claims()
  std::int64_t fresh_from_stamp_ = 0;
  std::int64_t messages_sent_ = 0;
  std::int64_t messages_dropped_ = 0;
  std::int64_t bytes_sent_ = 0;
  std::int64_t rounds_ = 0;
};

}  // namespace endure
