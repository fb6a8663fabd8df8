// Agents decide from their AgentView alone: no world is built here. The view's station status
// (the stations' own report) is all an agent knows of which stations serve; the host turns the
// world into views.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "endure/energy/budget.hpp"
#include "endure/motion/model.hpp"
#include "endure/policy/agent_host.hpp"
#include "endure/policy/cbaa.hpp"
#include "endure/policy/energy_aware.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;

// One robot idle beside station 0 (paper stations: (-1.3, 0.8) and (1.3, 0.8)) with `energy_pct`.
struct LoneRobot {
  Model model{make_scenario(paper_with_robots({{-1.1, 0.8, 0.0}}))};
  std::vector<std::uint8_t> in_service{1, 1};

  OwnRobot own;

  AgentView view(double energy_pct) {
    own.pose = Pose{-1.1, 0.8, 0.0};
    own.energy_pct = energy_pct;
    return AgentView{0, 10, model.scenario(), model.planner(), own, {}, {}, in_service};
  }
};

template <class A>
Command first_command(A& agent, const AgentView& view) {
  const Command begun = agent.begin(view);
  agent.rebid(view);
  return agent.finish(view, begun);
}

TEST(AgentView, AnEnergyAwareAgentChargesAtAStationItKnowsToBeInService) {
  LoneRobot lone;
  const auto agent = [&] {
    return EnergyAwareAgent(
        0, seed_estimates(lone.model.scenario(), lone.model.planner(), 0),
        Rng(1, RngPurpose::kDeadlockNoise, 0), site_utility_bound(lone.model.scenario()),
        std::make_shared<const PointCounter>(station_counter(lone.model.scenario())));
  };
  EnergyAwareAgent a = agent();
  const Command near = first_command(a, lone.view(15.0));  // below E_min: a forced charge
  ASSERT_EQ(near.kind, Command::Kind::kCharge);
  EXPECT_EQ(near.station, StationId{0});
  lone.in_service = {0, 1};  // the nearer station reports an outage
  EnergyAwareAgent b = agent();
  const Command far = first_command(b, lone.view(15.0));
  ASSERT_EQ(far.kind, Command::Kind::kCharge);
  EXPECT_EQ(far.station, StationId{1});
  lone.in_service = {0, 0};  // every station out: it parks instead
  EnergyAwareAgent c = agent();
  EXPECT_EQ(first_command(c, lone.view(15.0)).kind, Command::Kind::kPark);
}

// Robot 0 of four in one another's range beside the paper's sites, one station, which can keep
// only two of them working (duty_robots()): robot 0 takes a site only while it is among the two
// fullest robots it hears.
struct FourOnOneStation {
  Model model{make_scenario([] {
    ScenarioDef def =
        paper_with_robots({{-0.3, 0.3, 0.0}, {0.3, 0.3, 0.0}, {-0.3, -0.3, 0.0}, {0.3, -0.3, 0.0}});
    def.sites.stations.resize(1);
    return def;
  }())};
  std::vector<std::uint8_t> in_service{1};
  OwnRobot own;

  // Robot 0's first command with `energy_pct`, having heard robots 1-3 at 90 %, 70 % and 80 %.
  Command first(double energy_pct, std::int64_t work_robots) {
    EnergyAwareAgent agent(
        0, seed_estimates(model.scenario(), model.planner(), 0),
        Rng(1, RngPurpose::kDeadlockNoise, 0), site_utility_bound(model.scenario()),
        std::make_shared<const PointCounter>(station_counter(model.scenario())), work_robots);
    std::vector<SentRecord> heard;
    const std::vector<double> energy_pct_of = {0.0, 90.0, 70.0, 80.0};
    for (std::int32_t k = 1; k < 4; ++k) {
      RobotRecord rec;
      rec.stamp = 9;
      rec.version = 1;
      rec.position_m = model.scenario().def().robots.initial_poses[k].position();
      rec.energy_pct = energy_pct_of[static_cast<std::size_t>(k)];
      heard.push_back({k, rec});
    }
    agent.receive(heard);
    own.pose = model.scenario().def().robots.initial_poses[0];
    own.energy_pct = energy_pct;
    const std::vector<std::int32_t> neighbours = {1, 2, 3};
    return first_command(
        agent,
        AgentView{0, 10, model.scenario(), model.planner(), own, {}, neighbours, in_service});
  }
};

