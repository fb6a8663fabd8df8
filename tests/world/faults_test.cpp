// Fault injection in the world (world/faults.hpp): the schedule a scenario's faults section
// gives, and what apply_faults() does to robots and stations.
#include <gtest/gtest.h>

#include "endure/world/faults.hpp"
#include "endure/world/invariants.hpp"
#include "endure/world/transitions.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;
using test::Situation;

ScenarioDef five_robots() {
  return paper_with_robots(
      {{-1.0, 0.5, 0.0}, {-0.5, 0.5, 0.0}, {0.6, -0.2, 0.0}, {1.0, 0.5, 0.0}, {1.0, -0.5, 0.0}});
}

TEST(FaultSchedule, NoFaultsMeansNobodyEverFails) {
  const Scenario scenario = make_scenario(five_robots());
  const FaultSchedule schedule = make_fault_schedule(scenario, 1);
  ASSERT_EQ(schedule.failure_iteration.size(), 5u);
  for (std::int64_t at : schedule.failure_iteration) EXPECT_EQ(at, kNeverIteration);
  EXPECT_TRUE(schedule.outages.empty());
}

TEST(FaultSchedule, TimesBecomeTheFirstIterationStartingAtOrAfterThem) {
  ScenarioDef def = five_robots();
  def.dt_s = 0.5;
  def.faults.robot_failures = {{2, 3.0}, {4, 3.2}};
  def.faults.station_outages = {{1, 1.0, 2.25}};
  const FaultSchedule schedule = make_fault_schedule(make_scenario(def), 1);
  EXPECT_EQ(schedule.failure_iteration[2], 6);
  EXPECT_EQ(schedule.failure_iteration[4], 7);
  EXPECT_EQ(schedule.failure_iteration[0], kNeverIteration);
  ASSERT_EQ(schedule.outages.size(), 1u);
  EXPECT_EQ(schedule.outages[0].station, StationId{std::size_t{1}});
  EXPECT_EQ(schedule.outages[0].from_iteration, 2);
  EXPECT_EQ(schedule.outages[0].until_iteration, 5);
}

TEST(FaultSchedule, RandomFailuresAreSeededAndComeEarlierAtAHigherRate) {
  ScenarioDef def = five_robots();
  def.faults.robot_failure_rate_per_s = 0.01;
  const Scenario slow = make_scenario(def);
  def.faults.robot_failure_rate_per_s = 0.05;
  const Scenario fast = make_scenario(def);
  EXPECT_EQ(make_fault_schedule(slow, 3).failure_iteration,
            make_fault_schedule(slow, 3).failure_iteration);
  EXPECT_NE(make_fault_schedule(slow, 3).failure_iteration,
            make_fault_schedule(slow, 4).failure_iteration);
  const auto a = make_fault_schedule(slow, 3).failure_iteration;
  const auto b = make_fault_schedule(fast, 3).failure_iteration;
  double mean_s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT(b[i], a[i]) << "robot " << i;  // the same draw, five times the rate
    EXPECT_NEAR(static_cast<double>(b[i]), static_cast<double>(a[i]) / 5.0, 1.0);
    mean_s += static_cast<double>(a[i]) * def.dt_s / 5.0;
  }
  EXPECT_GT(mean_s, 0.0);
  // An explicit failure earlier than the drawn one wins.
  def.faults.robot_failures = {{1, 0.0}};
  EXPECT_EQ(make_fault_schedule(make_scenario(def), 3).failure_iteration[1], 0);
}

