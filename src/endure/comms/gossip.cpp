#include "endure/comms/gossip.hpp"

#include <algorithm>

#include "endure/comms/comm_graph.hpp"

namespace endure {

Gossip::Gossip(std::size_t robot_count, const CommsDef& comms, std::uint64_t seed)
    : n_(robot_count),
      comms_(comms),
      table_(robot_count * robot_count),
      fresh_(robot_count * robot_count, 0) {
  drop_rng_.reserve(n_);
  for (std::size_t i = 0; i < n_; ++i) drop_rng_.emplace_back(seed, RngPurpose::kMessageDrop, i);
}

void Gossip::publish(std::size_t i, const RobotRecord& record) {
  const std::int64_t version = table_[i * n_ + i].version + 1;
  table_[i * n_ + i] = record;
  table_[i * n_ + i].version = version;
  fresh_[i * n_ + i] = 1;
}

bool Gossip::learn(std::size_t i, std::size_t about, const RobotRecord& record) {
  RobotRecord& mine = table_[i * n_ + about];
  if (about == i || record.version <= mine.version) return false;
  mine = record;
  fresh_[i * n_ + about] = 1;
  return true;
}

std::int64_t Gossip::exchange_round(const CommGraph& graph) {
  ++rounds_;
  std::int64_t sent = 0;
  // Collect what every robot sends this round before anyone learns, so a record moves one hop
  // per round whatever the robot order.
  std::vector<Outgoing>& outgoing = outgoing_;
  outgoing.clear();
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t k = 0; k < n_; ++k) {
      if (!fresh_[i * n_ + k]) continue;
      fresh_[i * n_ + k] = 0;
      outgoing.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(k)});
    }
  }
  // One message per (sender, neighbour) carrying every fresh record of the sender.
  std::size_t begin = 0;
  while (begin < outgoing.size()) {
    std::size_t end = begin;
    const std::int32_t from = outgoing[begin].from;
    while (end < outgoing.size() && outgoing[end].from == from) ++end;
    const auto records = static_cast<std::int64_t>(end - begin);
    for (std::int32_t to : graph.neighbors_of(static_cast<std::size_t>(from))) {
      ++sent;
      bytes_sent_ += 8 + records * RobotRecord::kWireBytes;
      if (comms_.drop_probability > 0.0 &&
          drop_rng_[static_cast<std::size_t>(from)].bernoulli(comms_.drop_probability)) {
        ++messages_dropped_;
        continue;
      }
      for (std::size_t m = begin; m < end; ++m) {
        const auto about = static_cast<std::size_t>(outgoing[m].about);
        in_flight_.push_back({rounds_ + comms_.delay_rounds, to, outgoing[m].about,
                              table_[static_cast<std::size_t>(from) * n_ + about]});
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