TEST(AgentView, WhereTheStationsCannotKeepTheTeamWorkingOnlyTheFullestRobotsTakeSites) {
  FourOnOneStation four;
  // 2 x 0.28 working + 2 x 0.2 idling fit one station's time; 3 x 0.28 + 0.2 do not.
  const EnergyBudget budget = analyze_energy_budget(four.model.scenario(), four.model.planner());
  ASSERT_TRUE(budget.feasible);
  const std::int64_t duty = duty_robots(budget);
  ASSERT_EQ(duty, 2);
  EXPECT_EQ(four.first(85.0, duty).kind, Command::Kind::kFetch);  // second fullest
  EXPECT_NE(four.first(75.0, duty).kind, Command::Kind::kFetch);  // third fullest: it rests
  // Where the stations can keep everyone working there is no roster.
  EXPECT_EQ(four.first(75.0, 4).kind, Command::Kind::kFetch);
}

TEST(AgentView, ACbaaAgentChargesAtTheNearestStationInService) {
  LoneRobot lone;
  const double low = lone.model.def().policy.cbaa_low_battery_pct - 1.0;
  CbaaSendPlan plan(1, lone.model.def().sites.treasures.size(), false);
  CbaaAgent a(0, site_utility_bound(lone.model.scenario()), &plan);
  EXPECT_EQ(first_command(a, lone.view(low)).station, StationId{0});
  lone.in_service = {0, 1};
  CbaaAgent b(0, site_utility_bound(lone.model.scenario()), &plan);
  EXPECT_EQ(first_command(b, lone.view(low)).station, StationId{1});
  lone.in_service = {0, 0};
  CbaaAgent c(0, site_utility_bound(lone.model.scenario()), &plan);
  EXPECT_NE(first_command(c, lone.view(low)).kind, Command::Kind::kCharge);
}

TEST(AgentView, TheHostGivesARobotItsOwnStateAndWhetherItsStationGaveItThePad) {
  // Two robots bound for station 0: robot 0 on the pad, robot 1 queued.
  test::Situation s(paper_with_robots({{-1.3, 0.8, 0.0}, {-1.0, 0.8, 0.0}}));
  for (std::size_t i = 0; i < 2; ++i)
    s.world.robots.task[i] = Task{Task::Kind::kCharge, {}, StationId{0}, 90.0};
  s.world.robots.energy_pct[1] = 42.0;
  s.world.stations[0].occupant = RobotId{0};
  s.world.stations[0].queue = {RobotId{1}};
  const std::vector<std::uint8_t> in_service{1, 0};
  const PolicyView view{s.scenario, s.world, s.graph, s.planner};
  const OwnRobot own0 = own_robot(s.world, 0);
  const OwnRobot own1 = own_robot(s.world, 1);
  const AgentView v0 = make_agent_view(view, 0, own0, in_service);
  const AgentView v1 = make_agent_view(view, 1, own1, in_service);
  EXPECT_TRUE(v0.own.holds_pad);
  EXPECT_FALSE(v1.own.holds_pad);
  EXPECT_EQ(v1.own.energy_pct, 42.0);
  EXPECT_EQ(v1.self, 1u);
  EXPECT_EQ(v1.neighbours.size(), 1u);  // 0.3 m apart
  EXPECT_EQ(v1.stations_in_service[1], 0);
  EXPECT_TRUE(v1.heard.empty());  // what it heard is its own: the host does not hand it over
}

}  // namespace
}  // namespace endure