TEST(ApplyFaults, AFailedRobotDiesAndFreesItsClaimAsAnEnergyDeathWould) {
  ScenarioDef def = five_robots();
  def.faults.robot_failures = {{1, 1.0}};
  Situation s(def);
  const FaultSchedule schedule = make_fault_schedule(s.scenario, 1);
  apply_commands(s.scenario, s.world,
                 std::vector<Command>{Command{}, Command::fetch(TreasureId{std::size_t{1}}),
                                      Command{}, Command{}, Command{}});
  ASSERT_EQ(claimants_of(s.world, TreasureId{std::size_t{1}}), std::vector<RobotId>{RobotId{1}});
  StepEvents events;
  s.world.iteration = schedule.failure_iteration[1] - 1;
  apply_faults(schedule, s.world, events);
  EXPECT_TRUE(events.failures.empty());
  EXPECT_EQ(s.world.robots.alive[1], 1);
  s.world.iteration = schedule.failure_iteration[1];
  apply_faults(schedule, s.world, events);
  EXPECT_EQ(events.failures, std::vector<RobotId>{RobotId{1}});
  EXPECT_EQ(events.deaths, std::vector<RobotId>{RobotId{1}});
  EXPECT_EQ(s.world.robots.state[1], RobotState::kDead);
  EXPECT_TRUE(claimants_of(s.world, TreasureId{std::size_t{1}}).empty());
  EXPECT_TRUE(check_invariants(s.scenario, s.world).empty());
  // A robot dies once.
  events.clear();
  apply_faults(schedule, s.world, events);
  EXPECT_TRUE(events.failures.empty());
}

TEST(ApplyFaults, AStationOutOfServiceSendsEveryRobotAwayUntilItIsBack) {
  // Station 0 at (-1.3, 0.8): robot 0 charging on its pad, robot 1 queued, robot 2 heading to it
  // from afar; robot 3 charges at station 1, which stays in service.
  ScenarioDef def =
      paper_with_robots({{-1.3, 0.8, 0.0}, {-1.1, 0.6, 0.0}, {0.5, -0.5, 0.0}, {1.3, 0.8, 0.0}});
  def.faults.station_outages = {{0, 1.0, 2.0}};
  Situation s(def);
  for (auto& e : s.world.robots.energy_pct) e = 40.0;
  const FaultSchedule schedule = make_fault_schedule(s.scenario, 1);
  StepEvents events;
  const auto charge = [](std::size_t st) { return Command::charge(StationId{st}, 90.0); };
  apply_commands(s.scenario, s.world,
                 std::vector<Command>{charge(0), charge(0), charge(0), charge(1)});
  resolve_arrivals(s.scenario, s.world, events);
  ASSERT_EQ(s.world.robots.state[0], RobotState::kCharging);
  ASSERT_EQ(s.world.robots.state[1], RobotState::kWaitForCharger);
  ASSERT_EQ(s.world.robots.state[2], RobotState::kGoToCharger);
  ASSERT_EQ(s.world.robots.state[3], RobotState::kCharging);

  s.world.iteration = schedule.outages[0].from_iteration;
  apply_faults(schedule, s.world, events);
  EXPECT_FALSE(s.world.stations[0].in_service);
  EXPECT_TRUE(s.world.stations[1].in_service);
  for (std::size_t i : {0, 1, 2}) {
    EXPECT_EQ(s.world.robots.task[i].kind, Task::Kind::kNone) << i;
    EXPECT_EQ(s.world.robots.state[i], RobotState::kIdle) << i;
  }
  EXPECT_FALSE(s.world.stations[0].occupant.valid());
  EXPECT_TRUE(s.world.stations[0].queue.empty());
  EXPECT_EQ(s.world.robots.state[3], RobotState::kCharging);
  EXPECT_TRUE(check_invariants(s.scenario, s.world).empty());
  // While out it takes nobody, even a robot on its pad.
  apply_commands(s.scenario, s.world,
                 std::vector<Command>{charge(0), Command{}, Command{}, Command{}});
  resolve_arrivals(s.scenario, s.world, events);
  EXPECT_NE(s.world.robots.state[0], RobotState::kCharging);
  EXPECT_FALSE(s.world.stations[0].occupant.valid());
  // Back in service at until_s: it serves again.
  s.world.iteration = schedule.outages[0].until_iteration;
  apply_faults(schedule, s.world, events);
  EXPECT_TRUE(s.world.stations[0].in_service);
  apply_commands(s.scenario, s.world,
                 std::vector<Command>{charge(0), Command{}, Command{}, Command{}});
  resolve_arrivals(s.scenario, s.world, events);
  EXPECT_EQ(s.world.robots.state[0], RobotState::kCharging);
}

}  // namespace
}  // namespace endure
