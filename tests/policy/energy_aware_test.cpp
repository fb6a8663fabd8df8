// The energy-aware policy's mechanisms on hand-built situations: the auction and its
// consensus over hops, self-assignment when cut off, the station queue, deadlock escape and
// connectivity maintenance.
#include "endure/policy/energy_aware.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "endure/energy/energy.hpp"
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

// One decision, then the clock advances (so the next records are fresher).
std::vector<Command> decide_step(Situation& s, Policy& policy) {
  auto commands = s.decide_and_apply(policy);
  ++s.world.iteration;
  return commands;
}

// Moves robot i one iteration at cruise speed toward its current target (the others hold still).
void drive(Situation& s, std::size_t i) {
  const auto target = robot_target(s.scenario, s.world, i);
  if (!target) return;
  Pose& p = s.world.robots.pose[i];
  const Vec2 to = *target - p.position();
  const double d = std::hypot(to.x, to.y);
  const double step = cruise_speed_mps(s.scenario, i) * s.scenario.def().dt_s;
  if (d <= step) {
    p.x = target->x, p.y = target->y;
  } else {
    p.x += to.x / d * step, p.y += to.y / d * step;
  }
}

TEST(EnergyAware, TwoRobotsBidForOneTreasureTheCloserWinsAndBothAgree) {
  Situation s(one_treasure({{0.0, 0.5, 0.0}, {0.0, -0.2, 0.0}}));  // robot 1 is closer
  EnergyAwarePolicy policy(s.model, 1);
  auto commands = decide_step(s, policy);
  EXPECT_EQ(commands[1].kind, Command::Kind::kFetch);
  EXPECT_EQ(commands[1].treasure, TreasureId{0});
  // By the next iteration robot 0 has heard the higher bid and holds nothing.
  commands = decide_step(s, policy);
  EXPECT_NE(commands[0].kind, Command::Kind::kFetch);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
  // It stays settled.
  for (int k = 0; k < 5; ++k) decide_step(s, policy);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
  // Consensus: each knows robot 1 holds the treasure and robot 0 holds nothing.
  EXPECT_EQ(policy.known(0, 1).claim, TreasureId{0});
  EXPECT_EQ(policy.known(1, 1).claim, TreasureId{0});
  EXPECT_FALSE(policy.known(1, 0).claim.valid());
  EXPECT_FALSE(policy.known(0, 0).claim.valid());
  EXPECT_GT(policy.counters().at("messages_sent"), 0.0);
  EXPECT_EQ(policy.counters().at("self_assignments"), 0.0);
}

TEST(EnergyAware, WithSeveralRoundsPerIterationTwoBiddersSettleWithinTheIteration) {
  // Four exchange rounds: the bids made after round 1 reach the other robot in round 2, so
  // the loser drops the treasure before any command is given (paper-map.md, auction).
  Situation s(one_treasure({{0.0, 0.5, 0.0}, {0.0, -0.2, 0.0}}));
  EnergyAwarePolicy policy(s.model, 1);
  const auto commands = decide_step(s, policy);
  // Re-bids between rounds carry a new record version, so they spread within the iteration.
  EXPECT_EQ(policy.known(0, 1).claim, TreasureId{0});
  EXPECT_NE(commands[0].kind, Command::Kind::kFetch);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
}

// Four robots in a chain 0 - 1 - 2 - 3 (range 0.34 m); the ends both want the central
// treasure, robot 3 is closer. The middle robots cannot afford it (a heavy drain), and the ends
// have the least energy so the planner keeps no station wait in their reserve.
ScenarioDef three_hop_chain(std::int64_t rounds_per_iteration) {
  ScenarioDef def = test::with_literal_rates(
      one_treasure({{-0.3, 0.0, 0.0}, {-0.15, 0.3, 0.0}, {0.15, 0.3, 0.0}, {0.28, 0.0, 0.0}}));
  def.comms.comm_range_m = 0.34;
  def.comms.rounds_per_iteration = rounds_per_iteration;
  for (std::int64_t middle : {1, 2}) {
    RobotOverrideDef o;
    o.robot = middle;
    o.move_drain_pct_per_m = 15.0;  // a station is in reach, the trip is not
    def.robots.overrides.push_back(o);
  }
  return def;
}

