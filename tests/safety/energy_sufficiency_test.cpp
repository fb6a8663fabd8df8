#include "endure/safety/energy_sufficiency.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "endure/core/rng.hpp"
#include "endure/energy/energy.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;
using test::Situation;

// The paper scenario's stations: 0 at (-1.3, 0.8), 1 at (1.3, 0.8).
constexpr StationId kWest{0};
constexpr StationId kEast{1};

Task charge_task(StationId s, double to_pct) {
  return Task{Task::Kind::kCharge, TreasureId{}, s, to_pct};
}

// Energy that leaves robot i at `p` exactly `slack_pct` toward station s with no wait.
double energy_for_slack(const Situation& s, std::size_t i, Vec2 p, StationId station,
                        double slack_pct) {
  return slack_pct - station_slack_pct(s.scenario, s.planner, i, p, 0.0, station, 0.0);
}

std::vector<Command> filtered(Situation& s, std::vector<Command> commands) {
  EnergySufficiencyFilter filter;
  filter.filter(s.scenario, s.planner, s.world, commands);
  return commands;
}

TEST(EnergySufficiency, MarginIsTwiceTheWorstOneIterationFallOfTheSlack) {
  const Situation s(paper_with_robots({{0.0, 0.0, 0.0}}));
  const RobotParamsDef& p = s.scenario.robot(0);
  const double dt = s.scenario.def().dt_s;
  const double step_m = p.max_speed_mps * dt;
  const double per_m =
      p.move_drain_pct_per_m + p.static_drain_pct / (cruise_speed_mps(s.scenario, 0) * dt);
  const double expected = 2.0 * (p.static_drain_pct + p.carry_drain_pct +
                                 p.move_drain_pct_per_m * step_m + per_m * step_m);
  EXPECT_DOUBLE_EQ(sufficiency_margin_pct(s.scenario, 0), expected);
  EXPECT_GT(expected, 0.0);
}

TEST(EnergySufficiency, SlackIsEnergyLessReserveWayAndWait) {
  const Situation s(paper_with_robots({{1.0, 0.8, 0.0}}));
  const RobotParamsDef& p = s.scenario.robot(0);
  const double way_pct =
      travel_energy_pct(p, 0.3, cruise_speed_mps(s.scenario, 0), s.scenario.def().dt_s, false);
  EXPECT_NEAR(station_slack_pct(s.scenario, s.planner, 0, {1.0, 0.8}, 60.0, kEast, 100.0),
              60.0 - s.scenario.def().policy.min_energy_pct - way_pct - 100.0 * p.static_drain_pct,
              1e-9);
}

TEST(EnergySufficiency, ATaskWithEnoughSlackPasses) {
  Situation s(paper_with_robots({{1.0, 0.8, 0.0}}));
  s.world.robots.energy_pct[0] = 50.0;
  const auto out = filtered(s, {Command::fetch(TreasureId{0})});
  EXPECT_EQ(out[0].kind, Command::Kind::kFetch);
}

