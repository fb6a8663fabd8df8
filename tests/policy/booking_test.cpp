// The booking policy's parts: the station timeline's conflict rule and expiry, the plan of a
// task with the charge after it, the charge-now station choice and the duty roster's size.
#include "endure/policy/booking.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "endure/energy/budget.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/booking_schedule.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

StationBooking booking(std::int32_t robot, std::int64_t start, std::int64_t end, double slack,
                       bool on_pad = false, std::int32_t station = 0) {
  StationBooking b;
  b.robot = robot;
  b.station = station;
  b.start = start;
  b.end = end;
  b.slack_pct = slack;
  b.on_pad = on_pad;
  return b;
}

TEST(StationTimeline, TheRobotWithLessSlackKeepsItsSlotAndTheOtherMovesAfterIt) {
  StationTimeline t;
  const std::vector<StationBooking> heard = {booking(1, 100, 300, 30.0),
                                             booking(2, 150, 350, 10.0)};
  t.rebuild(heard, 1, 0);
  ASSERT_NE(t.resolved(2), nullptr);
  EXPECT_EQ(t.resolved(2)->start, 150);
  EXPECT_EQ(t.resolved(1)->start, 350);
  EXPECT_EQ(t.resolved(1)->end, 550);
  // The same bookings heard in the other order: the same schedule.
  const std::vector<StationBooking> reversed = {heard[1], heard[0]};
  StationTimeline u;
  u.rebuild(reversed, 1, 0);
  EXPECT_EQ(u.resolved(1)->start, 350);
  EXPECT_EQ(u.resolved(2)->start, 150);
}

TEST(StationTimeline, EqualSlackGoesByLowerIdAndTheRobotOnThePadComesFirst) {
  StationTimeline t;
  t.rebuild(std::vector<StationBooking>{booking(4, 100, 300, 20.0), booking(3, 100, 300, 20.0)}, 1,
            0);
  EXPECT_EQ(t.resolved(3)->start, 100);
  EXPECT_EQ(t.resolved(4)->start, 300);
  // On the pad with more slack: still first.
  t.rebuild(std::vector<StationBooking>{booking(5, 0, 400, 90.0, true), booking(6, 50, 250, 1.0)},
            1, 10);
  EXPECT_EQ(t.resolved(5)->start, 0);
  EXPECT_EQ(t.resolved(6)->start, 400);
}

TEST(StationTimeline, StationsAreIndependentAndEndedBookingsAreDropped) {
  StationTimeline t;
  t.rebuild(std::vector<StationBooking>{booking(1, 100, 300, 5.0, false, 0),
                                        booking(2, 100, 300, 1.0, false, 1),
                                        booking(3, 0, 90, 0.0, false, 0)},
            2, 90);
  EXPECT_EQ(t.resolved(1)->start, 100);  // robot 3's booking ended at 90: not in the way
  EXPECT_EQ(t.resolved(2)->start, 100);
  EXPECT_EQ(t.resolved(3), nullptr);
  EXPECT_EQ(t.at(0).size(), 1u);
}

TEST(StationTimeline, EarliestStartFindsTheFirstGapThatFitsAndSkipsTheAsker) {
  StationTimeline t;
  t.rebuild(std::vector<StationBooking>{booking(1, 150, 350, 1.0), booking(2, 500, 700, 2.0)}, 1,
            0);
  EXPECT_EQ(t.earliest_start(0, 0, 150, 9), 0);      // fits before 150
  EXPECT_EQ(t.earliest_start(0, 100, 100, 9), 350);  // overlaps robot 1: after it
  EXPECT_EQ(t.earliest_start(0, 100, 200, 9), 700);  // 350..500 is too short
  EXPECT_EQ(t.earliest_start(0, 100, 100, 1), 100);  // its own booking is not in its way
}