void set_end_energies(Situation& s) {
  s.world.robots.energy_pct[0] = 99.0;
  s.world.robots.energy_pct[3] = 98.5;
}

TEST(EnergyAware, ABidCrossingThreeHopsSettlesTheConflictOnlyWhenItArrives) {
  Situation s(three_hop_chain(1));
  set_end_energies(s);
  ASSERT_EQ(hop_distances(s.graph, 0)[3], 3);
  EnergyAwarePolicy policy(s.model, 1);
  // With one exchange round per iteration, robot 3's claim (made after round 1) needs rounds
  // 2, 3 and 4 to reach robot 0: until then both hold the treasure.
  for (std::int64_t t = 0; t < 3; ++t) {
    decide_step(s, policy);
    EXPECT_EQ(claimants_of(s.world, TreasureId{0}).size(), 2u) << "iteration " << t;
  }
  const auto commands = decide_step(s, policy);
  EXPECT_EQ(commands[0].kind, Command::Kind::kRelease);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{3}});
  EXPECT_EQ(policy.known(0, 3).claim, TreasureId{0});
}

TEST(EnergyAware, WithFourRoundsPerIterationTheThreeHopConflictSettlesAtOnce) {
  Situation s(three_hop_chain(4));
  set_end_energies(s);
  EnergyAwarePolicy policy(s.model, 1);
  const auto commands = decide_step(s, policy);
  EXPECT_EQ(policy.known(0, 3).claim, TreasureId{0});
  EXPECT_NE(commands[0].kind, Command::Kind::kFetch);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{3}});
}

TEST(EnergyAware, ACutOffRobotAssignsItselfThenLosesItsClaimOnReconnection) {
  ScenarioDef def = one_treasure({{0.0, 0.4, 0.0}, {0.0, -0.45, 0.0}});
  def.comms.comm_range_m = 0.5;  // 0.85 m apart: cut off from each other
  Situation s(def);
  EnergyAwarePolicy policy(s.model, 1);
  decide_step(s, policy);
  ASSERT_EQ(claimants_of(s.world, TreasureId{0}).size(), 2u);  // each assigned itself
  EXPECT_EQ(policy.counters().at("self_assignments"), 2.0);
  // Robot 1 comes within range, 0.6 m from the treasure: robot 0 (0.4 m) bids higher.
  s.world.robots.pose[1] = Pose{0.45, 0.4, 0.0};
  const auto commands = decide_step(s, policy);
  EXPECT_EQ(commands[1].kind, Command::Kind::kRelease);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{0}});
  EXPECT_FALSE(policy.known(1, 1).claim.valid());
  EXPECT_EQ(policy.known(1, 0).claim, TreasureId{0});
}

// Three robots around the central treasure (range 0.5 m): robot 1 wins it, robots 0 and 2 are
// outbid. Then robot 2 drifts out of everyone's range (0.27 m from where it was last heard).
Situation lost_neighbour(bool connectivity_maintenance) {
  ScenarioDef def = one_treasure({{0.0, 0.3, 0.0}, {0.0, -0.1, 0.0}, {-0.3, 0.5, 0.0}});
  def.comms.comm_range_m = 0.5;
  def.policy.connectivity_maintenance = connectivity_maintenance;
  return Situation(def);
}

// Runs up to `iterations` decisions, driving robot 0; returns the first iteration at which
// robots 0 and 2 share a component again, or -1.
std::int64_t run_until_rejoined(Situation& s, EnergyAwarePolicy& policy, std::int64_t iterations,
                                std::vector<Command::Kind>& robot0_commands) {
  for (std::int64_t t = 0; t < iterations; ++t) {
    const auto commands = decide_step(s, policy);
    robot0_commands.push_back(commands[0].kind);
    drive(s, 0);
    s.refresh_graph();
    if (s.graph.same_component(0, 2)) return t;
  }
  return -1;
}

