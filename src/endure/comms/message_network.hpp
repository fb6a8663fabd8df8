// The message network between robots (paper Sec. 2.2: each robot broadcasts to its neighbours;
// paper-spec.md "Distributed auction"): messages travel only along the communication graph's
// edges, one hop per exchange round. It is generic over what a message carries: a message is a
// list of items (a policy's records, bids, ...), and the network knows nothing of their meaning.
//
// Per round every robot hands the network what it sends; the network holds back the items that
// have travelled comms.record_horizon_hops edges (0: no horizon) and counts one more hop on the
// others, sends one message per neighbour when anything is left, loses each with
// comms.drop_probability (one random stream per sender, drawn in neighbour order), holds each
// for comms.delay_rounds more rounds, and counts messages, bytes, drops and rounds.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "endure/comms/comm_graph.hpp"
#include "endure/core/rng.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// Bytes a message takes on the wire besides its items (sender and item count).
inline constexpr std::int64_t kMessageHeaderBytes = 8;

/// What a message can carry: items with a wire size and a hop count the network advances
/// (`message_hops(item)`, found by argument-dependent lookup, is the edges it has crossed).
template <class Item>
concept MessageItem = requires(Item& item) {
  { Item::kWireBytes } -> std::convertible_to<std::int64_t>;
  { message_hops(item) } -> std::same_as<std::int32_t&>;
};

template <MessageItem Item>
class MessageNetwork {
 public:
  MessageNetwork(std::size_t robot_count, const CommsDef& comms, std::uint64_t seed)
      : comms_(comms) {
    drop_rng_.reserve(robot_count);
    for (std::size_t i = 0; i < robot_count; ++i)
      drop_rng_.emplace_back(seed, RngPurpose::kMessageDrop, i);
  }

