// The message network, on a plain item type: one hop per round, receivers take messages in
// ascending sender order, no message without an item, loss per sender, delay, the hop horizon,
// dead receivers, and the message and byte counters.
#include "endure/comms/message_network.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "endure/comms/comm_graph.hpp"

namespace endure {
namespace {

// A token: who wrote it and the edges it has crossed.
struct Token {
  std::int32_t writer = 0;
  std::int32_t hops = 0;
  static constexpr std::int64_t kWireBytes = 4;
};

std::int32_t& message_hops(Token& t) {
  return t.hops;
}

CommGraph line_graph(const std::vector<double>& xs, double range_m) {
  std::vector<Pose> poses;
  for (double x : xs) poses.push_back(Pose{x, 0.0, 0.0});
  const std::vector<std::uint8_t> alive(xs.size(), 1);
  return comm_graph_reference(poses, alive, range_m);
}

// Each robot sends what it holds and has not sent yet; a delivery is logged as
// (receiver, sender's first token writer, hops).
struct Relay {
  std::vector<std::vector<Token>> unsent;
  std::vector<std::vector<Token>> received;
  std::vector<std::uint8_t> alive;
  explicit Relay(std::size_t n) : unsent(n), received(n), alive(n, 1) {}

  void round(MessageNetwork<Token>& net, const CommGraph& graph) {
    net.exchange_round(
        graph, alive,
        [&](std::size_t k, std::vector<Token>& out) {
          out.insert(out.end(), unsent[k].begin(), unsent[k].end());
          unsent[k].clear();
        },
        [&](std::size_t to, std::span<const Token> m) {
          for (const Token& t : m) {
            received[to].push_back(t);
            unsent[to].push_back(t);
          }
        });
  }
};

TEST(MessageNetwork, AnItemMovesOneHopPerRoundAndCountsItsHops) {
  const CommGraph graph = line_graph({0.0, 0.5, 1.0, 1.5}, 0.6);
  MessageNetwork<Token> net(4, CommsDef{}, 1);
  Relay relay(4);
  relay.unsent[0].push_back({0, 0});
  relay.round(net, graph);
  ASSERT_EQ(relay.received[1].size(), 1u);
  EXPECT_EQ(relay.received[1][0].hops, 1);
  EXPECT_TRUE(relay.received[2].empty());
  relay.round(net, graph);
  ASSERT_EQ(relay.received[2].size(), 1u);
  EXPECT_EQ(relay.received[2][0].hops, 2);
  EXPECT_TRUE(relay.received[3].empty());
  EXPECT_EQ(net.rounds(), 2);
}

TEST(MessageNetwork, AReceiverTakesItsMessagesInAscendingSenderOrder) {
  // Robot 1 between 0 and 2; 2 sends first in no sense: the receiver sees 0 then 2.
  const CommGraph graph = line_graph({0.0, 0.5, 1.0}, 0.6);
  MessageNetwork<Token> net(3, CommsDef{}, 1);
  Relay relay(3);
  relay.unsent[2].push_back({2, 0});
  relay.unsent[0].push_back({0, 0});
  relay.round(net, graph);
  ASSERT_EQ(relay.received[1].size(), 2u);
  EXPECT_EQ(relay.received[1][0].writer, 0);
  EXPECT_EQ(relay.received[1][1].writer, 2);
}

TEST(MessageNetwork, CountsMessagesAndBytesAndSendsNothingEmpty) {
  const CommGraph graph = line_graph({0.0, 0.5, 1.0}, 0.6);
  MessageNetwork<Token> net(3, CommsDef{}, 1);
  Relay relay(3);
  relay.unsent[1] = {{1, 0}, {1, 0}};  // one message of two items to each of two neighbours
  relay.round(net, graph);
  EXPECT_EQ(net.messages_sent(), 2);
  EXPECT_EQ(net.bytes_sent(), 2 * (kMessageHeaderBytes + 2 * Token::kWireBytes));
  relay.unsent.assign(3, {});
  relay.round(net, graph);  // nobody has anything: no message
  EXPECT_EQ(net.messages_sent(), 2);
}

TEST(MessageNetwork, ALosslessRoundDeliversAsTheMarkedEdgesDo) {
  // Without loss or delay a round skips marking each edge; with a loss that never happens it
  // takes the marked way. On a random graph both deliver the same messages in the same order
  // and count the same.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(0.0, 3.0);
  std::vector<Pose> poses;
  for (int i = 0; i < 40; ++i) poses.push_back(Pose{coordinate(random), coordinate(random), 0.0});
  const std::vector<std::uint8_t> alive(poses.size(), 1);
  const CommGraph graph = comm_graph_reference(poses, alive, 0.6);
  CommsDef never_lost;
  never_lost.drop_probability = 1e-300;
  MessageNetwork<Token> fast(poses.size(), CommsDef{}, 1);
  MessageNetwork<Token> marked(poses.size(), never_lost, 1);
  Relay a(poses.size());
  Relay b(poses.size());
  for (std::size_t i = 0; i < poses.size(); i += 3) {
    a.unsent[i].push_back({static_cast<std::int32_t>(i), 0});
    b.unsent[i].push_back({static_cast<std::int32_t>(i), 0});
  }
  for (int round = 0; round < 6; ++round) {
    a.round(fast, graph);
    b.round(marked, graph);
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    ASSERT_EQ(a.received[i].size(), b.received[i].size()) << i;
    for (std::size_t m = 0; m < a.received[i].size(); ++m) {
      EXPECT_EQ(a.received[i][m].writer, b.received[i][m].writer) << i;
      EXPECT_EQ(a.received[i][m].hops, b.received[i][m].hops) << i;
    }
  }
  EXPECT_GT(fast.messages_sent(), 40);
  EXPECT_EQ(fast.messages_sent(), marked.messages_sent());
  EXPECT_EQ(fast.bytes_sent(), marked.bytes_sent());
  EXPECT_EQ(marked.messages_dropped(), 0);
}

TEST(MessageNetwork, TheHorizonHoldsBackItemsThatTravelledIt) {
  CommsDef comms;
  comms.record_horizon_hops = 2;
  const CommGraph graph = line_graph({0.0, 0.5, 1.0, 1.5}, 0.6);
  MessageNetwork<Token> net(4, comms, 1);
  Relay relay(4);
  relay.unsent[0].push_back({0, 0});
  for (int r = 0; r < 6; ++r) relay.round(net, graph);
  EXPECT_FALSE(relay.received[2].empty());
  EXPECT_TRUE(relay.received[3].empty());
}

// Two robots in range; robot 0 has one token to send.
struct Pair {
  CommGraph graph = line_graph({0.0, 0.5}, 0.6);
  MessageNetwork<Token> net;
  Relay relay{2};
  explicit Pair(const CommsDef& comms) : net(2, comms, 1) { relay.unsent[0].push_back({0, 0}); }
  void round() { relay.round(net, graph); }
  bool heard() const { return !relay.received[1].empty(); }
};

TEST(MessageNetwork, LossDropsWholeMessages) {
  CommsDef lossy;
  lossy.drop_probability = 1.0;
  Pair p(lossy);
  p.round();
  EXPECT_FALSE(p.heard());
  EXPECT_EQ(p.net.messages_dropped(), 1);
}

TEST(MessageNetwork, DelayHoldsAMessageInTransit) {
  CommsDef slow;
  slow.delay_rounds = 2;
  Pair p(slow);
  p.round();
  p.round();
  EXPECT_FALSE(p.heard());
  p.round();  // sent in round 1, two rounds in transit: quiet rounds deliver it too
  EXPECT_TRUE(p.heard());
  EXPECT_EQ(p.net.rounds(), 3);
  EXPECT_EQ(p.net.messages_sent(), 1);
}

TEST(MessageNetwork, ARobotThatDiedInTransitReceivesNothing) {
  CommsDef slow;
  slow.delay_rounds = 1;
  Pair p(slow);
  p.round();
  p.relay.alive[1] = 0;
  p.round();
  EXPECT_FALSE(p.heard());
}

TEST(MessageNetwork, LossIsTheSameForTheSameSeed) {
  const CommGraph graph = line_graph({0.0, 0.5, 1.0}, 0.6);
  CommsDef comms;
  comms.drop_probability = 0.5;
  const auto dropped = [&](std::uint64_t seed) {
    MessageNetwork<Token> net(3, comms, seed);
    Relay relay(3);
    for (int r = 0; r < 50; ++r) {
      for (std::size_t k = 0; k < 3; ++k) relay.unsent[k] = {{static_cast<std::int32_t>(k), 0}};
      relay.round(net, graph);
    }
    return net.messages_dropped();
  };
  EXPECT_EQ(dropped(3), dropped(3));
  EXPECT_GT(dropped(3), 0);
}

}  // namespace
}  // namespace endure
