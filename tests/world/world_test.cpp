#include <gtest/gtest.h>

#include <cmath>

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

TEST(World, WaitingSlotsAndParkingSpotsKeepClearOfObstacles) {
  // A small disc on station 0's second waiting slot: a robot sent there stopped at the disc's
  // clearance and never joined the queue.
  ScenarioDef def = paper_scenario_def();
  const Vec2 pad = def.sites.stations[0].position_m;
  const Scenario plain = make_scenario(def);
  const Vec2 covered = queue_slot_position(plain, StationId{0}, 1);
  def.obstacles.discs.push_back({covered, 0.02});
  const Scenario scenario = make_scenario(def);
  const double keep_m = def.obstacles.clearance_m + kSpotObstacleMarginM;
  std::vector<Vec2> spots;
  for (std::size_t k = 0; k < 6; ++k) {
    for (const Vec2 p : {queue_slot_position(scenario, StationId{0}, k),
                         park_position(scenario, StationId{0}, k)}) {
      EXPECT_GE(distance(p, covered), 0.02 + keep_m) << "spot " << k;
      for (const Vec2 q : spots) EXPECT_GT(distance(p, q), 0.0) << "spot " << k << " repeats";
      spots.push_back(p);
    }
  }
  // The first slot was clear and stays where it was; without obstacles nothing moves.
  EXPECT_EQ(queue_slot_position(scenario, StationId{0}, 0),
            queue_slot_position(plain, StationId{0}, 0));
  EXPECT_GT(distance(queue_slot_position(scenario, StationId{0}, 1), pad), 0.0);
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

TEST(World, PlacementTilesDealRobotsToTilesInIndexOrder) {
  // The scaled paper scene: 4 x 3 copies of the 3.2 x 2 m arena, 5 robots per tile on average.
  const ScenarioDef def = scaled_paper_scenario_def(57);
  ASSERT_EQ(def.robots.placement_tiles_x, 4);
  ASSERT_EQ(def.robots.placement_tiles_y, 3);
  const WorldState w = make_world(make_scenario(def), 3);
  const std::size_t n = w.robots.size();
  const auto tile_of = [&](Vec2 p) {
    const auto tx = static_cast<std::size_t>(std::floor((p.x - def.arena.x_min_m) / 3.2));
    const auto ty = static_cast<std::size_t>(std::floor((p.y - def.arena.y_min_m) / 2.0));
    return ty * 4 + tx;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = w.robots.pose[i].position();
    const std::size_t tile = tile_of(p);
    // Tile t holds robots t * n / 12 .. (t + 1) * n / 12 - 1, inside the paper's 2.5 x 1.5 box.
    EXPECT_GE(i, tile * n / 12) << "robot " << i;
    EXPECT_LT(i, (tile + 1) * n / 12) << "robot " << i;
    const double x_in = p.x - def.arena.x_min_m - 3.2 * static_cast<double>(tile % 4);
    const double y_in = p.y - def.arena.y_min_m - 2.0 * static_cast<double>(tile / 4);
    EXPECT_GE(x_in, 0.35);
    EXPECT_LE(x_in, 3.2 - 0.35);
    EXPECT_GE(y_in, 0.25);
    EXPECT_LE(y_in, 2.0 - 0.25);
    for (std::size_t j = i + 1; j < n; ++j)
      EXPECT_GE(distance(p, w.robots.pose[j].position()), def.robots.min_spacing_m);
  }
  // Without tiles the same team spreads over the whole arena in no order.
  ScenarioDef whole = def;
  whole.robots.placement_tiles_x = whole.robots.placement_tiles_y = 0;
  const WorldState u = make_world(make_scenario(whole), 3);
  std::size_t in_dealt_tile = 0;
  for (std::size_t i = 0; i < n; ++i)
    in_dealt_tile += tile_of(u.robots.pose[i].position()) == i * 12 / n ? 1 : 0;
  EXPECT_LT(in_dealt_tile, n / 3);
}

TEST(World, APlacementThatFailsNamesTheScenarioFileAndKey) {
  // An obstacle over the whole placement box, the sites outside it: validation passes, but no
  // robot can be placed.
  ScenarioDef def = paper_scenario_def();
  def.obstacles.polygons = {{{{-1.3, -0.8}, {1.3, -0.8}, {1.3, 0.8}, {-1.3, 0.8}}}};
  def.sites.treasures = {{{1.5, 0.9}, 1.0, 0.0}};
  def.sites.bins = {{{-1.5, 0.9}}};
  def.sites.stations = {{{1.5, -0.9}}};
  const Scenario scenario = make_scenario(def, "blocked.toml");
  try {
    make_world(scenario, 1);
    FAIL() << "placed robots inside an obstacle";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].file, "blocked.toml");
    EXPECT_EQ(e.problems()[0].key, "robots.count");
    EXPECT_NE(e.problems()[0].message.find("cannot place 5 robots"), std::string::npos);
  }
}

TEST(World, RandomPlacementKeepsTheSpacingFromEveryRobot) {
  // The placement compares a candidate with nearby robots only; the poses must be those of
  // comparing it with every robot: at least the spacing from all, and a team that fills the
  // arena about as densely as rejection sampling allows.
  ScenarioDef def = paper_scenario_def();
  def.robots.count = 40;
  def.robots.min_spacing_m = 0.15;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const WorldState w = make_world(make_scenario(def), seed);
    for (std::size_t i = 0; i < w.robots.size(); ++i)
      for (std::size_t j = i + 1; j < w.robots.size(); ++j)
        ASSERT_GE(distance(w.robots.pose[i].position(), w.robots.pose[j].position()), 0.15)
            << "seed " << seed << ", robots " << i << " and " << j;
  }
}

}  // namespace
}  // namespace endure