  /// One exchange round over `graph`. `collect(k, out)` appends every item robot k sends this
  /// round; it is called for every alive robot, in ascending order, before anything is
  /// delivered, so an item moves one hop per round whatever the robot order.
  /// `deliver(to, items)` hands one message to robot `to`: each receiver gets this round's
  /// messages in ascending sender order, then the delayed ones due now in the order they were
  /// sent. A robot that died meanwhile (alive[to] == 0) receives nothing.
  template <class Collect, class Deliver>
  void exchange_round(const CommGraph& graph, std::span<const std::uint8_t> alive,
                      Collect&& collect, Deliver&& deliver) {
    ++rounds_;
    const std::size_t n = drop_rng_.size();
    outbox_.clear();
    outbox_begin_.assign(n + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      outbox_begin_[k] = outbox_.size();
      if (!alive[k]) continue;
      const std::size_t first = outbox_.size();
      collect(k, outbox_);
      std::size_t keep = first;
      for (std::size_t m = first; m < outbox_.size(); ++m) {
        if (comms_.record_horizon_hops > 0 &&
            message_hops(outbox_[m]) >= comms_.record_horizon_hops)
          continue;
        if (keep != m) outbox_[keep] = outbox_[m];
        ++message_hops(outbox_[keep++]);
      }
      outbox_.resize(keep);
    }
    outbox_begin_[n] = outbox_.size();
    // A quiet round (nobody sends anything) only delivers what was delayed.
    if (outbox_.empty()) return deliver_due(alive, deliver);
    // Without loss or delay every message arrives this round: count them, then each receiver
    // takes its neighbours' messages in one pass.
    if (comms_.drop_probability <= 0.0 && comms_.delay_rounds == 0) {
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t items = outbox_begin_[k + 1] - outbox_begin_[k];
        if (items == 0) continue;
        const auto sent = static_cast<std::int64_t>(graph.neighbors_of(k).size());
        messages_sent_ += sent;
        bytes_sent_ +=
            sent * (kMessageHeaderBytes + static_cast<std::int64_t>(items) * Item::kWireBytes);
      }
      for (std::size_t to = 0; to < n; ++to)
        for (std::int32_t from : graph.neighbors_of(to)) {
          const std::span<const Item> message = message_of(static_cast<std::size_t>(from));
          if (!message.empty()) deliver(to, message);
        }
      return deliver_due(alive, deliver);
    }
    // Sending, sender by sender. A message delivered this round is marked on the receiver's
    // side of the edge, so each receiver then takes its messages in one pass.
    arrives_.assign(graph.neighbors.size(), 0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::span<const Item> message = message_of(k);
      if (message.empty()) continue;
      const std::int64_t bytes =
          kMessageHeaderBytes + static_cast<std::int64_t>(message.size()) * Item::kWireBytes;
      for (std::int32_t to : graph.neighbors_of(k)) {
        ++messages_sent_;
        bytes_sent_ += bytes;
        if (comms_.drop_probability > 0.0 && drop_rng_[k].bernoulli(comms_.drop_probability)) {
          ++messages_dropped_;
          continue;
        }
        if (comms_.delay_rounds > 0) {
          in_flight_.push_back(
              {rounds_ + comms_.delay_rounds, to, in_flight_items_.size(), message.size()});
          in_flight_items_.insert(in_flight_items_.end(), message.begin(), message.end());
          continue;
        }
        const std::span<const std::int32_t> from = graph.neighbors_of(static_cast<std::size_t>(to));
        const auto slot = std::lower_bound(from.begin(), from.end(), static_cast<std::int32_t>(k));
        arrives_[static_cast<std::size_t>(graph.offsets[static_cast<std::size_t>(to)]) +
                 static_cast<std::size_t>(slot - from.begin())] = 1;
      }
    }
    // Receiving, receiver by receiver (in ascending sender order, as if delivered while
    // sending): a receiver's memory is visited once per round, not once per message.
    if (comms_.delay_rounds == 0) {
      for (std::size_t to = 0; to < n; ++to) {
        const std::span<const std::int32_t> from = graph.neighbors_of(to);
        const auto first = static_cast<std::size_t>(graph.offsets[to]);
        for (std::size_t m = 0; m < from.size(); ++m)
          if (arrives_[first + m]) deliver(to, message_of(static_cast<std::size_t>(from[m])));
      }
    }
    deliver_due(alive, deliver);
  }

  std::int64_t messages_sent() const { return messages_sent_; }
  std::int64_t messages_dropped() const { return messages_dropped_; }
  std::int64_t bytes_sent() const { return bytes_sent_; }
  std::int64_t rounds() const { return rounds_; }

 private:
  /// A delayed message: in_flight_items_[begin, begin + count) for robot `to`.
  struct InFlight {
    std::int64_t deliver_round;
    std::int32_t to;
    std::size_t begin;
    std::size_t count;
  };

  std::span<const Item> message_of(std::size_t k) const {
    return {outbox_.data() + outbox_begin_[k], outbox_begin_[k + 1] - outbox_begin_[k]};
  }

  // Delivers the delayed messages due this round, in sending order; later ones wait.
  template <class Deliver>
  void deliver_due(std::span<const std::uint8_t> alive, Deliver& deliver) {
    if (in_flight_.empty()) return;
    kept_items_.clear();
    std::size_t keep = 0;
    for (const InFlight& f : in_flight_) {
      const std::span<const Item> items(in_flight_items_.data() + f.begin, f.count);
      if (f.deliver_round <= rounds_) {
        if (alive[static_cast<std::size_t>(f.to)]) deliver(static_cast<std::size_t>(f.to), items);
        continue;
      }
      in_flight_[keep++] = {f.deliver_round, f.to, kept_items_.size(), f.count};
      kept_items_.insert(kept_items_.end(), items.begin(), items.end());
    }
    in_flight_.resize(keep);
    in_flight_items_.swap(kept_items_);
  }

  CommsDef comms_;
  std::vector<Rng> drop_rng_;              ///< one loss stream per sending robot
  std::vector<Item> outbox_;               ///< scratch: this round's items, sender by sender
  std::vector<std::size_t> outbox_begin_;  ///< sender k's items start at [k], end at [k + 1]
  std::vector<std::uint8_t> arrives_;      ///< scratch: per edge, receiver side: a message came
  std::vector<InFlight> in_flight_;        ///< delayed messages, in sending order
  std::vector<Item> in_flight_items_;
  std::vector<Item> kept_items_;  ///< scratch of deliver_due()
  std::int64_t messages_sent_ = 0;
  std::int64_t messages_dropped_ = 0;
  std::int64_t bytes_sent_ = 0;
  std::int64_t rounds_ = 0;
};

}  // namespace endure
