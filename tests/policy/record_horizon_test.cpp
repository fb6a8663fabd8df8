// Energy-aware and cbaa with a record horizon (comms.record_horizon_hops): a claim does not travel
// beyond the horizon, cbaa forgets bids nobody refreshes, the treasures an agent scores within its
// energy reach are exactly the ones it could take, and on a scaled scene the world's invariants
// hold and no treasure stays claimed twice by robots within the horizon of each other.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "endure/comms/comm_graph.hpp"
#include "endure/experiments/bench.hpp"
#include "endure/metrics/run.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/cbaa.hpp"
#include "endure/policy/energy_aware.hpp"
#include "endure/policy/energy_planning.hpp"
#include "endure/sim/simulation.hpp"
#include "endure/world/invariants.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

TEST(RecordHorizon, ARobotBeyondTheHorizonIsNeverHeard) {
  // A chain 0 - 1 - 2 - 3 (0.3 m apart, range 0.34 m) and horizon 2: robot 0 hears robots 1
  // and 2, never robot 3, however long it runs; without a horizon it hears all three.
  ScenarioDef def = test::paper_with_robots(
      {{-0.45, 0.0, 0.0}, {-0.15, 0.0, 0.0}, {0.15, 0.0, 0.0}, {0.45, 0.0, 0.0}});
  def.comms.comm_range_m = 0.34;
  def.safety.barrier = false;
  for (const std::int64_t horizon : {0, 2}) {
    def.comms.record_horizon_hops = horizon;
    test::Situation s(def);
    EnergyAwarePolicy policy(s.model, 1);
    for (int t = 0; t < 5; ++t) {
      s.decide_and_apply(policy);
      ++s.world.iteration;
    }
    EXPECT_GE(policy.known(0, 2).stamp, 0) << "horizon " << horizon;
    EXPECT_EQ(policy.known(0, 2).hops, 2);
    EXPECT_EQ(policy.known(0, 3).stamp >= 0, horizon == 0) << "horizon " << horizon;
  }
}

// The paper scenario reduced to its central treasure, (0, 0), with robots at `poses`.
ScenarioDef one_treasure(std::vector<Pose> poses) {
  ScenarioDef def = test::paper_with_robots(std::move(poses));
  def.sites.treasures = {def.sites.treasures[0]};
  def.safety.barrier = false;
  return def;
}

TEST(RecordHorizon, ACbaaBidTravelsOnlyWithinTheHorizonOfItsBidder) {
  // A chain 0 - 1 - 2 - 3 (0.3 m apart, range 0.34 m) beside the one treasure, robot 0 nearest
  // it. Without a horizon every agent learns that robot 0 won; with horizon 2 robot 3 never
  // hears robot 0's bid, so once the bids it heard go stale it claims the treasure too.
  ScenarioDef def =
      one_treasure({{0.0, 0.15, 0.0}, {0.3, 0.15, 0.0}, {0.6, 0.15, 0.0}, {0.9, 0.15, 0.0}});
  def.comms.comm_range_m = 0.34;
  for (const std::int64_t horizon : {0, 2}) {
    def.comms.record_horizon_hops = horizon;
    test::Situation s(def);
    CbaaPolicy policy(s.model, 1);
    for (std::int64_t t = 0; t < kCbaaStaleIterations + 10; ++t) {
      s.decide_and_apply(policy);
      ++s.world.iteration;
    }
    EXPECT_EQ(policy.claim(0), TreasureId{0}) << "horizon " << horizon;
    for (std::size_t i = 1; i <= 2; ++i) {
      EXPECT_EQ(policy.belief(i, 0).winner, 0) << "robot " << i << ", horizon " << horizon;
      EXPECT_EQ(policy.belief(i, 0).hops, static_cast<std::int32_t>(i));
    }
    EXPECT_EQ(policy.belief(3, 0).winner, horizon == 0 ? 0 : 3) << "horizon " << horizon;
    EXPECT_EQ(policy.claim(3).valid(), horizon != 0) << "horizon " << horizon;
  }
}

TEST(RecordHorizon, CbaaForgetsABidNobodyRefreshesOnlyWithAHorizon) {
  // Robot 1 bids on the treasure and dies; robot 0 (low, so it goes to charge and never bids)
  // heard the bid (stamped at iteration 0). With a horizon it forgets the entry once it is more
  // than kCbaaForgetIterations old, not before; without one it keeps it.
  ScenarioDef def = one_treasure({{0.5, 0.0, 0.0}, {0.1, 0.0, 0.0}});
  for (const std::int64_t horizon : {0, 3}) {
    def.comms.record_horizon_hops = horizon;
    test::Situation s(def);
    s.world.robots.energy_pct[0] = 29.0;
    CbaaPolicy policy(s.model, 1);
    s.decide_and_apply(policy);
    ASSERT_EQ(policy.belief(0, 0).winner, 1);
    StepEvents events;
    kill_robot(s.world, 1, events);
    for (std::int64_t t = 1; t <= kCbaaForgetIterations + 1; ++t) {
      ++s.world.iteration;
      s.decide_and_apply(policy);
      if (t == kCbaaForgetIterations) {
        ASSERT_EQ(policy.entries_of(0).size(), 1u) << "horizon " << horizon;
      }
    }
    EXPECT_EQ(policy.entries_of(0).size(), horizon == 0 ? 1u : 0u) << "horizon " << horizon;
  }
}