TEST(EnergyAware, AnIdleRobotThatLostANeighbourDrivesToItsLastKnownPositionAndReconnects) {
  Situation s = lost_neighbour(true);
  EnergyAwarePolicy policy(s.model, 1);
  decide_step(s, policy);
  decide_step(s, policy);
  ASSERT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
  s.world.robots.pose[2] = Pose{-0.55, 0.6, 0.0};
  s.refresh_graph();
  ASSERT_FALSE(s.graph.same_component(0, 2));
  std::vector<Command::Kind> kinds;
  const std::int64_t rejoined = run_until_rejoined(s, policy, 400, kinds);
  ASSERT_GE(rejoined, 0) << "robot 0 never came back within range of robot 2";
  // It started only once robot 2's record had gone stale (30 iterations), toward (-0.3, 0.5).
  const auto first = std::find(kinds.begin(), kinds.end(), Command::Kind::kReconnect);
  ASSERT_NE(first, kinds.end());
  EXPECT_GE(first - kinds.begin(), kStaleRecordIterations - 1);
  EXPECT_EQ(s.world.robots.detour_goal_m[0].x, -0.3);
  EXPECT_EQ(s.world.robots.detour_goal_m[0].y, 0.5);
  EXPECT_GE(policy.counters().at("reconnections"), 1.0);
  // Once it hears robot 2 again it ends the detour and rejoins the auction.
  for (int k = 0; k < 3 && s.world.robots.detour[0] == Detour::kReconnect; ++k)
    decide_step(s, policy);
  EXPECT_EQ(s.world.robots.detour[0], Detour::kNone);
}

TEST(EnergyAware, WithConnectivityMaintenanceOffTheIdleRobotStaysPut) {
  Situation s = lost_neighbour(false);
  EnergyAwarePolicy policy(s.model, 1);
  decide_step(s, policy);
  decide_step(s, policy);
  s.world.robots.pose[2] = Pose{-0.55, 0.6, 0.0};
  std::vector<Command::Kind> kinds;
  EXPECT_EQ(run_until_rejoined(s, policy, 400, kinds), -1);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), Command::Kind::kReconnect), 0);
  EXPECT_EQ(s.world.robots.pose[0].x, 0.0);
}

TEST(EnergyAware, AnIsolatedIdleRobotDrivesBackTowardTheRobotItLastHeard) {
  // Paper Sec. 2.4: a robot out of range of all others, after its task, drives to the last
  // known position of its closest robot. Robot 0 is outbid by robot 1, then carried out of
  // range (0.6 m, range 0.5 m) where the treasure is still affordable.
  ScenarioDef def = one_treasure({{0.0, 0.3, 0.0}, {0.0, -0.1, 0.0}});
  def.comms.comm_range_m = 0.5;
  Situation s(def);
  EnergyAwarePolicy policy(s.model, 1);
  decide_step(s, policy);
  decide_step(s, policy);
  ASSERT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
  s.world.robots.pose[0] = Pose{-0.45, 0.3, 0.0};
  std::vector<Command> last;
  for (std::int64_t t = 0; t <= kStaleRecordIterations + 2; ++t) {
    last = decide_step(s, policy);
    if (last[0].kind != Command::Kind::kKeep) break;
  }
  // Cut off from everyone, it reconnects before bidding (it does not assign itself).
  ASSERT_EQ(last[0].kind, Command::Kind::kReconnect);
  EXPECT_EQ(policy.counters().at("self_assignments"), 0.0);
  EXPECT_EQ(last[0].goal_m.x, 0.0);
  EXPECT_EQ(last[0].goal_m.y, -0.1);
}

