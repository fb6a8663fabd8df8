#include "endure/comms/gossip.hpp"

#include <algorithm>

#include "endure/comms/comm_graph.hpp"

namespace endure {

namespace {

// What known() answers for a robot never heard of: stamp -1.
const RobotRecord kNeverHeard{};

bool entry_before(const Gossip::Entry& e, std::size_t about) {
  return static_cast<std::size_t>(e.about) < about;
}

}  // namespace

Gossip::Gossip(std::size_t robot_count, const CommsDef& comms, std::uint64_t seed)
    : n_(robot_count), comms_(comms), held_(robot_count) {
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

bool Gossip::learn(std::size_t i, std::size_t about, const RobotRecord& record) {
  if (about == i) return false;
  Entry& mine = entry(i, about);
  if (record.version <= mine.record.version) return false;
  mine.record = record;
  mine.fresh = true;
  return true;
}

std::int64_t Gossip::exchange_round(const CommGraph& graph) {
  ++rounds_;
  std::int64_t sent = 0;
  // Collect what every robot sends this round before anyone learns, so a record moves one hop
  // per round whatever the robot order. A record that has travelled the horizon stops here.
  const std::int64_t horizon = comms_.record_horizon_hops;
  std::vector<Outgoing>& outgoing = outgoing_;
  outgoing.clear();
  for (std::size_t i = 0; i < n_; ++i) {
    std::vector<Entry>& held = held_[i];
    for (std::size_t slot = 0; slot < held.size(); ++slot) {
      if (!held[slot].fresh) continue;
      held[slot].fresh = false;
      if (horizon > 0 && held[slot].record.hops >= horizon) continue;
      outgoing.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(slot)});
    }
  }
  // One message per (sender, neighbour) carrying every fresh record of the sender.
  std::size_t begin = 0;
  while (begin < outgoing.size()) {
    std::size_t end = begin;
    const std::int32_t from = outgoing[begin].from;
    while (end < outgoing.size() && outgoing[end].from == from) ++end;
    const auto records = static_cast<std::int64_t>(end - begin);
    const std::vector<Entry>& held = held_[static_cast<std::size_t>(from)];
    for (std::int32_t to : graph.neighbors_of(static_cast<std::size_t>(from))) {
      ++sent;
      bytes_sent_ += 8 + records * RobotRecord::kWireBytes;
      if (comms_.drop_probability > 0.0 &&
          drop_rng_[static_cast<std::size_t>(from)].bernoulli(comms_.drop_probability)) {
        ++messages_dropped_;
        continue;
      }
      for (std::size_t m = begin; m < end; ++m) {
        const Entry& e = held[static_cast<std::size_t>(outgoing[m].slot)];
        in_flight_.push_back({rounds_ + comms_.delay_rounds, to, e.about, e.record});
        ++in_flight_.back().record.hops;
      }
    }
    begin = end;
  }
  // Deliver everything due this round; delayed messages wait in flight.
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
