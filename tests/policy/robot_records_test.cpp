// Records over the message network: records move one hop per exchange round, cut-off robots
// keep what they last heard, loss and delay behave as configured, messages and bytes are
// counted, and with a record horizon a record goes no farther than the horizon and old records
// can be forgotten.
#include "endure/policy/robot_records.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "endure/comms/comm_graph.hpp"
#include "endure/comms/message_network.hpp"

namespace endure {
namespace {

// Every robot's book and the network between them, all robots alive.
class Team {
 public:
  Team(std::size_t n, const CommsDef& comms, std::uint64_t seed)
      : network_(n, comms, seed), alive_(n, 1) {
    for (std::size_t i = 0; i < n; ++i) books_.emplace_back(i);
  }
  void publish(std::size_t i, const RobotRecord& rec) { books_[i].publish(rec); }
  void forget_before(std::int64_t stamp) {
    for (RecordBook& b : books_) b.forget_before(stamp);
  }
  void watch_claims(std::int64_t stamp) {
    for (RecordBook& b : books_) b.watch_claims(stamp);
  }
  bool take_claim_news(std::size_t i) { return books_[i].take_claim_news(); }
  // One round; returns the messages it sent.
  std::int64_t exchange_round(const CommGraph& graph) {
    const std::int64_t before = network_.messages_sent();
    network_.exchange_round(
        graph, alive_,
        [&](std::size_t k, std::vector<SentRecord>& out) { books_[k].collect_fresh(out); },
        [&](std::size_t to, std::span<const SentRecord> m) { books_[to].learn(m); });
    return network_.messages_sent() - before;
  }
  const RobotRecord& known(std::size_t i, std::size_t k) const { return books_[i].known(k); }
  std::span<const HeardRecord> records_of(std::size_t i) const { return books_[i].records(); }
  std::int64_t messages_sent() const { return network_.messages_sent(); }
  std::int64_t messages_dropped() const { return network_.messages_dropped(); }
  std::int64_t bytes_sent() const { return network_.bytes_sent(); }
  std::int64_t rounds() const { return network_.rounds(); }

