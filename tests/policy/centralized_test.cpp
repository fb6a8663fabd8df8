#include "endure/policy/centralized.hpp"

#include <gtest/gtest.h>

#include <string>

#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"
#include "endure/policy/greedy_baseline.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;
using test::Situation;

// Total utility (paper eq. 2) of the treasures `commands` hand out, by each robot's own options.
double total_utility(const Situation& s, const std::vector<Command>& commands) {
  double total = 0.0;
  std::vector<TreasureOption> options;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (commands[i].kind != Command::Kind::kFetch) continue;
    evaluate_treasures(s.scenario, s.planner, i, s.world.robots.pose[i].position(),
                       s.world.robots.energy_pct[i], 0.0, options);
    total += options[commands[i].treasure.index()].utility;
  }
  return total;
}

// Treasures (0,0) worth 5 and (-0.8,0) worth 1. Robot 0 is nearest to (0,0), robot 1 a little
// farther from it but far from (-0.8,0): taking the best pair first sends robot 1 the long way.
ScenarioDef crafted_2x2() {
  ScenarioDef def =
      test::with_literal_rates(paper_with_robots({{-0.1, 0.15, 0.0}, {0.3, 0.15, 0.0}}));
  // Batteries roomy enough that every pair is affordable: only the utilities decide.
  def.robots.params.battery_capacity_pct = 200.0;
  def.robots.params.initial_energy_pct = 200.0;
  def.sites.treasures = {def.sites.treasures[0], def.sites.treasures[4]};
  return def;
}

TEST(Centralized, OptimalAssignmentBeatsGreedyOnACrafted2x2) {
  Situation optimal(crafted_2x2());
  CentralizedPolicy policy(optimal.model);
  const auto commands = optimal.decide_and_apply(policy);
  ASSERT_EQ(commands[0].kind, Command::Kind::kFetch);
  ASSERT_EQ(commands[1].kind, Command::Kind::kFetch);
  EXPECT_EQ(commands[0].treasure, TreasureId{1});
  EXPECT_EQ(commands[1].treasure, TreasureId{0});

  Situation greedy(crafted_2x2());
  GreedyBaseline baseline(greedy.scenario);
  const auto greedy_commands = greedy.decide_and_apply(baseline);
  ASSERT_EQ(greedy_commands[0].treasure, TreasureId{0});  // nearest first
  EXPECT_GT(total_utility(optimal, commands), total_utility(greedy, greedy_commands) + 1.0);
}

TEST(Centralized, TwoRobotsOneTreasureGoesToTheHigherUtilityAndNotTwice) {
  ScenarioDef def = paper_with_robots({{0.0, 0.5, 0.0}, {0.0, -0.2, 0.0}});
  def.sites.treasures = {def.sites.treasures[0]};  // (0, 0), worth 5
  Situation s(def);
  CentralizedPolicy policy(s.model);
  auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[1].kind, Command::Kind::kFetch);
  EXPECT_EQ(commands[0].kind, Command::Kind::kKeep);
  commands = s.decide_and_apply(policy);
  EXPECT_EQ(claimants_of(s.world, TreasureId{0}), std::vector<RobotId>{RobotId{1}});
}

TEST(Centralized, ARobotOutOfCommunicationRangeIsStillAssigned) {
  ScenarioDef def = paper_with_robots({{0.8, 0.5, 0.0}, {-1.0, 0.0, 0.0}});
  def.comms.comm_range_m = 0.3;  // no edges: global knowledge does not need them
  Situation s(def);
  CentralizedPolicy policy(s.model);
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[0].kind, Command::Kind::kFetch);
  EXPECT_EQ(commands[1].kind, Command::Kind::kFetch);
  EXPECT_NE(commands[0].treasure, commands[1].treasure);
}

