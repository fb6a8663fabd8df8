// What a robot knows of the others in the record-based policies (energy-aware, and agents
// written against agent.hpp): each robot broadcasts a record of itself, and every robot keeps
// the freshest record it has heard of every robot, learnt only through messages
// (comms/message_network.hpp). A robot forwards a record once each time it hears a fresher one,
// so information floods a connected component (max-consensus on freshness) and a cut-off robot
// keeps only what it last heard. Records also carry the auction's claim and bid, and a book
// notes claim news, so an auction can skip a re-bid whose inputs have not changed.
//
// A book holds only the records it has heard, sorted by robot id, so memory and a round's work
// follow what robots hear, not N^2.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "endure/core/ids.hpp"
#include "endure/core/vec2.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

/// What a robot broadcasts about itself; relayed unchanged by others. Fields are ordered by
/// size, so a record takes 88 bytes with no padding between them (agents stream their held
/// records several times per iteration; at 10000 robots those lists no longer fit the caches).
struct RobotRecord {
  std::int64_t stamp = -1;   ///< iteration the robot wrote it; -1: never heard of
  std::int64_t version = 0;  ///< publications by its robot so far: orders records of one stamp
  /// A booked charge at `station` (the booking policy): iterations [booked_start, booked_end);
  /// booked_start -1: none.
  std::int64_t booked_start = -1;
  std::int64_t booked_end = -1;
  Vec2 position_m;
  double energy_pct = 0.0;
  double bid_utility = 0.0;  ///< its utility for `claim` (paper eq. 2), for conflict resolution
  double charge_to_pct = 0.0;
  TreasureId claim;       ///< treasure site it is going to (not yet carrying), if any
  StationId station;      ///< station it heads to, queues at or charges at, if any
  std::int32_t hops = 0;  ///< edges it crossed to reach its holder (0: the holder wrote it)
  RobotState state = RobotState::kIdle;
};

/// One record a robot holds: about robot `about`.
struct HeardRecord {
  std::int32_t about;
  bool fresh;  ///< its holder must still forward it
  RobotRecord record;
};

/// A record on the wire: about whom, and the record as sent.
struct SentRecord {
  std::int32_t about;
  RobotRecord record;

  /// Bytes one record takes on the wire (fixed-size encoding), for the message_bytes metric.
  static constexpr std::int64_t kWireBytes = 48;
};

inline std::int32_t& message_hops(SentRecord& sent) {
  return sent.record.hops;
}

/// The records one robot holds, its own included.
class RecordBook {
 public:
  explicit RecordBook(std::size_t self) : self_(static_cast<std::int32_t>(self)) {}

  /// The robot writes its own record (its version is set here, so a re-bid between two rounds
  /// of one iteration supersedes the earlier record); it is sent in the next round.
  void publish(const RobotRecord& record);
  /// Forgets the records of others stamped before `stamp` (its own is kept).
  void forget_before(std::int64_t stamp);

  /// Appends every record it must still forward (each once) to `out`.
  void collect_fresh(std::vector<SentRecord>& out);
  /// Learns every record of one message (ascending robot id) that is fresher than its own.
  void learn(std::span<const SentRecord> message);

  /// Starts watching for claim news: from now on the book has news when it learns a record that
  /// differs from the one it held in claim, bid utility or state, or that is stamped at or after
  /// `fresh_from_stamp` where the held one was not (a robot it now hears). It starts with news.
  void watch_claims(std::int64_t fresh_from_stamp);
  /// Whether it has had claim news since the last call (or watch_claims); clears it.
  bool take_claim_news();

  /// What it knows about robot k (its own record when k is its robot); a record with stamp -1
  /// if it has not heard of k (or forgot it). O(log of what it holds).
  const RobotRecord& known(std::size_t k) const;
  /// Every record it holds, its own included, in ascending robot id.
  std::span<const HeardRecord> records() const { return held_; }

 private:
  /// The entry about `about`, inserted (never heard of) if missing.
  HeardRecord& entry(std::size_t about);
  /// The entry takes `record` (fresher than the held one), noting claim news.
  void take(HeardRecord& mine, const RobotRecord& record);
  /// The entry must be forwarded.
  void mark_fresh(HeardRecord& mine) {
    fresh_count_ += mine.fresh ? 0 : 1;
    mine.fresh = true;
  }

  std::int32_t self_;
  std::vector<HeardRecord> held_;  ///< by robot id
  std::size_t fresh_count_ = 0;    ///< entries it must still forward
  /// At most the least stamp of the others' records held, so forget_before() can skip its scan.
  std::int64_t oldest_stamp_bound_ = std::numeric_limits<std::int64_t>::max();
  bool claim_news_ = true;
  std::int64_t fresh_from_stamp_ = 0;
};

/// Calls f(k, record) for each record `book` holds of a robot k other than `self`, ascending k.
template <class F>
void for_each_other(const RecordBook& book, std::size_t self, F&& f) {
  for (const HeardRecord& e : book.records())
    if (static_cast<std::size_t>(e.about) != self) f(static_cast<std::size_t>(e.about), e.record);
}

}  // namespace endure