TEST(BookingOf, SilentAndDeadRobotsBookNothing) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  RobotRecord rec;
  rec.stamp = 1000;
  rec.station = StationId{1};
  rec.booked_start = 1100;
  rec.booked_end = 1500;
  rec.energy_pct = 40.0;
  rec.position_m = scenario.def().sites.stations[1].position_m;
  const StationBooking fresh = booking_of(scenario, 3, rec, 1010);
  EXPECT_EQ(fresh.station, 1);
  EXPECT_EQ(fresh.robot, 3);
  EXPECT_EQ(fresh.start, 1100);
  EXPECT_DOUBLE_EQ(fresh.slack_pct, 40.0);  // at the station: no drive to pay
  EXPECT_EQ(booking_of(scenario, 3, rec, 1000 + kBookingExpiryIterations + 1).station, -1);
  rec.state = RobotState::kDead;
  EXPECT_EQ(booking_of(scenario, 3, rec, 1010).station, -1);
}

// Robot 0 of the paper scenario at the origin with `energy_pct`: its option for site 0 (at the
// origin too, so the trip is the carry leg to its bin).
TreasureOption site0_option(const Scenario& scenario, const PathPlanner& planner,
                            double energy_pct) {
  std::vector<TreasureOption> options;
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.1}, energy_pct, 0.0, options);
  return options[0];
}

TEST(PlanTaskThenCharge, ATaskIsInfeasibleWhenTheBookedScheduleLeavesNoSlotInTime) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  const PathPlanner planner(scenario.def().arena, scenario.def().obstacles);
  const double energy = 40.0;
  const TreasureOption option = site0_option(scenario, planner, energy);
  StationTimeline empty;
  empty.rebuild({}, scenario.def().sites.stations.size(), 0);
  const TaskChargePlan free =
      plan_task_then_charge(scenario, planner, 0, option, energy, 0, empty, kBookingMarginPct);
  ASSERT_TRUE(free.feasible);
  EXPECT_EQ(free.charge_start, free.arrival);
  EXPECT_GT(free.rate, 0.0);
  // Another robot holds the station after the bin for 3000 iterations from just before this
  // robot would arrive: waiting that long drains 30%, about all it has left after the trip.
  StationTimeline busy;
  busy.rebuild(
      std::vector<StationBooking>{booking(3, free.arrival - 10, free.arrival + 2990, 5.0, false,
                                          static_cast<std::int32_t>(free.station.index()))},
      scenario.def().sites.stations.size(), 0);
  const TaskChargePlan blocked =
      plan_task_then_charge(scenario, planner, 0, option, energy, 0, busy, kBookingMarginPct);
  EXPECT_FALSE(blocked.feasible);
  EXPECT_EQ(blocked.charge_start, free.arrival + 2990);
  EXPECT_LT(blocked.rate, free.rate);  // the wait's share counts against it
  // With a full battery the same wait is affordable.
  const TaskChargePlan full =
      plan_task_then_charge(scenario, planner, 0, site0_option(scenario, planner, 100.0), 100.0, 0,
                            busy, kBookingMarginPct);
  EXPECT_TRUE(full.feasible);
}

TEST(PlanTaskThenCharge, AtEMinNoTaskIsFeasible) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  const PathPlanner planner(scenario.def().arena, scenario.def().obstacles);
  StationTimeline empty;
  empty.rebuild({}, scenario.def().sites.stations.size(), 0);
  const double e_min = scenario.def().policy.min_energy_pct;
  EXPECT_FALSE(plan_task_then_charge(scenario, planner, 0, site0_option(scenario, planner, e_min),
                                     e_min, 0, empty, kBookingMarginPct)
                   .feasible);
}

