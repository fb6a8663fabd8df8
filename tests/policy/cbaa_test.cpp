#include "endure/policy/cbaa.hpp"

#include <gtest/gtest.h>

#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;
using test::Situation;

// The paper scenario reduced to its central treasure, (0, 0) worth 5.
ScenarioDef one_treasure(std::vector<Pose> poses) {
  ScenarioDef def = paper_with_robots(std::move(poses));
  def.sites.treasures = {def.sites.treasures[0]};
  return def;
}

TEST(Cbaa, TwoRobotsBidForOneTreasureAndTheHigherBidWinsEverywhere) {
  Situation s(one_treasure({{0.0, 0.5, 0.0}, {0.0, -0.2, 0.0}}));  // robot 1 is closer
  CbaaPolicy policy(s.scenario, 1);
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[1].kind, Command::Kind::kFetch);
  EXPECT_EQ(commands[0].kind, Command::Kind::kKeep);  // outbid, nothing else to bid on
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
  // Consensus: both agents hold the same winner and winning bid.
  EXPECT_EQ(policy.belief(0, 0).winner, 1);
  EXPECT_EQ(policy.belief(1, 0).winner, 1);
  EXPECT_EQ(policy.belief(0, 0).bid, policy.belief(1, 0).bid);
  EXPECT_GT(policy.counters().at("messages_sent"), 0.0);
}

// One exchange round per iteration; the same two bidders as above.
ScenarioDef two_bidders_one_round(std::int64_t delay_rounds) {
  ScenarioDef def = one_treasure({{0.0, 0.5, 0.0}, {0.0, -0.2, 0.0}});
  def.comms.rounds_per_iteration = 1;
  def.comms.delay_rounds = delay_rounds;
  return def;
}

TEST(Cbaa, WithoutDelayTheConflictSettlesInTheFirstIteration) {
  Situation s(two_bidders_one_round(0));
  CbaaPolicy policy(s.scenario, 1);
  s.decide_and_apply(policy);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
}

TEST(Cbaa, DelayedListsSettleTheConflictOnlyWhenTheyArrive) {
  // The bids sent in round 1 (iteration 0) spend two extra rounds in transit: they arrive in
  // round 3, i.e. iteration 2; until then each robot holds the treasure.
  Situation s(two_bidders_one_round(2));
  CbaaPolicy policy(s.scenario, 1);
  for (int t = 0; t < 2; ++t) {
    s.decide_and_apply(policy);
    ++s.world.iteration;
    EXPECT_EQ(claimants_of(s.world, TreasureId{0}).size(), 2u) << "iteration " << t;
    EXPECT_EQ(policy.belief(0, 0).winner, 0) << "iteration " << t;
  }
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[0].kind, Command::Kind::kRelease);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
  EXPECT_EQ(policy.belief(0, 0).winner, 1);
  EXPECT_EQ(policy.belief(1, 0).winner, 1);
  // Honest counting: every list sent is counted once, when it is sent.
  EXPECT_EQ(policy.counters().at("messages_sent"), 6.0);
}

TEST(Cbaa, ACutOffRobotAssignsItselfThenLosesItsClaimOnReconnection) {
  ScenarioDef def = one_treasure({{0.0, 0.4, 0.0}, {0.0, -0.45, 0.0}});
  def.comms.comm_range_m = 0.5;  // 0.85 m apart: cut off from each other
  Situation s(def);
  CbaaPolicy policy(s.scenario, 1);
  s.decide_and_apply(policy);
  ASSERT_EQ(claimants_of(s.world, TreasureId{0}).size(), 2u);  // each assigned itself
  EXPECT_EQ(policy.counters().at("self_assignments"), 2.0);
  // Robot 1 comes within range, still farther from the treasure than robot 0 was when it bid.
  s.world.robots.pose[1] = Pose{0.45, 0.4, 0.0};
  ++s.world.iteration;
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[1].kind, Command::Kind::kRelease);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{0}});
  EXPECT_FALSE(policy.claim(1).valid());
}

TEST(Cbaa, ADeadWinnerBlocksTheTreasureOnlyUntilItsBidGoesStale) {
  Situation s(one_treasure({{0.0, 0.5, 0.0}, {0.0, -0.2, 0.0}}));
  CbaaPolicy policy(s.scenario, 1);
  s.decide_and_apply(policy);
  ASSERT_EQ(policy.claim(1), TreasureId{0});
  StepEvents events;
  kill_robot(s.world, 1, events);
  std::int64_t waited = 0;
  while (!policy.claim(0).valid() && waited < 3 * kCbaaStaleIterations) {
    ++s.world.iteration;
    ++waited;
    s.decide_and_apply(policy);
  }
  EXPECT_EQ(policy.claim(0), TreasureId{0});
  EXPECT_GT(waited, kCbaaStaleIterations - 2);  // it trusted the last confirmation a while
  EXPECT_LE(waited, kCbaaStaleIterations + 2);
}

TEST(Cbaa, AnIdleRobotBelowTheThresholdChargesAtTheNearestStationToTheTarget) {
  Situation s(paper_with_robots({{1.0, 0.5, 0.0}}));
  s.world.robots.energy_pct[0] = 29.0;
  CbaaPolicy policy(s.scenario, 1);
  const auto commands = s.decide_and_apply(policy);
  ASSERT_EQ(commands[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(commands[0].station, StationId{1});  // (1.3, 0.8)
  EXPECT_EQ(commands[0].charge_to_pct, s.scenario.def().policy.cbaa_charge_target_pct);
}

TEST(Cbaa, AfterAPickUpTheSiteIsAuctionedAgain) {
  Situation s(one_treasure({{0.0, 0.0, 0.0}, {0.0, -0.5, 0.0}}));  // robot 0 on the site
  CbaaPolicy policy(s.scenario, 1);
  s.decide_and_apply(policy);
  StepEvents events;
  resolve_arrivals(s.scenario, s.world, events);
  ASSERT_TRUE(s.world.robots.carrying[0].valid());
  ++s.world.iteration;
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[1].kind, Command::Kind::kFetch);
  EXPECT_EQ(policy.belief(0, 0).winner, 1);
  EXPECT_EQ(policy.belief(0, 0).epoch, 1);
}

}  // namespace
}  // namespace endure
