#include "endure/policy/cbaa.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdint>

#include "endure/metrics/run.hpp"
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
  CbaaPolicy policy(s.model, 1);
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
  CbaaPolicy policy(s.model, 1);
  s.decide_and_apply(policy);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
}

TEST(Cbaa, DelayedListsSettleTheConflictOnlyWhenTheyArrive) {
  // The bids sent in round 1 (iteration 0) spend two extra rounds in transit: they arrive in
  // round 3, i.e. iteration 2; until then each robot holds the treasure.
  Situation s(two_bidders_one_round(2));
  CbaaPolicy policy(s.model, 1);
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
  CbaaPolicy policy(s.model, 1);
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
  CbaaPolicy policy(s.model, 1);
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
  CbaaPolicy policy(s.model, 1);
  const auto commands = s.decide_and_apply(policy);
  ASSERT_EQ(commands[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(commands[0].station, StationId{1});  // (1.3, 0.8)
  EXPECT_EQ(commands[0].charge_to_pct, s.scenario.def().policy.cbaa_charge_target_pct);
}

TEST(Cbaa, AfterAPickUpTheSiteIsAuctionedAgain) {
  Situation s(one_treasure({{0.0, 0.0, 0.0}, {0.0, -0.5, 0.0}}));  // robot 0 on the site
  CbaaPolicy policy(s.model, 1);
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

// A decide-only run that exercises every path of the lists: 12 robots on three loose chains,
// lossy and delayed messages, pick-ups (epochs), deliveries, charging, a death. Robots move 5 cm
// per iteration straight to their targets, drain 0.4 % per iteration and gain 2 % while
// charging; no motion or safety module is involved, so only the policy decides the outcome.
struct Outcome {
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a over claims, commands, world, counters
  std::int64_t pickups = 0;
  std::int64_t deliveries = 0;
  std::int64_t charge_starts = 0;
};

Outcome decide_only_run(std::int64_t record_horizon_hops) {
  ScenarioDef def = paper_with_robots({{-1.2, -0.6, 0.0},
                                       {-0.8, -0.6, 0.0},
                                       {-0.4, -0.6, 0.0},
                                       {0.0, -0.6, 0.0},
                                       {0.4, -0.6, 0.0},
                                       {0.8, -0.6, 0.0},
                                       {-1.2, 0.6, 0.0},
                                       {-0.7, 0.6, 0.0},
                                       {-0.2, 0.6, 0.0},
                                       {0.3, 0.6, 0.0},
                                       {1.2, 0.1, 0.0},
                                       {1.2, -0.3, 0.0}});
  def.comms.comm_range_m = 0.55;
  def.comms.drop_probability = 0.2;
  def.comms.delay_rounds = 1;
  def.comms.record_horizon_hops = record_horizon_hops;
  Situation s(def);
  CbaaPolicy policy(s.model, 5);
  Outcome out;
  const auto mix = [&](std::uint64_t v) { out.hash = (out.hash ^ v) * 1099511628211ull; };
  RobotColumns& r = s.world.robots;
  for (int t = 0; t < 400; ++t) {
    const auto commands = s.decide_and_apply(policy);
    for (std::size_t i = 0; i < r.size(); ++i) {
      mix(static_cast<std::uint64_t>(commands[i].kind));
      mix(static_cast<std::uint64_t>(policy.claim(i).valid() ? policy.claim(i).index() + 1 : 0));
    }
    StepEvents events;
    if (t == 150) kill_robot(s.world, 3, events);
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (!r.alive[i]) continue;
      if (const auto target = robot_target(s.scenario, s.world, i)) {
        const Vec2 d = *target - r.pose[i].position();
        const double len = std::sqrt(norm_sq(d));
        const Vec2 p = len <= 0.05 ? *target : r.pose[i].position() + d * (0.05 / len);
        r.pose[i] = Pose{p.x, p.y, r.pose[i].theta};
      }
      r.energy_pct[i] = r.state[i] == RobotState::kCharging ? std::min(100.0, r.energy_pct[i] + 2.0)
                                                            : r.energy_pct[i] - 0.4;
    }
    resolve_arrivals(s.scenario, s.world, events);
    out.pickups += static_cast<std::int64_t>(events.pickups.size());
    out.deliveries += static_cast<std::int64_t>(events.deliveries.size());
    out.charge_starts += static_cast<std::int64_t>(events.charge_starts.size());
    ++s.world.iteration;
  }
  mix(world_hash(s.world));
  for (const auto& [key, value] : policy.counters())
    if (key != "message_bytes") mix(static_cast<std::uint64_t>(value));
  return out;
}

TEST(Cbaa, ADecideOnlyRunKeepsTheOutcomeOfTheDenseLists) {
  // Pinned to the outcome of the dense lists (every agent held an entry for every site and
  // scored every site): the sparse lists and the scoring within energy reach change nothing
  // (message_bytes aside: a message carries only the entries its sender holds). Lists travel
  // over the one message network: loss stream i for sender i, and no message without an entry.
  const Outcome out = decide_only_run(0);
  EXPECT_EQ(fmt::format("{:016x}", out.hash), "903b8b31e188e7be");
  // The run reaches every path: epochs (pick-ups), deliveries and recharges.
  EXPECT_GT(out.pickups, 2);
  EXPECT_GT(out.deliveries, 0);
  EXPECT_GT(out.charge_starts, 0);
}

}  // namespace
}  // namespace endure