TEST(EnergySufficiency, BelowTheMarginTheTaskBecomesACharge) {
  Situation s(paper_with_robots({{1.0, 0.8, 0.0}}));
  const double margin = sufficiency_margin_pct(s.scenario, 0);
  s.world.robots.energy_pct[0] = energy_for_slack(s, 0, {1.0, 0.8}, kEast, margin / 2.0);
  auto out = filtered(s, {Command::fetch(TreasureId{0})});
  ASSERT_EQ(out[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(out[0].station, kEast);
  EXPECT_EQ(out[0].charge_to_pct, s.scenario.robot(0).battery_capacity_pct);
  // Just above the margin it is left alone: the layer acts only when needed.
  s.world.robots.energy_pct[0] = energy_for_slack(s, 0, {1.0, 0.8}, kEast, margin * 1.01);
  out = filtered(s, {Command::fetch(TreasureId{0})});
  EXPECT_EQ(out[0].kind, Command::Kind::kFetch);
  // A keep (carry on with the task it has) is overridden the same way.
  s.world.robots.energy_pct[0] = energy_for_slack(s, 0, {1.0, 0.8}, kEast, margin / 2.0);
  out = filtered(s, {Command{}});
  EXPECT_EQ(out[0].kind, Command::Kind::kCharge);
}

TEST(EnergySufficiency, BookingsAtTheNearStationSendItToTheFarOne) {
  // Robot 0 at (0.3, 0.8) is 1.0 m from the east station and 1.6 m from the west one; three
  // robots booked at the east station make waiting there dearer than the longer drive.
  Situation s(
      paper_with_robots({{0.3, 0.8, 0.0}, {1.2, 0.5, 0.0}, {1.0, 0.3, 0.0}, {0.8, 0.1, 0.0}}));
  for (std::size_t k = 1; k <= 3; ++k) {
    s.world.robots.task[k] = charge_task(kEast, 100.0);
    s.world.robots.energy_pct[k] = 30.0;
  }
  s.world.robots.energy_pct[0] = energy_for_slack(s, 0, {0.3, 0.8}, kWest, 0.0);
  std::vector<double> waits;
  booked_waits(s.scenario, s.world, waits);
  ASSERT_EQ(waits.size(), 2u);
  EXPECT_EQ(waits[0], 0.0);
  EXPECT_DOUBLE_EQ(waits[1], 3.0 * booked_hold_iterations(s.scenario, 1, 70.0 / 0.04));
  const auto out = filtered(s, {Command::fetch(TreasureId{1}), Command{}, Command{}, Command{}});
  ASSERT_EQ(out[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(out[0].station, kWest);
  // Without the bookings the near station is the safer one.
  for (std::size_t k = 1; k <= 3; ++k) s.world.robots.task[k] = Task{};
  EXPECT_EQ(
      safest_station(s.scenario, s.planner, 0, {0.3, 0.8}, 30.0, std::vector<double>{0, 0}).station,
      kEast);
}

TEST(EnergySufficiency, TheBoundedSearchFindsTheReferencesStation) {
  // Many stations, random waits (some out of service), random positions and energies.
  ScenarioDef def = paper_with_robots({{0.0, 0.0, 0.0}});
  def.sites.stations.clear();
  Rng rng(5, RngPurpose::kInitialPoses);
  // Two discs, so that planned paths are longer than straight lines; stations clear of them.
  def.obstacles.discs = {{{0.5, 0.3}, 0.15}, {{-0.6, -0.2}, 0.15}};
  while (def.sites.stations.size() < 40) {
    const Vec2 q{rng.uniform(-1.5, 1.5), rng.uniform(-0.9, 0.9)};
    if (distance(q, {0.5, 0.3}) > 0.4 && distance(q, {-0.6, -0.2}) > 0.4)
      def.sites.stations.push_back(StationDef{q});
  }
  const Situation s(def);
  std::vector<double> waits(def.sites.stations.size());
  for (int trial = 0; trial < 500; ++trial) {
    for (double& w : waits)
      w = rng.uniform01() < 0.1 ? std::numeric_limits<double>::infinity()
                                : (rng.uniform01() < 0.5 ? 0.0 : rng.uniform(0.0, 2000.0));
    const Vec2 p{rng.uniform(-1.5, 1.5), rng.uniform(-0.9, 0.9)};
    if (distance(p, {0.5, 0.3}) < 0.4 || distance(p, {-0.6, -0.2}) < 0.4) continue;
    const double energy = rng.uniform(0.0, 100.0);
    const SafestStation fast = safest_station(s.scenario, s.planner, 0, p, energy, waits);
    const SafestStation plain =
        safest_station_reference(s.scenario, s.planner, 0, p, energy, waits);
    ASSERT_EQ(fast.station, plain.station) << trial;
    ASSERT_EQ(fast.slack_pct, plain.slack_pct) << trial;
  }
}

TEST(EnergySufficiency, AHoldIsCappedByTheYieldHysteresis) {
  const Situation s(paper_with_robots({{0.0, 0.0, 0.0}}));
  const double net = 0.05 - 0.01;
  const double swap =
      kSufficiencyPadClearIterations +
      travel_iterations(kQueueSlotSpacingM, cruise_speed_mps(s.scenario, 0), s.scenario.def().dt_s);
  EXPECT_DOUBLE_EQ(booked_hold_iterations(s.scenario, 0, 100.0), 100.0 + swap);
  EXPECT_DOUBLE_EQ(booked_hold_iterations(s.scenario, 0, 5000.0),
                   kSufficiencyYieldHysteresisPct / net + swap);
}

TEST(EnergySufficiency, ACommandDroppingANeededBookingIsDropped) {
  Situation s(paper_with_robots({{1.0, 0.8, 0.0}}));
  s.world.robots.task[0] = charge_task(kEast, 80.0);
  s.world.robots.energy_pct[0] = energy_for_slack(s, 0, {1.0, 0.8}, kEast, 0.0);
  for (const Command c :
       {Command::release(), Command::fetch(TreasureId{0}), Command::wait_for_station(50.0)}) {
    const auto out = filtered(s, {c});
    ASSERT_EQ(out[0].kind, Command::Kind::kCharge);
    EXPECT_EQ(out[0].station, kEast);
    EXPECT_EQ(out[0].charge_to_pct, 80.0);  // its own booking, unchanged
  }
  // With energy to spare the policy may cancel it.
  s.world.robots.energy_pct[0] = 70.0;
  EXPECT_EQ(filtered(s, {Command::release()})[0].kind, Command::Kind::kRelease);
}

TEST(EnergySufficiency, ARobotBoundForAStationPassesHoweverLow) {
  Situation s(paper_with_robots({{1.0, 0.8, 0.0}}));
  s.world.robots.energy_pct[0] = 1.0;
  auto out = filtered(s, {Command::charge(kWest, 60.0)});
  EXPECT_EQ(out[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(out[0].station, kWest);
  EXPECT_EQ(out[0].charge_to_pct, 60.0);
  s.world.robots.task[0] = charge_task(kWest, 60.0);
  out = filtered(s, {Command{}});
  EXPECT_EQ(out[0].kind, Command::Kind::kKeep);
}

TEST(EnergySufficiency, WaitingInPlaceForAStationIsNotABooking) {
  // The greedy baseline's kWaitForStation: a charge task that names no station.
  Situation s(paper_with_robots({{1.0, 0.8, 0.0}}));
  s.world.robots.energy_pct[0] = energy_for_slack(s, 0, {1.0, 0.8}, kEast, 0.0);
  const auto out = filtered(s, {Command::wait_for_station(100.0)});
  ASSERT_EQ(out[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(out[0].station, kEast);
}

TEST(EnergySufficiency, TwoRobotsSentInOneIterationSeeEachOthersBooking) {
  // Both at the same distance from the east station, nearer it than the west one; robot 0
  // books first, and its hold makes the west station the safer one for robot 1.
  Situation s(paper_with_robots({{0.3, 0.8, 0.0}, {0.3, 0.5, 0.0}}));
  s.world.robots.energy_pct[0] = energy_for_slack(s, 0, {0.3, 0.8}, kEast, 0.0);
  s.world.robots.energy_pct[1] = energy_for_slack(s, 1, {0.3, 0.5}, kEast, 0.0);
  const auto out = filtered(s, {Command{}, Command{}});
  ASSERT_EQ(out[0].kind, Command::Kind::kCharge);
  ASSERT_EQ(out[1].kind, Command::Kind::kCharge);
  EXPECT_EQ(out[0].station, kEast);
  EXPECT_EQ(out[1].station, kWest);
}

// Robot 0 charges on the east pad; robot 1 waits in the queue with `waiting_pct`.
Situation pad_with_queue(double occupant_pct, double waiting_pct) {
  Situation s(paper_with_robots({{1.3, 0.8, 0.0}, {1.0, 0.5, 0.0}}));
  s.world.robots.task[0] = charge_task(kEast, 100.0);
  s.world.robots.task[1] = charge_task(kEast, 100.0);
  s.world.stations[1].occupant = RobotId{0};
  s.world.stations[1].occupant_charging = true;
  s.world.stations[1].queue = {RobotId{1}};
  s.world.robots.energy_pct[0] = occupant_pct;
  s.world.robots.energy_pct[1] = waiting_pct;
  refresh_state(s.world, 0);
  refresh_state(s.world, 1);
  return s;
}

TEST(EnergySufficiency, AnOccupantYieldsToAWaitingRobotInDanger) {
  // Robot 1 at 23% cannot wait out a charge from 70% to 100% (750 iterations, 7.5% of drain).
  Situation s = pad_with_queue(70.0, 23.0);
  EnergySufficiencyFilter filter;
  std::vector<Command> commands(2);
  filter.filter(s.scenario, s.planner, s.world, commands);
  ASSERT_EQ(commands[0].kind, Command::Kind::kCharge);
  EXPECT_EQ(commands[0].station, kEast);
  EXPECT_EQ(commands[0].charge_to_pct, 70.0);  // ends its charge now
  EXPECT_EQ(commands[1].kind, Command::Kind::kKeep);
  EXPECT_EQ(filter.stats().yields, 1);
  apply_commands(s.scenario, s.world, commands);
  StepEvents events;
  resolve_arrivals(s.scenario, s.world, events);
  EXPECT_EQ(s.world.stations[1].occupant, RobotId{1});  // called to the pad
}

TEST(EnergySufficiency, NoYieldWithinTheHysteresisOrWhenTheWaiterCanWait) {
  for (const auto& [occupant, waiting] : {std::pair{30.0, 23.0}, std::pair{99.0, 60.0}}) {
    Situation s = pad_with_queue(occupant, waiting);
    const auto out = filtered(s, {Command{}, Command{}});
    EXPECT_EQ(out[0].kind, Command::Kind::kKeep) << occupant << " " << waiting;
  }
}

TEST(EnergySufficiency, DeadRobotsAreLeftAlone) {
  Situation s(paper_with_robots({{1.0, 0.8, 0.0}}));
  s.world.robots.energy_pct[0] = 0.0;
  s.world.robots.alive[0] = 0;
  EXPECT_EQ(filtered(s, {Command{}})[0].kind, Command::Kind::kKeep);
}

// Energy deaths of one run of a suite scenario under `policy`, with the layer on or off.
double deaths(const std::string& scenario_file, const char* policy, std::uint64_t seed,
              bool sufficiency) {
  ScenarioDef def =
      load_scenario_file(std::string(ENDURE_SOURCE_DIR) + "/scenarios/suite/" + scenario_file);
  def.safety.energy_sufficiency = sufficiency;
  return run_simulation(make_scenario(def), {policy, seed, 10000}).at("energy_deaths");
}

TEST(EnergySufficiencyRun, GreedyLosesRobotsWithoutTheLayerAndNoneWithIt) {
  // far-stations is feasible (endure analyze): every robot can be kept alive. Greedy's fixed
  // threshold leaves too late for the long drive west; the layer sends it in time.
  double without = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    without += deaths("far-stations.toml", "greedy", seed, false);
    EXPECT_EQ(deaths("far-stations.toml", "greedy", seed, true), 0.0) << seed;
  }
  EXPECT_GT(without, 0.0);
}

TEST(EnergySufficiencyRun, OneSharedStationKeepsEveryGreedyRobot) {
  // Four robots on one station: the queue, not the distance, is the danger.
  double without = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    without += deaths("one-station.toml", "greedy", seed, false);
    EXPECT_EQ(deaths("one-station.toml", "greedy", seed, true), 0.0) << seed;
  }
  EXPECT_GT(without, 0.0);
}

}  // namespace
}  // namespace endure
