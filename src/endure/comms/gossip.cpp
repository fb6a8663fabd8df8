#include "endure/comms/gossip.hpp"

#include <algorithm>
#include <cstddef>

#include "endure/comms/comm_graph.hpp"

namespace endure {

namespace {

static_assert(sizeof(RobotRecord) == 72, "RobotRecord: fields ordered by size, no holes");

// What known() answers for a robot never heard of: stamp -1.
const RobotRecord kNeverHeard{};

bool entry_before(const Gossip::Entry& e, std::size_t about) {
  return static_cast<std::size_t>(e.about) < about;
}

}  // namespace

Gossip::Gossip(std::size_t robot_count, const CommsDef& comms, std::uint64_t seed)
    : n_(robot_count), comms_(comms), held_(robot_count), claim_news_(robot_count, 1) {
  drop_rng_.reserve(n_);
  for (std::size_t i = 0; i < n_; ++i) drop_rng_.emplace_back(seed, RngPurpose::kMessageDrop, i);
}

const RobotRecord& Gossip::known(std::size_t i, std::size_t k) const {
  const std::vector<Entry>& held = held_[i];
  const auto it = std::lower_bound(held.begin(), held.end(), k, entry_before);
  return it != held.end() && static_cast<std::size_t>(it->about) == k ? it->record : kNeverHeard;
}

Gossip::Entry& Gossip::entry(std::size_t i, std::size_t about) {
  std::vector<Entry>& held = held_[i];
  const auto it = std::lower_bound(held.begin(), held.end(), about, entry_before);
  if (it != held.end() && static_cast<std::size_t>(it->about) == about) return *it;
  return *held.insert(it, Entry{static_cast<std::int32_t>(about), false, RobotRecord{}});
}

void Gossip::publish(std::size_t i, const RobotRecord& record) {
  Entry& mine = entry(i, i);
  const std::int64_t version = mine.record.version + 1;
  mine.record = record;
  mine.record.version = version;
  mine.record.hops = 0;
  mine.fresh = true;
}

void Gossip::forget_before(std::int64_t stamp) {
  for (std::size_t i = 0; i < n_; ++i)
    std::erase_if(held_[i], [&](const Entry& e) {
      return static_cast<std::size_t>(e.about) != i && e.record.stamp < stamp;
    });
}

void Gossip::watch_claims(std::int64_t fresh_from_stamp) {
  fresh_from_stamp_ = fresh_from_stamp;
  std::fill(claim_news_.begin(), claim_news_.end(), 1);
}

bool Gossip::take_claim_news(std::size_t i) {
  const bool news = claim_news_[i] != 0;
  claim_news_[i] = 0;
  return news;
}

void Gossip::take(std::size_t i, Entry& mine, const RobotRecord& record) {
  const RobotRecord& old = mine.record;
  if (old.claim != record.claim || old.bid_utility != record.bid_utility ||
      old.state != record.state ||
      (old.stamp < fresh_from_stamp_ && record.stamp >= fresh_from_stamp_))
    claim_news_[i] = 1;
  mine.record = record;
  mine.fresh = true;
}

bool Gossip::learn(std::size_t i, std::size_t about, const RobotRecord& record) {
  if (about == i) return false;
  Entry& mine = entry(i, about);
  if (record.version <= mine.record.version) return false;
  take(i, mine, record);
  return true;
}

void Gossip::learn_run(std::size_t to, std::span<const Sent> run) {
  // The run ascends in robot id, as held_[to] does, so one forward sweep finds every entry.
  std::vector<Entry>& held = held_[to];
  std::size_t at = 0;
  for (const Sent& s : run) {
    const auto about = static_cast<std::size_t>(s.about);
    if (about == to) continue;
    at = static_cast<std::size_t>(std::lower_bound(held.begin() + static_cast<std::ptrdiff_t>(at),
                                                   held.end(), about, entry_before) -
                                  held.begin());
    if (at == held.size() || held[at].about != s.about)
      held.insert(held.begin() + static_cast<std::ptrdiff_t>(at),
                  Entry{s.about, false, RobotRecord{}});
    Entry& mine = held[at];
    if (s.record.version > mine.record.version) take(to, mine, s.record);
  }
}

std::int64_t Gossip::exchange_round(const CommGraph& graph) {
  ++rounds_;
  std::int64_t sent = 0;
  // Copy what every robot sends this round (each fresh record once, one hop further) before
  // anyone learns, so a record moves one hop per round whatever the robot order. A record that
  // has travelled the horizon stops here.
  const std::int64_t horizon = comms_.record_horizon_hops;
  sent_.clear();
  senders_.clear();
  for (std::size_t i = 0; i < n_; ++i) {
    const std::size_t first = sent_.size();
    for (Entry& e : held_[i]) {
      if (!e.fresh) continue;
      e.fresh = false;
      if (horizon > 0 && e.record.hops >= horizon) continue;
      sent_.push_back({e.about, e.record});
      ++sent_.back().record.hops;
    }
    if (sent_.size() > first) senders_.push_back({static_cast<std::int32_t>(i), first});
  }
  senders_.push_back({-1, sent_.size()});
  // One message per (sender, neighbour) carrying every fresh record of the sender. Without a
  // delay it is learnt at once: the copies above make that the same as learning after all
  // sends, and the records are learnt in the same order.
  for (std::size_t run = 0; run + 1 < senders_.size(); ++run) {
    const auto from = static_cast<std::size_t>(senders_[run].from);
    const std::span<const Sent> records(sent_.data() + senders_[run].begin,
                                        senders_[run + 1].begin - senders_[run].begin);
    for (std::int32_t to : graph.neighbors_of(from)) {
      ++sent;
      bytes_sent_ += 8 + static_cast<std::int64_t>(records.size()) * RobotRecord::kWireBytes;
      if (comms_.drop_probability > 0.0 && drop_rng_[from].bernoulli(comms_.drop_probability)) {
        ++messages_dropped_;
        continue;
      }
      if (comms_.delay_rounds == 0) {
        learn_run(static_cast<std::size_t>(to), records);
        continue;
      }
      for (const Sent& s : records)
        in_flight_.push_back({rounds_ + comms_.delay_rounds, to, s.about, s.record});
    }
  }
  // Deliver the delayed messages due this round; later ones wait in flight.
  std::size_t keep = 0;
  for (std::size_t m = 0; m < in_flight_.size(); ++m) {
    InFlight& f = in_flight_[m];
    if (f.deliver_round <= rounds_)
      learn(static_cast<std::size_t>(f.to), static_cast<std::size_t>(f.about), f.record);
    else
      in_flight_[keep++] = f;
  }
  in_flight_.resize(keep);
  messages_sent_ += sent;
  return sent;
}

}  // namespace endure
