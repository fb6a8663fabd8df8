#include "endure/policy/cbaa.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "endure/metrics/run.hpp"
#include "endure/sim/simulation.hpp"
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

TEST(Cbaa, AWinnerConfirmsItsBidEveryTenIterationsAndKeepsIt) {
  // Robot 1 wins; it re-stamps its bid only when (iteration + 1) is a multiple of 10, and robot
  // 0 keeps trusting it: the bid it holds is never more than 9 iterations old.
  Situation s(one_treasure({{0.0, 0.5, 0.0}, {0.0, -0.2, 0.0}}));
  CbaaPolicy policy(s.model, 1);
  for (std::int64_t t = 0; t < 100; ++t) {
    s.world.iteration = t;
    s.decide_and_apply(policy);
    ASSERT_EQ(policy.claim(1), TreasureId{0}) << t;
    ASSERT_FALSE(policy.claim(0).valid()) << t;
    const std::int64_t stamp = policy.belief(0, 0).stamp;
    const std::int64_t last_confirm = t - (t + 1) % kCbaaConfirmEveryIterations;
    EXPECT_EQ(stamp, t < 9 ? 0 : last_confirm) << t;
  }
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

TEST(Cbaa, ADecideOnlyRunKeepsItsPinnedOutcome) {
  // Pinned, so any change to what cbaa decides on lossy, delayed lists shows here (message_bytes
  // aside: what a message carries may change without changing a decision). Lists travel over
  // the one message network: loss stream i for sender i, and no message without an entry.
  const Outcome out = decide_only_run(0);
  EXPECT_EQ(fmt::format("{:016x}", out.hash), "ceaea6754264e85d");
  // The run reaches every path: epochs (pick-ups), deliveries and recharges.
  EXPECT_GT(out.pickups, 2);
  EXPECT_GT(out.deliveries, 0);
  EXPECT_GT(out.charge_starts, 0);
}

// A scaled paper scene of `robots` robots under cbaa sending `sends`, with random failures.
struct SideBySide {
  ScenarioDef def;
  explicit SideBySide(std::int64_t robots) : def(scaled_paper_scenario_def(robots)) {
    def.faults.robot_failure_rate_per_s = 0.05;
  }
  Simulation run(CbaaSends sends, std::uint64_t seed) const {
    return Simulation(
        make_scenario(def),
        [sends](const PolicySetup& setup) {
          return std::make_unique<CbaaPolicy>(setup.model, setup.seed, sends);
        },
        seed);
  }
};

const CbaaPolicy& cbaa_of(const Simulation& sim) {
  return dynamic_cast<const CbaaPolicy&>(sim.policy());
}

// Every agent's claim and list, entry by entry, equal in both runs.
void expect_same_lists(const Simulation& whole, const Simulation& changes, std::int64_t t) {
  const CbaaPolicy& a = cbaa_of(whole);
  const CbaaPolicy& b = cbaa_of(changes);
  for (std::size_t i = 0; i < whole.world().robots.size(); ++i) {
    ASSERT_EQ(a.claim(i), b.claim(i)) << "robot " << i << ", iteration " << t;
    const auto x = a.entries_of(i);
    const auto y = b.entries_of(i);
    ASSERT_EQ(x.size(), y.size()) << "robot " << i << ", iteration " << t;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const CbaaEntry& e = x[k].entry;
      const CbaaEntry& f = y[k].entry;
      ASSERT_TRUE(x[k].treasure == y[k].treasure && e.epoch == f.epoch && e.bid == f.bid &&
                  e.stamp == f.stamp && e.winner == f.winner && e.hops == f.hops)
          << "robot " << i << ", site " << x[k].treasure << ", iteration " << t << ": whole "
          << e.epoch << "/" << e.bid << "/" << e.stamp << "/" << e.winner << "/" << e.hops
          << ", changes " << f.epoch << "/" << f.bid << "/" << f.stamp << "/" << f.winner << "/"
          << f.hops;
    }
  }
}

