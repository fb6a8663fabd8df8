#include "endure/energy/energy.hpp"

#include <gtest/gtest.h>

#include "endure/metrics/run.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/sim/simulation.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;
using test::Situation;

TEST(Energy, DrainIsAlphaPlusBetaDistancePlusGammaWhileCarrying) {
  Situation s(paper_with_robots({{0.0, 0.5, 0.0}, {0.5, 0.5, 0.0}}));
  s.world.robots.carrying[1] = TreasureId{0};
  const std::vector<Pose> before = s.world.robots.pose;
  s.world.robots.pose[0].x += 0.005;  // 5 mm this iteration
  s.world.robots.pose[1].y -= 0.003;
  std::vector<double> distance_m(2, 0.0);
  StepEvents events;
  apply_energy(s.scenario, s.world, before, distance_m, events);
  EXPECT_NEAR(s.world.robots.energy_pct[0], 100.0 - (0.01 + 0.2 * 0.005), 1e-12);
  EXPECT_NEAR(s.world.robots.energy_pct[1], 100.0 - (0.01 + 0.2 * 0.003 + 0.01), 1e-12);
  EXPECT_NEAR(distance_m[0], 0.005, 1e-15);
  EXPECT_NEAR(distance_m[1], 0.003, 1e-15);
}

TEST(Energy, ChargingGainsDeltaWhileTheDrainStillApplies) {
  Situation s(paper_with_robots({{-1.3, 0.8, 0.0}}));
  s.world.robots.energy_pct[0] = 50.0;
  s.world.robots.state[0] = RobotState::kCharging;
  std::vector<double> distance_m(1, 0.0);
  StepEvents events;
  apply_energy(s.scenario, s.world, s.world.robots.pose, distance_m, events);
  EXPECT_NEAR(s.world.robots.energy_pct[0], 50.0 + 0.05 - 0.01, 1e-12);
  s.world.robots.energy_pct[0] = 99.99;
  apply_energy(s.scenario, s.world, s.world.robots.pose, distance_m, events);
  EXPECT_EQ(s.world.robots.energy_pct[0], 100.0);  // clamped to E_max
}

TEST(Energy, ARobotAtZeroIsDeadForGood) {
  Situation s(paper_with_robots({{0.0, 0.5, 0.0}}));
  s.world.robots.energy_pct[0] = 0.005;
  std::vector<double> distance_m(1, 0.0);
  StepEvents events;
  apply_energy(s.scenario, s.world, s.world.robots.pose, distance_m, events);
  EXPECT_EQ(s.world.robots.energy_pct[0], 0.0);
  EXPECT_EQ(s.world.robots.state[0], RobotState::kDead);
  ASSERT_EQ(events.deaths.size(), 1u);
  // Charging state or not, a dead robot gains nothing.
  s.world.robots.state[0] = RobotState::kCharging;
  apply_energy(s.scenario, s.world, s.world.robots.pose, distance_m, events);
  EXPECT_EQ(s.world.robots.energy_pct[0], 0.0);
}

TEST(Energy, HeterogeneousRobotsUseTheirOwnCoefficients) {
  ScenarioDef def = paper_with_robots({{0.0, 0.5, 0.0}, {0.5, 0.5, 0.0}});
  RobotOverrideDef o;
  o.robot = 1;
  o.static_drain_pct = 0.3;
  o.battery_capacity_pct = 50.0;
  o.initial_energy_pct = 50.0;
  def.robots.overrides.push_back(o);
  Situation s(def);
  std::vector<double> distance_m(2, 0.0);
  StepEvents events;
  apply_energy(s.scenario, s.world, s.world.robots.pose, distance_m, events);
  EXPECT_NEAR(s.world.robots.energy_pct[0], 99.99, 1e-12);
  EXPECT_NEAR(s.world.robots.energy_pct[1], 49.7, 1e-12);
}

// The cruise speed is the profile's velocity limit capped by each robot's own max speed, per
// robot where some robot has overrides, for both profiles.
TEST(Energy, CruiseSpeedIsTheProfileLimitCappedByTheRobotsMaxSpeed) {
  for (const char* name : {"v1", "v2"}) {
    ScenarioDef def = paper_with_robots({{0.0, 0.5, 0.0}, {0.5, 0.5, 0.0}});
    def.robotarium_profile = name;
    def.robots.params.max_speed_mps = 0.2;
    RobotOverrideDef o;
    o.robot = 1;
    o.max_speed_mps = 0.05;
    def.robots.overrides.push_back(o);
    const Scenario scenario = make_scenario(def);
    const double limit_mps = robotarium_profile(name).si_velocity_limit_mps;
    EXPECT_EQ(cruise_speed_mps(scenario, 0), std::min(limit_mps, 0.2)) << name;
    EXPECT_EQ(cruise_speed_mps(scenario, 1), 0.05) << name;
  }
}

// Over a whole run, the energy every robot lost equals what the model charges for the
// distance it travelled, the iterations it was alive and carrying, minus what it charged.
TEST(Energy, AccountingOverARunAddsUp) {
  ScenarioDef def = paper_scenario_def();
  def.policy.name = "greedy";
  const Scenario scenario = make_scenario(def);
  Simulation sim(scenario, "greedy", 3);
  const std::size_t n = scenario.robot_count();
  std::vector<double> expected(n);
  for (std::size_t i = 0; i < n; ++i) expected[i] = sim.world().robots.energy_pct[i];
  std::vector<double> last_distance(n, 0.0);
  for (int k = 0; k < 3000; ++k) {
    std::vector<RobotState> state_before = sim.world().robots.state;
    std::vector<std::uint8_t> carrying_before(n);
    for (std::size_t i = 0; i < n; ++i) carrying_before[i] = sim.world().robots.carrying[i].valid();
    sim.step();
    for (std::size_t i = 0; i < n; ++i) {
      if (state_before[i] == RobotState::kDead) continue;
      const double d = sim.distance_m()[i] - last_distance[i];
      last_distance[i] = sim.distance_m()[i];
      expected[i] -= 0.01 + 0.2 * d + (carrying_before[i] ? 0.01 : 0.0);
      if (state_before[i] == RobotState::kCharging) expected[i] += 0.05;
      if (expected[i] > 100.0) expected[i] = 100.0;
      if (expected[i] < 0.0) expected[i] = 0.0;
      ASSERT_NEAR(sim.world().robots.energy_pct[i], expected[i], 1e-9)
          << "robot " << i << " at " << k;
    }
  }
}

}  // namespace
}  // namespace endure
