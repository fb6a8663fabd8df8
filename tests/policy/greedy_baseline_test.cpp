#include "endure/policy/greedy_baseline.hpp"

#include <gtest/gtest.h>

#include <random>

#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;
using test::Situation;

// Paper treasures: 0 (0,0) v5, 1 (0,0.8) v7, 2 (0,-0.8) v3, 3 (0.8,0) v9, 4 (-0.8,0) v1.

TEST(GreedyBaseline, EachRobotGetsItsNearestTreasureWhateverTheValue) {
  Situation s(paper_with_robots({{-0.7, 0.1, 0.0}, {0.1, 0.7, 0.0}}));
  GreedyBaseline policy(s.scenario);
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[0].kind, Command::Kind::kFetch);
  EXPECT_EQ(commands[0].treasure, TreasureId{4});  // nearest, though it is worth only 1
  EXPECT_EQ(commands[1].treasure, TreasureId{1});
}

TEST(GreedyBaseline, TheClosestRobotKeepsAContestedTreasureAndTheOtherTakesItsNextNearest) {
  // Both are nearest to treasure 3 at (0.8, 0); robot 1 is closer.
  Situation s(paper_with_robots({{0.8, 0.3, 0.0}, {0.8, -0.2, 0.0}}));
  GreedyBaseline policy(s.scenario);
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[1].treasure, TreasureId{3});
  // Robot 0's next nearest among the rest: treasure 1 at (0, 0.8) (0.94 m) vs 0 at (0,0) (0.85 m).
  EXPECT_EQ(commands[0].treasure, TreasureId{0});
}

TEST(GreedyBaseline, AClaimedTreasureIsNotGivenTwice) {
  Situation s(paper_with_robots({{0.8, 0.3, 0.0}, {0.8, -0.2, 0.0}}));
  GreedyBaseline policy(s.scenario);
  s.decide_and_apply(policy);
  const auto again = s.decide_and_apply(policy);
  EXPECT_EQ(again[0].kind, Command::Kind::kKeep);  // both busy now: nothing new to say
  EXPECT_EQ(again[1].kind, Command::Kind::kKeep);
}

TEST(GreedyBaseline, LowBatteryRobotGoesToTheNearestFreeStationAndChargesTo60) {
  Situation s(paper_with_robots({{1.0, 0.5, 0.0}, {-1.0, 0.5, 0.0}}));
  s.world.robots.energy_pct[0] = 29.0;
  GreedyBaseline policy(s.scenario);
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(commands[0].station, StationId{1});  // (1.3, 0.8) is nearer than (-1.3, 0.8)
  EXPECT_EQ(commands[0].charge_to_pct, 60.0);
  EXPECT_EQ(commands[1].kind, Command::Kind::kFetch);
}

TEST(GreedyBaseline, WithNoFreeStationALowRobotWaitsInPlaceThenGoesWhenOneFrees) {
  Situation s(paper_with_robots({{1.3, 0.8, 0.0}, {-1.3, 0.8, 0.0}, {0.0, 0.4, 0.0}}));
  for (auto& e : s.world.robots.energy_pct) e = 25.0;
  GreedyBaseline policy(s.scenario);
  auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[0].station, StationId{1});
  EXPECT_EQ(commands[1].station, StationId{0});
  EXPECT_EQ(commands[2].kind, Command::Kind::kWaitForStation);
  EXPECT_EQ(s.world.robots.state[2], RobotState::kWaitForCharger);
  // Still both taken: robot 2 keeps waiting and takes no task.
  commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[2].kind, Command::Kind::kKeep);
  // Robot 1 finishes charging: station 0 is free and robot 2 goes.
  StepEvents events;
  resolve_arrivals(s.scenario, s.world, events);
  s.world.robots.energy_pct[1] = 60.0;
  resolve_arrivals(s.scenario, s.world, events);
  ASSERT_EQ(s.world.robots.state[1], RobotState::kIdle);
  commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[2].kind, Command::Kind::kCharge);
  EXPECT_EQ(commands[2].station, StationId{0});
}