TEST(Centralized, ARobotAtTheMinimumChargesAtOnceAndTheOtherWorks) {
  Situation s(paper_with_robots({{1.0, 0.5, 0.0}, {0.0, 0.3, 0.0}}));
  s.world.robots.energy_pct[0] = s.scenario.def().policy.min_energy_pct;
  CentralizedPolicy policy(s.model);
  const auto commands = s.decide_and_apply(policy);
  ASSERT_EQ(commands[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(commands[0].station, StationId{1});  // (1.3, 0.8): the cheaper one to reach
  EXPECT_EQ(commands[1].kind, Command::Kind::kFetch);
  EXPECT_EQ(policy.counters().at("forced_recharges"), 1.0);
}

TEST(Centralized, LongChargesBookedAheadLeaveTasksAffordable) {
  // Two robots bound for each station, each owed a charge from 25 % to full (1875 iterations at
  // the net rate). The schedule's yield rule caps what each holds the pad, so robot 0 at 50 %
  // still has a task it can afford; counting the full charges would leave it none and send it
  // to charge as well.
  ScenarioDef def = paper_with_robots(
      {{0.0, 0.3, 0.0}, {-1.0, 0.6, 0.0}, {-1.0, 0.4, 0.0}, {1.0, 0.6, 0.0}, {1.0, 0.4, 0.0}});
  Situation s(def);
  s.world.robots.energy_pct[0] = 50.0;
  for (std::size_t k = 1; k < 5; ++k) {
    const StationId station{std::size_t{k <= 2 ? 0u : 1u}};
    s.world.robots.energy_pct[k] = 25.0;
    s.world.robots.task[k] = Task{Task::Kind::kCharge, TreasureId{}, station, 100.0};
    refresh_state(s.world, k);
  }
  CentralizedPolicy policy(s.model);
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[0].kind, Command::Kind::kFetch);
  EXPECT_EQ(policy.counters().at("forced_recharges"), 0.0);
}

TEST(Centralized, ATaskLeavesRoomForOneMoreBookingAhead) {
  // One robot, one site: the trip must leave, beyond the way to a station and the arrival
  // reserve, one capped pad hold of idle drain for a robot that may book ahead meanwhile.
  ScenarioDef def = test::with_literal_rates(paper_with_robots({{0.0, 0.4, 0.0}}));
  def.sites.treasures = {def.sites.treasures[0]};
  for (const double spare : {0.5, 1.5}) {
    Situation s(def);
    const double headroom_pct =
        booked_hold_iterations(s.scenario, 0, 1e300) * s.scenario.robot(0).static_drain_pct;
    std::vector<TreasureOption> options;
    evaluate_treasures(s.scenario, s.planner, 0, s.world.robots.pose[0].position(), 100.0, 0.0,
                       options);
    const TreasureOption& o = options[0];
    s.world.robots.energy_pct[0] = o.tau_pct + o.carry_pct + o.reserve_pct +
                                   def.policy.arrival_reserve_pct + spare * headroom_pct;
    ASSERT_GT(s.world.robots.energy_pct[0], def.policy.min_energy_pct);
    CentralizedPolicy policy(s.model);
    const auto commands = s.decide_and_apply(policy);
    EXPECT_EQ(commands[0].kind == Command::Kind::kFetch, spare > 1.0) << spare;
  }
}

TEST(Centralized, TwoStuckRobotsArePartedAndOnlyOneStepsAside) {
  // Two robots 0.2 m apart, each fetching the treasure behind the other, held still (the world
  // is not stepped): after deadlock_time_s the one without right of way escapes.
  Situation s(paper_with_robots({{0.3, 0.0, 0.0}, {0.5, 0.0, 0.0}}));
  s.world.robots.task[0] =
      Task{Task::Kind::kTreasure, TreasureId{3}, StationId{}, 0.0};  // (0.8, 0)
  s.world.robots.task[1] = Task{Task::Kind::kTreasure, TreasureId{0}, StationId{}, 0.0};  // (0, 0)
  refresh_state(s.world, 0);
  refresh_state(s.world, 1);
  CentralizedPolicy policy(s.model, 1);
  const double hold = s.scenario.def().policy.deadlock_time_s / s.scenario.def().dt_s;
  std::vector<Command> commands;
  for (int k = 0; k <= static_cast<int>(hold) + 1; ++k) {
    commands = s.decide_and_apply(policy);
    if (commands[0].kind == Command::Kind::kEscape || commands[1].kind == Command::Kind::kEscape)
      break;
    ++s.world.iteration;
  }
  EXPECT_GE(static_cast<double>(s.world.iteration), hold - 1.0);
  EXPECT_EQ(
      (commands[0].kind == Command::Kind::kEscape) + (commands[1].kind == Command::Kind::kEscape),
      1);
  EXPECT_EQ(policy.counters().at("deadlocks_detected"), 1.0);
}

TEST(Centralized, TwoRobotsThatKeepMovingSideBySideAreNotDeadlocked) {
  Situation s(paper_with_robots({{0.3, 0.0, 0.0}, {0.5, 0.0, 0.0}}));
  s.world.robots.task[0] = Task{Task::Kind::kTreasure, TreasureId{3}, StationId{}, 0.0};
  s.world.robots.task[1] = Task{Task::Kind::kTreasure, TreasureId{0}, StationId{}, 0.0};
  refresh_state(s.world, 0);
  refresh_state(s.world, 1);
  CentralizedPolicy policy(s.model, 1);
  const int hold =
      static_cast<int>(s.scenario.def().policy.deadlock_time_s / s.scenario.def().dt_s);
  for (int k = 0; k <= 2 * hold; ++k) {
    // Both drive along y together, 0.2 m apart.
    for (std::size_t i = 0; i < 2; ++i) s.world.robots.pose[i].y = -0.8 + 0.004 * k;
    const auto commands = s.decide_and_apply(policy);
    ASSERT_NE(commands[0].kind, Command::Kind::kEscape) << k;
    ASSERT_NE(commands[1].kind, Command::Kind::kEscape) << k;
    ++s.world.iteration;
  }
  EXPECT_EQ(policy.counters().at("deadlocks_detected"), 0.0);
}

TEST(CentralizedRun, TheStationScheduleKeepsEveryRobotOnFarStations) {
  // Far stations (feasible by endure analyze): before the schedule, centralized lost 3.6 robots
  // a run there; energy-aware loses few.
  const ScenarioDef def =
      load_scenario_file(std::string(ENDURE_SOURCE_DIR) + "/scenarios/suite/far-stations.toml");
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RunSummary run = run_simulation(make_scenario(def), {"centralized", seed, 10000});
    EXPECT_EQ(run.at("energy_deaths"), 0.0) << seed;
    EXPECT_GT(run.at("treasures_delivered"), 0.0) << seed;
  }
}

}  // namespace
}  // namespace endure