TEST(Cbaa, SendingOnlyTheChangesEndsInTheSameListsAsWholeLists) {
  // Side by side on scaled scenes (robots moving, graphs changing, robots failing, sites
  // auctioned again), with and without a record horizon (horizon 1 forgets entries its
  // neighbours still hold), on sparse and dense graphs: every list the same after every
  // iteration, and the world too; far fewer bytes on the wire.
  struct Case {
    std::int64_t robots;
    std::int64_t horizon_hops;
    double comm_range_m;
    std::uint64_t seed;
  };
  for (const Case c : {Case{120, 0, 0.0, 1}, Case{120, 12, 0.0, 2}, Case{90, 3, 0.35, 3},
                       Case{60, 0, 0.3, 4}, Case{120, 1, 0.0, 1}}) {
    SideBySide scene(c.robots);
    scene.def.comms.record_horizon_hops = c.horizon_hops;
    if (c.comm_range_m > 0.0) scene.def.comms.comm_range_m = c.comm_range_m;
    Simulation whole = scene.run(CbaaSends::kWholeList, c.seed);
    Simulation changes = scene.run(CbaaSends::kChanges, c.seed);
    ASSERT_TRUE(cbaa_of(changes).send_plan().changes_only);
    ASSERT_FALSE(cbaa_of(whole).send_plan().changes_only);
    for (std::int64_t t = 0; t < 400; ++t) {
      whole.step();
      changes.step();
      expect_same_lists(whole, changes, t);
      if (testing::Test::HasFatalFailure()) return;
    }
    EXPECT_EQ(world_hash(whole.world()), world_hash(changes.world())) << c.robots;
    const PolicyCounters w = whole.policy().counters();
    const PolicyCounters d = changes.policy().counters();
    EXPECT_LT(d.at("message_bytes"), 0.6 * w.at("message_bytes")) << c.robots;
    const auto& alive = changes.world().robots.alive;
    EXPECT_LT(std::count(alive.begin(), alive.end(), 1), c.robots) << "some robots failed";
  }
}

TEST(Cbaa, ABidGoingStaleMakesItsNeighboursSendTheSiteAgain) {
  // A chain A(0) - X(1) - R(2) - S(3) - B(4), horizon 2, the one treasure nearest A. X, R and S
  // go to charge, so only A and B bid; R hears A's bid from 2 hops (and relays it no further)
  // and B's from S, and keeps A's, the higher. A dies, then B: when A's bid goes stale at R,
  // B's (confirmed later, still held) counts there again, though S's list has not changed
  // since: S must send it again for R to take it, as with whole lists.
  ScenarioDef def = one_treasure(
      {{0.1, 0.0, 0.0}, {0.4, 0.0, 0.0}, {0.7, 0.0, 0.0}, {1.0, 0.0, 0.0}, {1.3, 0.0, 0.0}});
  def.comms.comm_range_m = 0.34;
  def.comms.record_horizon_hops = 2;
  def.safety.barrier = false;
  Situation whole_scene(def);
  Situation changes_scene(def);
  for (Situation* s : {&whole_scene, &changes_scene})
    for (std::size_t i = 1; i <= 3; ++i)
      s->world.robots.energy_pct[i] = def.policy.cbaa_low_battery_pct - 5.0;
  CbaaPolicy whole(whole_scene.model, 1, CbaaSends::kWholeList);
  CbaaPolicy changes(changes_scene.model, 1, CbaaSends::kChanges);
  std::int32_t winner_at_r = -1;
  for (std::int64_t t = 0; t < 75; ++t) {
    for (Situation* s : {&whole_scene, &changes_scene}) {
      StepEvents events;
      if (t == 10) kill_robot(s->world, 0, events);
      if (t == 20) kill_robot(s->world, 4, events);
    }
    whole_scene.decide_and_apply(whole);
    changes_scene.decide_and_apply(changes);
    if (t == 5) {
      ASSERT_EQ(whole.claim(0), TreasureId{0});
      ASSERT_EQ(whole.claim(4), TreasureId{0});
      ASSERT_EQ(whole.belief(2, 0).winner, 0);
    }
    for (std::size_t i = 0; i < 5; ++i) {
      const CbaaEntry& e = whole.belief(i, 0);
      const CbaaEntry& f = changes.belief(i, 0);
      ASSERT_TRUE(e.winner == f.winner && e.stamp == f.stamp && e.hops == f.hops)
          << "robot " << i << ", iteration " << t;
    }
    winner_at_r = whole.belief(2, 0).winner;
    ++whole_scene.world.iteration;
    ++changes_scene.world.iteration;
  }
  EXPECT_EQ(winner_at_r, 4);  // the path was taken: B's bid counted at R once A's went stale
}

TEST(Cbaa, LossOrDelaySendsWholeLists) {
  // Sending only the changes needs every neighbour to have heard the earlier rounds: with loss
  // or delay the agents send whole lists, so the runs are the same message for message.
  for (const bool delayed : {false, true}) {
    SideBySide scene(60);
    scene.def.comms.drop_probability = delayed ? 0.0 : 0.2;
    scene.def.comms.delay_rounds = delayed ? 1 : 0;
    Simulation whole = scene.run(CbaaSends::kWholeList, 5);
    Simulation changes = scene.run(CbaaSends::kChanges, 5);
    EXPECT_FALSE(cbaa_of(changes).send_plan().changes_only);
    for (std::int64_t t = 0; t < 200; ++t) {
      whole.step();
      changes.step();
    }
    expect_same_lists(whole, changes, 200);
    EXPECT_EQ(whole.policy().counters(), changes.policy().counters());
    EXPECT_EQ(world_hash(whole.world()), world_hash(changes.world()));
  }
}

}  // namespace
}  // namespace endure