TEST(GreedyBaseline, ARobotWithATaskDoesNotCheckItsBattery) {
  Situation s(paper_with_robots({{0.5, 0.5, 0.0}}));
  GreedyBaseline policy(s.scenario);
  s.decide_and_apply(policy);
  ASSERT_EQ(s.world.robots.state[0], RobotState::kGoToTreasure);
  s.world.robots.energy_pct[0] = 10.0;
  const auto commands = s.decide_and_apply(policy);
  EXPECT_EQ(commands[0].kind, Command::Kind::kKeep);
}

// With few available robots per free site the baseline matches from the scenario's grid over
// all sites instead of a grid over the free ones each round; its choices are still the scanning
// greedy_match()'s, ties included (robots 0 and 1 each halfway between four sites, both as close
// to site 46, which robot 0 keeps).
TEST(GreedyBaseline, FewRobotsAmongManySitesGetTheScanningMatchesChoices) {
  const std::vector<Pose> poses{{0.125, 0.125, 0.0},
                                {0.125, 0.375, 0.0},
                                {-0.625, -0.5, 0.0},
                                {1.125, 0.625, 0.0},
                                {-1.2, 0.55, 0.0}};
  ScenarioDef def = paper_with_robots(poses);
  def.sites.treasures.clear();
  for (int x = -6; x <= 6; ++x)
    for (int y = -3; y <= 3; ++y) def.sites.treasures.push_back({{0.25 * x, 0.25 * y}, 1.0});
  Situation s(def);
  s.world.treasures[45].available = false;  // one site taken: skipped by both
  GreedyBaseline policy(s.scenario);
  const auto commands = s.decide_and_apply(policy);

  std::vector<std::size_t> robots, sites;
  for (std::size_t i = 0; i < poses.size(); ++i) robots.push_back(i);
  for (std::size_t j = 0; j < def.sites.treasures.size(); ++j)
    if (j != 45) sites.push_back(j);
  const auto reference = greedy_match(robots, sites, [&](std::size_t i, std::size_t j) {
    return distance(poses[i].position(), def.sites.treasures[j].position_m);
  });
  ASSERT_EQ(reference.size(), poses.size());
  for (const auto& [i, j] : reference) {
    EXPECT_EQ(commands[i].kind, Command::Kind::kFetch) << "robot " << i;
    EXPECT_EQ(commands[i].treasure, TreasureId{j}) << "robot " << i;
  }
}

TEST(GreedyMatch, StopsWhenSitesRunOut) {
  const auto matches = greedy_match(
      {0, 1, 2}, {0}, [](std::size_t r, std::size_t) { return static_cast<double>(3 - r); });
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0], (std::pair<std::size_t, std::size_t>{2, 0}));
}

}  // namespace
}  // namespace endure

namespace endure {
namespace {

// The grid-backed matching must return exactly the scanning one's pairs, in the same order,
// including ties (integer lattice points make equal distances common).
TEST(GreedyMatchNearest, EqualsTheScanningMatchIncludingTies) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> coord(-6, 6);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec2> robot_at, site_at;
    std::vector<std::size_t> robots, sites;
    const int robot_count = 1 + trial % 13, site_count = 1 + (trial * 7) % 17;
    for (int i = 0; i < robot_count; ++i) {
      robot_at.push_back({static_cast<double>(coord(rng)), static_cast<double>(coord(rng))});
      robots.push_back(static_cast<std::size_t>(i));
    }
    for (int s = 0; s < site_count; ++s) {
      site_at.push_back({static_cast<double>(coord(rng)) * 0.5, static_cast<double>(coord(rng))});
      if (s % 3 != 1) sites.push_back(static_cast<std::size_t>(s));  // some sites taken
    }
    const auto cost = [&](std::size_t i, std::size_t s) {
      return distance(robot_at[i], site_at[s]);
    };
    const auto scanned = greedy_match(robots, sites, cost);
    const auto gridded = greedy_match_nearest(
        robots, sites, cost, [&](std::size_t i) { return robot_at[i]; },
        [&](std::size_t s) { return site_at[s]; });
    ASSERT_EQ(scanned, gridded) << "trial " << trial;
  }
}

}  // namespace
}  // namespace endure
