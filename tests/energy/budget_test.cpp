#include "endure/energy/budget.hpp"

#include <gtest/gtest.h>

#include <string>

#include "endure/io/scenario_toml.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {
namespace {

// One station, one treasure and one bin on the x axis, 1 m apart: station (-1, 0), treasure
// (0, 0), bin (1, 0). alpha 0.012, beta 0.2, gamma 0.01, delta 0.05 per iteration of 0.033 s;
// cruise speed 0.15 m/s (the v1 SI limit), top speed 0.2 m/s (the wheel limit).
ScenarioDef line_scene(std::int64_t robots, std::int64_t stations = 1) {
  ScenarioDef def = paper_scenario_def();
  def.robots.count = robots;
  def.robots.params.static_drain_pct = 0.012;
  def.robots.params.move_drain_pct_per_m = 0.2;
  def.robots.params.carry_drain_pct = 0.01;
  def.robots.params.charge_pct = 0.05;
  def.sites.treasures = {{{0.0, 0.0}, 3.0}};
  def.sites.bins = {{{1.0, 0.0}}};
  def.sites.stations = {{{-1.0, 0.0}}};
  if (stations == 2) def.sites.stations.push_back({{-1.0, 0.5}});
  return def;
}

EnergyBudget analyze(const ScenarioDef& def) {
  const Scenario scenario = make_scenario(def);
  const PathPlanner planner(def.arena, def.obstacles);
  return analyze_energy_budget(scenario, planner);
}

TEST(EnergyBudget, DrainsAndTheCheapestCycleByHand) {
  const EnergyBudget b = analyze(line_scene(1));
  ASSERT_EQ(b.robots.size(), 1u);
  const RobotBudget& r = b.robots[0];
  EXPECT_NEAR(r.idle_drain_pct_per_s, 0.012 / 0.033, 1e-12);
  EXPECT_NEAR(r.moving_drain_pct_per_s, 0.012 / 0.033 + 0.2 * 0.15, 1e-12);
  EXPECT_NEAR(r.carrying_drain_pct_per_s, 0.022 / 0.033 + 0.2 * 0.15, 1e-12);
  EXPECT_NEAR(r.charge_net_pct_per_s, 0.038 / 0.033, 1e-12);
  // 0.00495 m per iteration: out 1 m (202.02 it), carry 1 m, back 2 m (404.04 it).
  // 0.012 * 808.08 + 0.01 * 202.02 + 0.2 * 4 = 9.697 + 2.020 + 0.8 = 12.517.
  EXPECT_NEAR(r.cycle_energy_pct, 12.517, 1e-3);
  EXPECT_NEAR(r.cycle_s, 4.0 / 0.15, 1e-9);
  EXPECT_EQ(r.cycle_treasure, 0);
  EXPECT_EQ(r.cycle_station, 0);
  EXPECT_TRUE(r.cycle_fits_battery);
  EXPECT_NEAR(r.idle_station_share, 0.24, 1e-12);
  // The bin is 2 m from the station: 0.012 * 404.04 + 0.4 = 5.248%, under E_min = 20%.
  EXPECT_EQ(r.worst_station_leg_from, "sites.bins[0]");
  EXPECT_NEAR(r.worst_station_leg_pct, 5.248, 1e-3);
  EXPECT_TRUE(r.reaches_station_at_min_energy);
}

TEST(EnergyBudget, StationsSustainAsManyRobotsAsTheirSupplyCoversIdleDrain) {
  // Each idle robot needs alpha / delta = 0.24 of a station: 4 fit one (0.96), 5 do not (1.2).
  EXPECT_EQ(analyze(line_scene(5)).sustainable_robots, 4);
  EXPECT_TRUE(analyze(line_scene(4)).feasible);
  EXPECT_FALSE(analyze(line_scene(5)).feasible);
  // Two stations: 8 (1.92) but not 9 (2.16).
  EXPECT_EQ(analyze(line_scene(12, 2)).sustainable_robots, 8);
  EXPECT_TRUE(analyze(line_scene(8, 2)).feasible);
}

TEST(EnergyBudget, WorkingWithoutPauseNeedsMoreOfAStationThanIdling) {
  const EnergyBudget b = analyze(line_scene(4));
  EXPECT_GT(b.robots[0].working_station_share, b.robots[0].idle_station_share);
  EXPECT_LT(b.full_work_robots, b.sustainable_robots);
}

TEST(EnergyBudget, DeliveryBoundsByHand) {
  ScenarioDef def = line_scene(1);
  def.iterations = 10000;
  const EnergyBudget b = analyze(def);
  // Per delivery at 0.2 m/s (0.0066 m per iteration): carry and approach 1 m less two arrival
  // radii, 0.8 m each, 121.21 iterations each. Time: 242.42 iterations; energy:
  // 0.022 * 121.21 + 0.012 * 121.21 + 0.2 * 1.6 = 4.4412%.
  // From time: 10000 / 242.42 + 1 (the first trip's approach is free) = 42.25.
  EXPECT_NEAR(b.treasure_bound.from_time, 42.25, 1e-2);
  // From energy: (100 + (0.05 - 0.012) * 10000) / 4.4412 + 1 = 109.08.
  EXPECT_NEAR(b.treasure_bound.from_energy, 109.08, 1e-2);
  EXPECT_EQ(b.treasure_bound.binding, "time");
  // Coupled: charging C iterations, min(0.22516 (100 + 0.038 C), 0.004125 (10000 - C)) is
  // largest at C = 1477.3: 35.16, plus 1.
  EXPECT_NEAR(b.treasure_bound.bound, 36.16, 1e-2);
  EXPECT_NEAR(b.value_bound.bound, 3.0 * 36.16, 3e-2);
}

TEST(EnergyBudget, RespawnDelaysCapEachSite) {
  ScenarioDef def = line_scene(1);
  def.iterations = 10000;  // 330 s
  def.sites.treasures[0].respawn_s = 100.0;
  EXPECT_NEAR(analyze(def).treasure_bound.bound, 4.0, 1e-12);  // at 0, 100, 200, 300 s
}

TEST(EnergyBudget, AWallOnTheWayLengthensTheCycle) {
  const double open = analyze(line_scene(1)).robots[0].cycle_energy_pct;
  ScenarioDef def = line_scene(1);
  def.obstacles.polygons = {{{{0.4, -0.6}, {0.6, -0.6}, {0.6, 0.6}, {0.4, 0.6}}}};
  EXPECT_GT(analyze(def).robots[0].cycle_energy_pct, open + 0.1);
}

TEST(EnergyBudget, ThePaperScenarioIsFeasibleAndItsLiteralReadingIsNot) {
  const EnergyBudget paper = analyze(paper_scenario_def());
  EXPECT_TRUE(paper.feasible);
  EXPECT_EQ(paper.sustainable_robots, 5);
  const EnergyBudget literal =
      analyze(load_scenario_file(std::string(ENDURE_SOURCE_DIR) + "/scenarios/paper-literal.toml"));
  EXPECT_FALSE(literal.feasible);
  for (const RobotBudget& r : literal.robots) EXPECT_FALSE(r.cycle_fits_battery);
}

}  // namespace
}  // namespace endure