TEST(RecordHorizon, TheSitesWithinEnergyReachAreAllTheFeasibleOnes) {
  // Restricting scoring to sites within energy_reach_m() loses no feasible option. At the
  // literal rates the reach (4.5 m on a full battery) is a small part of the tiled arena.
  const Scenario scenario = make_scenario(test::with_literal_rates(scaled_paper_scenario_def(200)));
  const PathPlanner planner(scenario.def().arena, scenario.def().obstacles);
  const ArenaDef& arena = scenario.def().arena;
  std::vector<TreasureOption> all, near;
  std::vector<std::int32_t> within;
  Rng rng(3, RngPurpose::kInitialPoses, 0);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec2 p{rng.uniform(arena.x_min_m, arena.x_max_m),
                 rng.uniform(arena.y_min_m, arena.y_max_m)};
    const double energy = rng.uniform(15.0, 100.0);
    evaluate_treasures(scenario, planner, 0, p, energy, 0.0, all);
    scenario.treasures_within(p, energy_reach_m(scenario, 0, energy), within);
    ASSERT_LT(within.size(), all.size());  // a small part of the tiled arena
    evaluate_treasure_list(scenario, planner, 0, p, energy, 0.0, within, near);
    std::size_t m = 0;
    for (const TreasureOption& o : all) {
      if (!o.feasible) continue;
      while (m < near.size() && near[m].treasure < o.treasure) ++m;
      ASSERT_LT(m, near.size()) << "feasible treasure " << o.treasure.index() << " not scored";
      EXPECT_EQ(near[m].treasure, o.treasure);
      EXPECT_EQ(near[m].utility, o.utility);
      EXPECT_TRUE(near[m].feasible);
    }
  }
}

// 60 robots on 12 tiles with the bench's horizon. Two robots claiming one treasure while within
// the horizon of each other must settle it as in one component without a horizon
// (conformance_test.cpp: a grace of 5 iterations for the graph changing under them).
void check_scaled_scene_with_the_bench_horizon(const std::string& policy) {
  ScenarioDef def = scaled_paper_scenario_def(60);
  def.comms.record_horizon_hops = kBenchRecordHorizonHops;
  const Scenario scenario = make_scenario(def);
  std::map<std::pair<std::size_t, std::size_t>, std::int64_t> together;
  std::int64_t delivered = 0;
  run_simulation(scenario, RunRequest{policy, 2, 1500}, [&](const Simulation& sim) {
    const WorldState& w = sim.world();
    for (const BrokenInvariant& b : check_invariants(sim.scenario(), w))
      ADD_FAILURE() << b.name << ": " << b.detail << " at " << w.iteration;
    delivered += static_cast<std::int64_t>(sim.events().deliveries.size());
    std::map<std::pair<std::size_t, std::size_t>, std::int64_t> now_together;
    for (std::size_t j = 0; j < w.treasures.size(); ++j) {
      const std::vector<RobotId> c = claimants_of(w, TreasureId{j});
      for (std::size_t x = 0; x < c.size(); ++x) {
        const std::vector<std::int32_t> hops = hop_distances(sim.graph(), c[x].index());
        for (std::size_t y = x + 1; y < c.size(); ++y) {
          const std::int32_t h = hops[c[y].index()];
          if (h < 0 || h > def.comms.record_horizon_hops) continue;
          const std::pair<std::size_t, std::size_t> key{c[x].index(), c[y].index()};
          const std::int64_t iterations = together[key] + 1;
          now_together[key] = iterations;
          EXPECT_LT(iterations, 5) << "robots " << key.first << " and " << key.second
                                   << " both claim treasure " << j << " at " << w.iteration;
        }
      }
    }
    together = std::move(now_together);
  });
  EXPECT_GT(delivered, 0) << "a run that delivers nothing checks nothing";
}

TEST(RecordHorizon, KeepsEveryInvariantAndSettlesClaimsWithinTheHorizonOnAScaledScene) {
  check_scaled_scene_with_the_bench_horizon("energy-aware");
}

TEST(RecordHorizon, CbaaKeepsEveryInvariantAndSettlesClaimsWithinTheHorizonOnAScaledScene) {
  check_scaled_scene_with_the_bench_horizon("cbaa");
}

}  // namespace
}  // namespace endure
