// The energy-aware policy under injected faults: a failed robot's task is taken over,
// and with a station out of service robots charge at the other one and nobody dies who would
// not otherwise. Every run also checks every world invariant after every iteration.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "endure/io/scenario_toml.hpp"
#include "endure/scenario/scenario_def.hpp"
#include "endure/sim/simulation.hpp"
#include "endure/world/invariants.hpp"

namespace endure {
namespace {

std::string dump(const std::vector<BrokenInvariant>& broken) {
  std::string out;
  for (const auto& b : broken) out += "  " + b.name + ": " + b.detail + "\n";
  return out;
}

// Steps `sim` `iterations` times; fails the test at the first broken invariant.
template <class OnStep>
void run_checked(Simulation& sim, std::int64_t iterations, OnStep on_step) {
  for (std::int64_t k = 0; k < iterations; ++k) {
    sim.step();
    const auto broken = check_invariants(sim.scenario(), sim.world());
    ASSERT_TRUE(broken.empty()) << "iteration " << sim.world().iteration << "\n" << dump(broken);
    on_step(sim);
  }
}

TEST(EnergyAwareUnderFaults, AFailedRobotsTreasureIsDeliveredByAnotherRobot) {
  // One treasure site, two robots: robot 0 starts next to it and wins it, robot 1 has nothing
  // to do. Robot 0 fails on its way; robot 1 must take the treasure over and deliver it.
  ScenarioDef def = paper_scenario_def();
  def.robots.count = 2;
  def.robots.initial_poses = {{0.5, 0.1, 3.14}, {1.2, -0.6, 0.0}};
  def.sites.treasures = {{{0.0, 0.0}, 5.0, 0.0}};
  def.faults.robot_failures = {{0, 1.0}};
  Simulation sim(make_scenario(def), "energy-aware", 1);
  const std::int64_t fail_at = make_fault_schedule(sim.scenario(), 1).failure_iteration[0];
  bool robot0_was_fetching = false;
  std::int64_t delivered_by_1 = 0;
  run_checked(sim, 3000, [&](const Simulation& s) {
    const RobotColumns& r = s.world().robots;
    if (s.world().iteration == fail_at)
      robot0_was_fetching = r.state[0] == RobotState::kGoToTreasure;
    for (const Delivery& d : s.events().deliveries) {
      EXPECT_EQ(d.robot, RobotId{1});
      delivered_by_1 += d.robot == RobotId{1};
    }
  });
  EXPECT_TRUE(robot0_was_fetching) << "robot 0 should have held the treasure when it failed";
  EXPECT_EQ(sim.world().robots.state[0], RobotState::kDead);
  EXPECT_GE(delivered_by_1, 1);
}

TEST(EnergyAwareUnderFaults, NobodyKeepsLookingForAFailedRobot) {
  // Connectivity maintenance sends an idle robot to where it last heard a robot that fell
  // silent. A failed robot still stands there and the barrier keeps the searcher away from the
  // spot, so the search must end on its own (it did not: 573 robot-seconds of reconnecting
  // and 67 value units instead of 199 on this run).
  ScenarioDef def = paper_scenario_def();
  def.faults.robot_failures = {{2, 30.0}};
  def.policy.value_weight = 6.0;  // about 10 % per value unit: the bound below was measured so
  Simulation sim(make_scenario(def), "energy-aware", 1);
  std::vector<std::int64_t> run(5, 0), longest(5, 0);
  run_checked(sim, 10000, [&](const Simulation& s) {
    for (std::size_t i = 0; i < 5; ++i) {
      run[i] = s.world().robots.state[i] == RobotState::kReconnecting ? run[i] + 1 : 0;
      longest[i] = std::max(longest[i], run[i]);
    }
  });
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_LT(static_cast<double>(longest[i]) * def.dt_s, 30.0) << "robot " << i;
  EXPECT_GT(sim.world().treasure_value_delivered, 150.0);
}

TEST(EnergyAwareUnderFaults, ASurvivorWorksOnAloneRatherThanSearchingForTheDead) {
  // On the per-iteration reading the team dies around one survivor, which kept driving back
  // to its dead teammates between charges: each charge cut the search short and the next one
  // started afresh, blocked by the bodies near the station (207 of 330 s reconnecting, 2
  // treasures). A search now resumes with the time it has left and ends when it stalls.
  const Scenario scenario = make_scenario(
      load_scenario_file(std::string(ENDURE_SOURCE_DIR) + "/scenarios/paper-literal.toml"));
  Simulation sim(scenario, "energy-aware", scenario.def().seed);
  std::vector<std::int64_t> reconnecting(5, 0);
  run_checked(sim, 10000, [&](const Simulation& s) {
    for (std::size_t i = 0; i < 5; ++i)
      reconnecting[i] += s.world().robots.state[i] == RobotState::kReconnecting;
  });
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_LT(static_cast<double>(reconnecting[i]) * scenario.def().dt_s, 60.0) << "robot " << i;
  EXPECT_GE(sim.world().treasures_delivered, 8);
}

// Robots dead at the end of a paper run, and charges started at each station.
struct Outcome {
  std::set<std::size_t> dead;
  std::int64_t charges_at[2] = {0, 0};
  std::int64_t charges_at_0_while_out = 0;
  double value = 0.0;
};

Outcome run_paper(const ScenarioDef& def, std::uint64_t seed, std::int64_t iterations) {
  Simulation sim(make_scenario(def), "energy-aware", seed);
  Outcome out;
  run_checked(sim, iterations, [&](const Simulation& s) {
    for (RobotId id : s.events().charge_starts) {
      const std::size_t station = s.world().robots.task[id.index()].station.index();
      ++out.charges_at[station];
      if (station == 0 && !s.world().stations[0].in_service) ++out.charges_at_0_while_out;
    }
  });
  for (std::size_t i = 0; i < sim.world().robots.size(); ++i)
    if (!sim.world().robots.alive[i]) out.dead.insert(i);
  out.value = sim.world().treasure_value_delivered;
  return out;
}

TEST(EnergyAwareUnderFaults, WithOneStationOutRobotsChargeAtTheOtherAndNobodyElseDies) {
  // The paper scenario, 10000 iterations (330 s): station 0 out of service from 30 s to 300 s.
  for (std::uint64_t seed : {1, 2, 3}) {
    ScenarioDef def = paper_scenario_def();
    const Outcome nominal = run_paper(def, seed, 10000);
    def.faults.station_outages = {{0, 30.0, 300.0}};
    const Outcome outage = run_paper(def, seed, 10000);
    EXPECT_EQ(outage.charges_at_0_while_out, 0) << "seed " << seed;
    EXPECT_GT(outage.charges_at[1], nominal.charges_at[1]) << "seed " << seed;
    for (std::size_t i : outage.dead)
      EXPECT_TRUE(nominal.dead.count(i))
          << "seed " << seed << ": robot " << i << " died only because of the outage";
    EXPECT_GT(outage.value, 0.0);
  }
}

}  // namespace
}  // namespace endure