// The paper scenario with one station (-1.3, 0.8) and three robots near it, all at or below
// E_min (15, 12 and 18%), so none may take a task: each must charge.
//
// Why the paper scenario's rates and not the literal per-iteration ones (paper-literal.toml),
// ten times larger: there the three cannot all
// reach the pad. A waiting slot is 0.45 m from the pad, 90 iterations at cruise (0.005 m per
// iteration), so every swap costs the called robot about 9.5% (alpha 0.1%/it plus beta 2%/m)
// and every other waiting robot 9%. Robot 0 reaches the pad at iteration ~115 with 33%;
// robot 1 (42%) then has ~30% and robot 2 (48%) ~36%, and they drain 0.1% per iteration while
// the pad gains the charging robot 0.4%. For robot 2 to arrive alive, robots 0 and 1 together
// may charge at most ~170 iterations with two ideal 90-iteration swaps; measured swaps near the
// pad, with the barrier slowing the robots that pass each other, take 130-140 iterations, and
// then robot 2 (11% when robot 1 starts charging, 0.4 m out) is dry before the pad frees
// whatever the charging robot does: the team has too little energy for a third charge to start.
ScenarioDef one_station_queue() {
  ScenarioDef def = paper_with_robots({{-0.9, 0.4, 0.0}, {-0.7, 0.2, 0.0}, {-1.0, 0.1, 0.0}});
  def.sites.stations = {def.sites.stations[0]};
  const double energies[] = {15.0, 12.0, 18.0};
  for (std::int64_t i = 0; i < 3; ++i) {
    RobotOverrideDef o;
    o.robot = i;
    o.initial_energy_pct = energies[i];
    def.robots.overrides.push_back(o);
  }
  return def;
}

// The world's first-come rule: an idle pad goes to the first robot to reach it (it is never
// kept empty for a farther robot), so robot 0, nearest, charges first. Among the robots waiting
// when the pad frees, the one with the least energy goes next: robot 1 (12%) before robot 2
// (18%). Robot 0, leaving the pad to park while robot 1 is called to it, must keep off robot
// 1's way in (park_spot()). At these rates the crossing costs robot 1 about 1% and is not
// fatal; at the literal rates (see above) it was: robot 1 died 0.2 m from the pad.
TEST(EnergyAware, AnIdlePadGoesToTheFirstArrivalThenTheLowestEnergyWaiterAndNobodyDies) {
  Simulation sim(make_scenario(one_station_queue()), "energy-aware", 1);
  std::vector<std::size_t> order;
  int dead = 0;
  for (std::int64_t t = 0; t < 6000 && order.size() < 3; ++t) {
    sim.step();
    int charging = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      if (sim.world().robots.state[i] != RobotState::kCharging) continue;
      ++charging;
      if (std::find(order.begin(), order.end(), i) == order.end()) order.push_back(i);
    }
    ASSERT_LE(charging, 1) << "iteration " << t;
    for (std::size_t i = 0; i < 3; ++i) dead += sim.world().robots.alive[i] ? 0 : 1;
    if (dead > 0) break;
  }
  EXPECT_EQ(dead, 0);
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2}));
}

// Two robots on one line, each driving where the other is: robot 0 carries from the central
// treasure to the only bin (-0.5, -0.7); robot 1 starts beyond that bin and heads for the
// treasure once robot 0 has picked it up.
ScenarioDef head_on(bool deadlock_avoidance) {
  ScenarioDef def = one_treasure({{0.0, 0.02, -2.19}, {-0.64, -0.9, 0.95}});
  def.sites.bins = {def.sites.bins[4]};
  def.policy.deadlock_avoidance = deadlock_avoidance;
  return def;
}

struct HeadOnOutcome {
  double detected = 0.0, resolved = 0.0;
  std::int64_t delivered = 0, picked_up_by_1 = 0;
};

HeadOnOutcome run_head_on(bool deadlock_avoidance) {
  Simulation sim(make_scenario(head_on(deadlock_avoidance)), "energy-aware", 1);
  HeadOnOutcome out;
  for (std::int64_t t = 0; t < 1500; ++t) {
    sim.step();
    for (const auto& p : sim.events().pickups)
      if (p == RobotId{1}) ++out.picked_up_by_1;
  }
  out.detected = sim.policy().counters().at("deadlocks_detected");
  out.resolved = sim.policy().counters().at("deadlocks_resolved");
  out.delivered = sim.world().treasures_delivered;
  return out;
}

TEST(EnergyAware, AHeadOnDeadlockIsDetectedAndResolved) {
  const HeadOnOutcome on = run_head_on(true);
  const HeadOnOutcome off = run_head_on(false);
  EXPECT_GE(on.detected, 1.0);
  EXPECT_GE(on.resolved, 1.0);
  EXPECT_GE(on.delivered, 1);
  EXPECT_GE(on.picked_up_by_1, 1);
  EXPECT_EQ(off.detected, 0.0);
}

}  // namespace
}  // namespace endure
