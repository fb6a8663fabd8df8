#include <gtest/gtest.h>

#include "endure/world/transitions.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;
using test::Situation;

Command fetch(std::size_t j) {
  return Command::fetch(TreasureId{j});
}
Command charge(std::size_t s, double to) {
  return Command::charge(StationId{s}, to);
}

TEST(World, PickUpThenDeliverCountsTheTreasureValue) {
  // Robot 0 sits on treasure 3 (value 9 at (0.8, 0)).
  Situation s(paper_with_robots({{0.8, 0.0, 0.0}}));
  StepEvents events;
  apply_commands(s.scenario, s.world, std::vector<Command>{fetch(3)});
  EXPECT_EQ(s.world.robots.state[0], RobotState::kGoToTreasure);
  resolve_arrivals(s.scenario, s.world, events);
  ASSERT_EQ(events.pickups.size(), 1u);
  EXPECT_EQ(s.world.robots.state[0], RobotState::kGoToBin);
  EXPECT_EQ(s.world.robots.carried_value[0], 9.0);
  // Nearest bin to (0.8, 0) is (-0.5, -0.7), bin 4.
  EXPECT_EQ(s.world.robots.bin[0], BinId{4});
  s.world.robots.pose[0] = {-0.5, -0.7, 0.0};
  events.clear();
  resolve_arrivals(s.scenario, s.world, events);
  ASSERT_EQ(events.deliveries.size(), 1u);
  EXPECT_EQ(events.deliveries[0].value, 9.0);
  EXPECT_EQ(s.world.treasures_delivered, 1);
  EXPECT_EQ(s.world.treasure_value_delivered, 9.0);
  EXPECT_EQ(s.world.robots.state[0], RobotState::kIdle);
}

TEST(World, TreasureSiteRespawnsAfterItsDelay) {
  ScenarioDef def = paper_with_robots({{0.8, 0.0, 0.0}, {0.8, 0.05, 0.0}});
  def.sites.treasures[3].respawn_s = 0.033 * 10;
  Situation s(def);
  StepEvents events;
  apply_commands(s.scenario, s.world, std::vector<Command>{fetch(3), fetch(3)});
  resolve_arrivals(s.scenario, s.world, events);
  // Only one treasure was there: the second robot waits for the respawn.
  EXPECT_EQ(events.pickups.size(), 1u);
  EXPECT_FALSE(s.world.treasures[3].available);
  for (int k = 0; k < 9; ++k) {
    ++s.world.iteration;
    events.clear();
    resolve_arrivals(s.scenario, s.world, events);
    EXPECT_TRUE(events.pickups.empty()) << k;
  }
  ++s.world.iteration;
  events.clear();
  resolve_arrivals(s.scenario, s.world, events);
  EXPECT_EQ(events.pickups.size(), 1u);
}

TEST(World, StationServesOneRobotAtATimeAndQueuesTheRest) {
  // Station 0 is at (-1.3, 0.8). Robot 0 on the pad, robot 1 arriving near it, robot 2 too.
  Situation s(paper_with_robots({{-1.3, 0.8, 0.0}, {-1.1, 0.6, 0.0}, {-1.0, 0.5, 0.0}}));
  for (auto& e : s.world.robots.energy_pct) e = 30.0;
  StepEvents events;
  apply_commands(s.scenario, s.world,
                 std::vector<Command>{charge(0, 31.0), charge(0, 90.0), charge(0, 90.0)});
  resolve_arrivals(s.scenario, s.world, events);
  EXPECT_EQ(s.world.robots.state[0], RobotState::kCharging);
  EXPECT_EQ(s.world.robots.state[1], RobotState::kWaitForCharger);
  EXPECT_EQ(s.world.robots.state[2], RobotState::kWaitForCharger);
  EXPECT_EQ(s.world.stations[0].queue, (std::vector<RobotId>{RobotId{1}, RobotId{2}}));
  EXPECT_EQ(free_stations(s.world), (std::vector<std::uint8_t>{0, 1}));
  // Robot 0 reaches its target: robot 1 (first in the queue) is called to the pad.
  s.world.robots.energy_pct[0] = 31.0;
  events.clear();
  resolve_arrivals(s.scenario, s.world, events);
  EXPECT_EQ(events.charge_ends.size(), 1u);
  EXPECT_EQ(s.world.robots.state[0], RobotState::kIdle);
  EXPECT_EQ(s.world.stations[0].occupant, RobotId{1});
  EXPECT_EQ(s.world.robots.state[1], RobotState::kGoToCharger);
  EXPECT_EQ(s.world.stations[0].queue, (std::vector<RobotId>{RobotId{2}}));
  // Its target is the pad; robot 2 moves up to the first waiting slot.
  EXPECT_EQ(robot_target(s.scenario, s.world, 1), (Vec2{-1.3, 0.8}));
  EXPECT_EQ(robot_target(s.scenario, s.world, 2), queue_slot_position(s.scenario, StationId{0}, 0));
}

TEST(World, DeadRobotFreesItsStationAndDropsItsLoad) {
  Situation s(paper_with_robots({{-1.3, 0.8, 0.0}, {-1.1, 0.6, 0.0}}));
  StepEvents events;
  apply_commands(s.scenario, s.world, std::vector<Command>{charge(0, 90.0), charge(0, 90.0)});
  resolve_arrivals(s.scenario, s.world, events);
  ASSERT_EQ(s.world.stations[0].occupant, RobotId{0});
  kill_robot(s.world, 0, events);
  EXPECT_EQ(s.world.robots.state[0], RobotState::kDead);
  EXPECT_EQ(s.world.stations[0].occupant, RobotId{1});
  EXPECT_TRUE(s.world.stations[0].queue.empty());
  ASSERT_EQ(events.deaths.size(), 1u);
  // A dead robot ignores commands.
  apply_commands(s.scenario, s.world, std::vector<Command>{fetch(0), Command{}});
  EXPECT_EQ(s.world.robots.state[0], RobotState::kDead);
}

TEST(World, RandomInitialPosesAreSpacedAndSeeded) {
  ScenarioDef def = paper_scenario_def();
  def.robots.count = 20;
  const Scenario scenario = make_scenario(def);
  const WorldState a = make_world(scenario, 7);
  const WorldState b = make_world(scenario, 7);
  const WorldState c = make_world(scenario, 8);
  EXPECT_EQ(a.robots.pose, b.robots.pose);
  EXPECT_NE(a.robots.pose, c.robots.pose);
  for (std::size_t i = 0; i < a.robots.size(); ++i)
    for (std::size_t j = i + 1; j < a.robots.size(); ++j)
      EXPECT_GE(distance(a.robots.pose[i].position(), a.robots.pose[j].position()), 0.2);
}

}  // namespace
}  // namespace endure