TEST(PlanChargeNow, PicksTheStationWhoseFreeSlotItReachesFirst) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  const PathPlanner planner(scenario.def().arena, scenario.def().obstacles);
  const std::vector<std::uint8_t> in_service(2, 1);
  const Vec2 near_0 = scenario.def().sites.stations[0].position_m + Vec2{0.3, 0.0};
  StationTimeline t;
  t.rebuild({}, 2, 0);
  EXPECT_EQ(plan_charge_now(scenario, planner, 0, near_0, 60.0, 0, t, in_service).station,
            StationId{0});
  // Station 0 booked for a long while: the far station's slot comes first.
  t.rebuild(std::vector<StationBooking>{booking(4, 0, 3000, 1.0, true, 0)}, 2, 0);
  const TaskChargePlan plan = plan_charge_now(scenario, planner, 0, near_0, 60.0, 0, t, in_service);
  EXPECT_EQ(plan.station, StationId{1});
  EXPECT_TRUE(plan.feasible);
  EXPECT_EQ(plan.charge_start, plan.arrival);
}

TEST(DutyRobots, AsManyWorkAsTheStationsSustainWithTheRestIdle) {
  EnergyBudget budget;
  budget.stations = 2;
  budget.sustainable_robots = 10;
  budget.robots.resize(10);
  for (RobotBudget& r : budget.robots) r.working_station_share = 0.3, r.idle_station_share = 0.1;
  EXPECT_EQ(duty_robots(budget), 5);  // 5 x 0.3 + 5 x 0.1 = 2 stations
  for (RobotBudget& r : budget.robots) r.working_station_share = 0.15;
  EXPECT_EQ(duty_robots(budget), 10);  // everyone can work
  budget.sustainable_robots = 4;       // only 4 can be kept at all: they all work
  for (RobotBudget& r : budget.robots) r.working_station_share = 0.5;
  EXPECT_EQ(duty_robots(budget), 4);
}

TEST(BookingPolicy, KeepsTheOneStationTeamAliveAndBooksItsCharges) {
  // One station for four robots: they must share it all run.
  ScenarioDef def = paper_scenario_def();
  def.robots.count = 4;
  def.sites.stations.resize(1);
  Simulation sim(make_scenario(def), "booking", 3);
  for (int t = 0; t < 8000; ++t) sim.step();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(sim.world().robots.alive[i]) << "robot " << i;
  const PolicyCounters counters = sim.policy().counters();
  EXPECT_GT(counters.at("planned_recharges"), 0.0);
}

TEST(BookingPolicy, ARobotOnDutyKeepsTheSiteItWonUntilItFetchesIt) {
  // Sixteen robots on the paper scenario, more than the two stations keep working: only the
  // fullest few are on duty. The ranking moves as energies do; a robot that dropped the site
  // it had won between winning and fetching it delivered about half as much (26 treasures
  // over these two seeds against 43).
  ScenarioDef def = paper_scenario_def();
  def.robots.count = 16;
  std::int64_t delivered = 0;
  for (std::uint64_t seed : {1, 2}) {
    Simulation sim(make_scenario(def), "booking", seed);
    for (int t = 0; t < 3000; ++t) sim.step();
    delivered += sim.world().treasures_delivered;
  }
  EXPECT_GE(delivered, 36);
}

TEST(BookingPolicy, AtTheStartOnlyTheRosterTakesSites) {
  // Nine robots on the paper scenario: the stations keep them all alive but not all working.
  // In the first iteration no record has been exchanged; ranked as if alone, every robot took
  // a site then and, holding it, stayed on duty.
  ScenarioDef def = paper_scenario_def();
  def.robots.count = 9;
  const Scenario scenario = make_scenario(def);
  const PathPlanner planner(scenario.def().arena, scenario.def().obstacles);
  const EnergyBudget budget = analyze_energy_budget(scenario, planner);
  ASSERT_TRUE(budget.feasible);
  const std::int64_t roster = duty_robots(budget);
  ASSERT_LT(roster, 9);
  Simulation sim(scenario, "booking", 1);
  for (int t = 0; t < 30; ++t) sim.step();
  std::int64_t fetching = 0;
  for (const Task& task : sim.world().robots.task)
    if (task.kind == Task::Kind::kTreasure) ++fetching;
  EXPECT_GT(fetching, 0);
  EXPECT_LE(fetching, roster);
}

}  // namespace
}  // namespace endure