 private:
  MessageNetwork<SentRecord> network_;
  std::vector<RecordBook> books_;
  std::vector<std::uint8_t> alive_;
};

// Robots on the x axis at the given positions, all alive, with comm range `range_m`.
CommGraph line_graph(const std::vector<double>& xs, double range_m) {
  std::vector<Pose> poses;
  for (double x : xs) poses.push_back(Pose{x, 0.0, 0.0});
  const std::vector<std::uint8_t> alive(xs.size(), 1);
  return comm_graph_reference(poses, alive, range_m);
}

RobotRecord record_at(std::int64_t stamp, double x) {
  RobotRecord rec;
  rec.stamp = stamp;
  rec.position_m = Vec2{x, 0.0};
  rec.energy_pct = 50.0;
  return rec;
}

// A chain 0 - 1 - 2 - 3, 0.5 m apart, range 0.6 m: robot 3 is three hops from robot 0.
const std::vector<double> kChain = {0.0, 0.5, 1.0, 1.5};

TEST(RobotRecords, ARecordCrossesThreeHopsInExactlyThreeRounds) {
  const CommGraph graph = line_graph(kChain, 0.6);
  Team gossip(4, CommsDef{}, 1);
  gossip.publish(0, record_at(7, 0.0));
  for (std::size_t round = 1; round <= 3; ++round) {
    gossip.exchange_round(graph);
    for (std::size_t k = 1; k < 4; ++k) {
      // After `round` rounds, robots within `round` hops know it, and no one farther does.
      EXPECT_EQ(gossip.known(k, 0).stamp, k <= round ? 7 : -1)
          << "robot " << k << " round " << round;
    }
  }
  EXPECT_EQ(gossip.known(3, 0).position_m.x, 0.0);
  EXPECT_EQ(gossip.rounds(), 3);
}

TEST(RobotRecords, ACutOffRobotKeepsTheLastRecordItHeard) {
  Team gossip(4, CommsDef{}, 1);
  const CommGraph chain = line_graph(kChain, 0.6);
  gossip.publish(0, record_at(7, 0.0));
  for (int round = 0; round < 3; ++round) gossip.exchange_round(chain);
  ASSERT_EQ(gossip.known(3, 0).stamp, 7);
  // Robot 3 drives away; robot 0 moves and publishes a fresher record.
  const CommGraph split = line_graph({0.0, 0.5, 1.0, 3.0}, 0.6);
  gossip.publish(0, record_at(8, 0.1));
  for (int round = 0; round < 5; ++round) gossip.exchange_round(split);
  EXPECT_EQ(gossip.known(2, 0).stamp, 8);
  EXPECT_EQ(gossip.known(3, 0).stamp, 7);
  EXPECT_EQ(gossip.known(3, 0).position_m.x, 0.0);
}

TEST(RobotRecords, WithDropProbabilityOneNothingIsDelivered) {
  CommsDef comms;
  comms.drop_probability = 1.0;
  Team gossip(4, comms, 1);
  const CommGraph graph = line_graph(kChain, 0.6);
  for (std::size_t i = 0; i < 4; ++i) gossip.publish(i, record_at(3, static_cast<double>(i)));
  for (int round = 0; round < 5; ++round) gossip.exchange_round(graph);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t k = 0; k < 4; ++k) {
      if (k != i) {
        EXPECT_EQ(gossip.known(i, k).stamp, -1) << i << " of " << k;
      }
    }
  EXPECT_GT(gossip.messages_sent(), 0);
  EXPECT_EQ(gossip.messages_dropped(), gossip.messages_sent());
}

TEST(RobotRecords, DelayRoundsHoldAMessageInTransit) {
  CommsDef comms;
  comms.delay_rounds = 2;
  Team gossip(2, comms, 1);
  const CommGraph graph = line_graph({0.0, 0.5}, 0.6);
  gossip.publish(0, record_at(4, 0.0));
  gossip.exchange_round(graph);
  EXPECT_EQ(gossip.known(1, 0).stamp, -1);
  gossip.exchange_round(graph);
  EXPECT_EQ(gossip.known(1, 0).stamp, -1);
  gossip.exchange_round(graph);  // sent in round 1, two rounds in transit
  EXPECT_EQ(gossip.known(1, 0).stamp, 4);
}

TEST(RobotRecords, CountsOneMessagePerNeighbourAndBytesPerRecordUntilQuiet) {
  // Chain 0 - 1 - 2; everyone publishes at once.
  const CommGraph graph = line_graph({0.0, 0.5, 1.0}, 0.6);
  Team gossip(3, CommsDef{}, 1);
  for (std::size_t i = 0; i < 3; ++i) gossip.publish(i, record_at(1, static_cast<double>(i)));
  constexpr std::int64_t kHeader = kMessageHeaderBytes, kRec = SentRecord::kWireBytes;
  // Round 1: 0->1, 1->0, 1->2, 2->1, one own record each.
  EXPECT_EQ(gossip.exchange_round(graph), 4);
  EXPECT_EQ(gossip.bytes_sent(), 4 * (kHeader + kRec));
  // Round 2: the ends forward robot 1's record to it; robot 1 forwards both ends' records.
  EXPECT_EQ(gossip.exchange_round(graph), 4);
  EXPECT_EQ(gossip.bytes_sent(),
            4 * (kHeader + kRec) + 2 * (kHeader + kRec) + 2 * (kHeader + 2 * kRec));
  // Round 3: each end forwards the other end's record to robot 1; then nothing is new.
  EXPECT_EQ(gossip.exchange_round(graph), 2);
  EXPECT_EQ(gossip.exchange_round(graph), 0);
  EXPECT_EQ(gossip.messages_sent(), 10);
  EXPECT_EQ(gossip.rounds(), 4);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(gossip.known(i, k).stamp, 1);
}

TEST(RobotRecords, RecordsCarryTheNumberOfEdgesTheyCrossed) {
  const CommGraph graph = line_graph(kChain, 0.6);
  Team gossip(4, CommsDef{}, 1);
  gossip.publish(0, record_at(7, 0.0));
  for (int round = 0; round < 3; ++round) gossip.exchange_round(graph);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(gossip.known(k, 0).hops, static_cast<int>(k));
}

TEST(RobotRecords, ARecordTravelsNoFartherThanTheHorizon) {
  // Horizon 2 on the chain 0 - 1 - 2 - 3: robots 1 and 2 hear robot 0, robot 3 never does,
  // however many rounds run, while robot 3's own record reaches robot 1 (two hops).
  CommsDef comms;
  comms.record_horizon_hops = 2;
  const CommGraph graph = line_graph(kChain, 0.6);
  Team gossip(4, comms, 1);
  for (std::size_t i = 0; i < 4; ++i) gossip.publish(i, record_at(7, static_cast<double>(i)));
  for (int round = 0; round < 10; ++round) gossip.exchange_round(graph);
  EXPECT_EQ(gossip.known(1, 0).stamp, 7);
  EXPECT_EQ(gossip.known(2, 0).stamp, 7);
  EXPECT_EQ(gossip.known(3, 0).stamp, -1);
  EXPECT_EQ(gossip.known(1, 3).stamp, 7);
  EXPECT_EQ(gossip.known(0, 3).stamp, -1);
  // Each robot holds only what reached it: itself and the robots within two hops.
  EXPECT_EQ(gossip.records_of(0).size(), 3u);
  EXPECT_EQ(gossip.records_of(1).size(), 4u);
  EXPECT_EQ(gossip.records_of(3).size(), 3u);
  // A fresher record of robot 0 still stops at robot 2.
  gossip.publish(0, record_at(8, 0.0));
  for (int round = 0; round < 10; ++round) gossip.exchange_round(graph);
  EXPECT_EQ(gossip.known(2, 0).stamp, 8);
  EXPECT_EQ(gossip.known(3, 0).stamp, -1);
}

TEST(RobotRecords, RecordsAreHeldInRobotOrder) {
  const CommGraph graph = line_graph({0.0, 0.5, 1.0}, 0.6);
  Team gossip(3, CommsDef{}, 1);
  gossip.publish(2, record_at(1, 1.0));
  gossip.publish(1, record_at(1, 0.5));
  for (int round = 0; round < 3; ++round) gossip.exchange_round(graph);
  gossip.publish(0, record_at(2, 0.0));  // its own record arrives last, goes first
  const std::span<const HeardRecord> held = gossip.records_of(0);
  ASSERT_EQ(held.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(held[k].about, static_cast<std::int32_t>(k));
}

// A message that skips some of the robots a book holds, and tells of some it does not, is learnt
// record by record: each fresher one taken, new robots inserted in order, the others kept.
TEST(RobotRecords, LearnMergesAMessageWithGapsOnBothSides) {
  RecordBook book(0);
  const auto sent = [](std::int32_t about, std::int64_t version, double x) {
    SentRecord s{about, record_at(version, x)};
    s.record.version = version;
    return s;
  };
  const std::vector<SentRecord> first = {sent(2, 1, 2.0), sent(5, 1, 5.0), sent(6, 1, 6.0),
                                         sent(9, 1, 9.0)};
  book.learn(first);
  // Skips 2 and 6, tells of 0 (itself), 1, 3, 4, 7 and 10 anew, 5 fresher, 9 older.
  const std::vector<SentRecord> second = {sent(0, 7, 0.5), sent(1, 2, 1.0),  sent(3, 2, 3.0),
                                          sent(4, 2, 4.0), sent(5, 3, 5.5),  sent(7, 2, 7.0),
                                          sent(9, 0, 9.5), sent(10, 2, 10.0)};
  book.learn(second);
  const std::vector<std::int32_t> about = {1, 2, 3, 4, 5, 6, 7, 9, 10};
  const std::span<const HeardRecord> held = book.records();
  ASSERT_EQ(held.size(), about.size());
  for (std::size_t n = 0; n < about.size(); ++n) EXPECT_EQ(held[n].about, about[n]);
  EXPECT_EQ(book.known(0).stamp, -1);  // its own record is never learnt from others
  EXPECT_EQ(book.known(2).position_m.x, 2.0);
  EXPECT_EQ(book.known(5).position_m.x, 5.5);
  EXPECT_EQ(book.known(9).position_m.x, 9.0);
  EXPECT_EQ(book.known(10).position_m.x, 10.0);
  EXPECT_EQ(book.known(8).stamp, -1);
}

TEST(RobotRecords, ForgetBeforeDropsOldRecordsOfOthersButNotOwnRecord) {
  const CommGraph graph = line_graph({0.0, 0.5}, 0.6);
  Team gossip(2, CommsDef{}, 1);
  gossip.publish(0, record_at(3, 0.0));
  gossip.publish(1, record_at(5, 0.5));
  gossip.exchange_round(graph);
  gossip.forget_before(4);
  EXPECT_EQ(gossip.known(1, 0).stamp, -1);  // stamped 3: forgotten
  EXPECT_EQ(gossip.known(0, 1).stamp, 5);
  EXPECT_EQ(gossip.known(0, 0).stamp, 3);  // its own record stays, whatever its stamp
  // A forgotten robot is learnt again from its next record.
  gossip.publish(0, record_at(6, 0.0));
  gossip.exchange_round(graph);
  EXPECT_EQ(gossip.known(1, 0).stamp, 6);
}

TEST(RobotRecords, ClaimNewsComesOnlyWithAClaimBidOrStateChangeOrANewlyFreshRobot) {
  // Robot 1 hears robot 0 over one edge. A fresher record that only moved brings no news; one
  // with another claim, bid or state does, and so does one that makes robot 0 fresh again
  // (stamped at or after the watched stamp where the held one was before it).
  const CommGraph graph = line_graph({0.0, 0.5}, 0.6);
  Team gossip(2, CommsDef{}, 1);
  gossip.watch_claims(0);
  EXPECT_TRUE(gossip.take_claim_news(1));  // everyone starts with news
  EXPECT_FALSE(gossip.take_claim_news(1));
  const auto hear = [&](const RobotRecord& rec) {
    gossip.publish(0, rec);
    gossip.exchange_round(graph);
    return gossip.take_claim_news(1);
  };
  RobotRecord rec = record_at(3, 0.0);
  EXPECT_TRUE(hear(rec));  // never heard of before
  rec.position_m.x = 0.1;
  rec.energy_pct = 49.0;
  EXPECT_FALSE(hear(rec));
  rec.claim = TreasureId{2};
  EXPECT_TRUE(hear(rec));
  rec.bid_utility = 0.5;
  EXPECT_TRUE(hear(rec));
  rec.state = RobotState::kGoToTreasure;
  EXPECT_TRUE(hear(rec));
  EXPECT_FALSE(hear(rec));
  gossip.watch_claims(10);
  EXPECT_TRUE(gossip.take_claim_news(1));
  rec.stamp = 9;  // still before the watched stamp: as stale as the held one
  EXPECT_FALSE(hear(rec));
  rec.stamp = 10;
  EXPECT_TRUE(hear(rec));
  rec.stamp = 11;
  EXPECT_FALSE(hear(rec));
}

}  // namespace
}  // namespace endure
