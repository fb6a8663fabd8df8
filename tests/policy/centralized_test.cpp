#include "endure/policy/centralized.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace endure
