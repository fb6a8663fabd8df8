#include "endure/policy/robot_records.hpp"

#include <algorithm>
#include <cstddef>

namespace endure {

namespace {

static_assert(sizeof(RobotRecord) == 88, "RobotRecord: fields ordered by size, no holes");

// What known() answers for a robot never heard of: stamp -1.
const RobotRecord kNeverHeard{};

bool entry_before(const HeardRecord& e, std::size_t about) {
  return static_cast<std::size_t>(e.about) < about;
}

}  // namespace

const RobotRecord& RecordBook::known(std::size_t k) const {
  const auto it = std::lower_bound(held_.begin(), held_.end(), k, entry_before);
  return it != held_.end() && static_cast<std::size_t>(it->about) == k ? it->record : kNeverHeard;
}

HeardRecord& RecordBook::entry(std::size_t about) {
  const auto it = std::lower_bound(held_.begin(), held_.end(), about, entry_before);
  if (it != held_.end() && static_cast<std::size_t>(it->about) == about) return *it;
  return *held_.insert(it, HeardRecord{static_cast<std::int32_t>(about), false, RobotRecord{}});
}

void RecordBook::publish(const RobotRecord& record) {
  HeardRecord& mine = entry(static_cast<std::size_t>(self_));
  const std::int64_t version = mine.record.version + 1;
  mine.record = record;
  mine.record.version = version;
  mine.record.hops = 0;
  mark_fresh(mine);
}

void RecordBook::forget_before(std::int64_t stamp) {
  if (oldest_stamp_bound_ >= stamp) return;  // nothing it holds is that old
  std::int64_t oldest = std::numeric_limits<std::int64_t>::max();
  std::erase_if(held_, [&](const HeardRecord& e) {
    if (e.about == self_) return false;
    if (e.record.stamp < stamp) {
      fresh_count_ -= e.fresh ? 1 : 0;
      return true;
    }
    oldest = std::min(oldest, e.record.stamp);
    return false;
  });
  oldest_stamp_bound_ = oldest;
}

void RecordBook::watch_claims(std::int64_t fresh_from_stamp) {
  fresh_from_stamp_ = fresh_from_stamp;
  claim_news_ = true;
}

bool RecordBook::take_claim_news() {
  const bool news = claim_news_;
  claim_news_ = false;
  return news;
}

void RecordBook::take(HeardRecord& mine, const RobotRecord& record) {
  const RobotRecord& old = mine.record;
  if (old.claim != record.claim || old.bid_utility != record.bid_utility ||
      old.state != record.state ||
      (old.stamp < fresh_from_stamp_ && record.stamp >= fresh_from_stamp_))
    claim_news_ = true;
  mine.record = record;
  mark_fresh(mine);
  // A robot's later versions never carry an earlier stamp, so only a new entry lowers the least.
  oldest_stamp_bound_ = std::min(oldest_stamp_bound_, record.stamp);
}

void RecordBook::collect_fresh(std::vector<SentRecord>& out) {
  if (fresh_count_ == 0) return;  // most books in a late round: nothing new to forward
  fresh_count_ = 0;
  for (HeardRecord& e : held_) {
    if (!e.fresh) continue;
    e.fresh = false;
    out.push_back({e.about, e.record});
  }
}

void RecordBook::learn(std::span<const SentRecord> message) {
  // The message ascends in robot id, as held_ does, so one forward sweep finds every entry.
  std::size_t at = 0;
  for (const SentRecord& s : message) {
    if (s.about == self_) continue;
    const auto about = static_cast<std::size_t>(s.about);
    // Books mostly hold the very robots a message tells of, so the entry is usually the next one.
    if (at < held_.size() && held_[at].about < s.about) ++at;
    if (at < held_.size() && held_[at].about < s.about)
      at =
          static_cast<std::size_t>(std::lower_bound(held_.begin() + static_cast<std::ptrdiff_t>(at),
                                                    held_.end(), about, entry_before) -
                                   held_.begin());
    if (at == held_.size() || held_[at].about != s.about)
      held_.insert(held_.begin() + static_cast<std::ptrdiff_t>(at),
                   HeardRecord{s.about, false, RobotRecord{}});
    HeardRecord& mine = held_[at];
    if (s.record.version > mine.record.version) take(mine, s.record);
  }
}

}  // namespace endure
