// Each world invariant (world/invariants.hpp) is detected on a world broken by hand, and a world
// the rules built is clean.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "endure/world/invariants.hpp"
#include "endure/world/transitions.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

using test::paper_with_robots;
using test::Situation;

std::string dump(const std::vector<BrokenInvariant>& broken) {
  std::string out;
  for (const auto& b : broken) out += "  " + b.name + ": " + b.detail + "\n";
  return out.empty() ? "  (none)\n" : out;
}

bool breaks(const std::vector<BrokenInvariant>& broken, const std::string& name) {
  for (const auto& b : broken)
    if (b.name == name) return true;
  return false;
}

// Robot 0 on station 0's pad charging, robot 1 queued there, robot 2 carrying treasure 3's item
// to its bin, robot 3 idle: every structure the invariants look at is in use.
Situation busy_world() {
  Situation s(
      paper_with_robots({{-1.3, 0.8, 0.0}, {-1.1, 0.6, 0.0}, {0.8, 0.0, 0.0}, {0.5, 0.5, 1.0}}));
  for (auto& e : s.world.robots.energy_pct) e = 40.0;
  StepEvents events;
  apply_commands(
      s.scenario, s.world,
      std::vector<Command>{Command::charge(StationId{0}, 90.0), Command::charge(StationId{0}, 90.0),
                           Command::fetch(TreasureId{3}), Command{}});
  resolve_arrivals(s.scenario, s.world, events);
  return s;
}

TEST(Invariants, HoldOnAWorldTheRulesBuilt) {
  const Situation s = busy_world();
  ASSERT_EQ(s.world.robots.state[0], RobotState::kCharging);
  ASSERT_EQ(s.world.robots.state[1], RobotState::kWaitForCharger);
  ASSERT_EQ(s.world.robots.state[2], RobotState::kGoToBin);
  EXPECT_EQ(dump(check_invariants(s.scenario, s.world)), dump({}));
}

struct Breakage {
  std::string what;
  std::function<void(WorldState&)> mutate;
  std::string invariant;
};

TEST(Invariants, EachIsDetectedOnAHandBrokenWorld) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Breakage> cases = {
      {"NaN position", [&](WorldState& w) { w.robots.pose[3].x = kNaN; }, "finite_pose"},
      {"infinite heading",
       [](WorldState& w) { w.robots.pose[2].theta = std::numeric_limits<double>::infinity(); },
       "finite_pose"},
      {"energy above E_max", [](WorldState& w) { w.robots.energy_pct[3] = 100.5; }, "energy_range"},
      {"negative energy", [](WorldState& w) { w.robots.energy_pct[1] = -0.1; }, "energy_range"},
      {"NaN energy", [&](WorldState& w) { w.robots.energy_pct[0] = kNaN; }, "energy_range"},
      {"state out of range", [](WorldState& w) { w.robots.state[3] = static_cast<RobotState>(42); },
       "one_state"},
      {"dead but not in the dead state", [](WorldState& w) { w.robots.alive[3] = 0; }, "one_state"},
      {"alive in the dead state", [](WorldState& w) { w.robots.state[3] = RobotState::kDead; },
       "one_state"},
      {"two robots charging at one station",
       [](WorldState& w) { w.robots.state[1] = RobotState::kCharging; }, "station_service"},
      {"a robot on the pad and in the queue",
       [](WorldState& w) { w.stations[0].queue.push_back(RobotId{0}); }, "station_service"},
      {"a robot queued at two stations",
       [](WorldState& w) { w.stations[1].queue.push_back(RobotId{1}); }, "station_service"},
      {"a robot queued twice", [](WorldState& w) { w.stations[0].queue.push_back(RobotId{1}); },
       "station_service"},
      {"a dead robot on the pad",
       [](WorldState& w) {
         w.robots.alive[0] = 0;
         w.robots.state[0] = RobotState::kDead;
       },
       "station_service"},
      {"an out-of-service station serving", [](WorldState& w) { w.stations[0].in_service = false; },
       "station_service"},
      {"carrying without a treasure task",
       [](WorldState& w) { w.robots.carrying[3] = TreasureId{std::size_t{1}}; }, "claims"},
      {"carried value differs from the site's",
       [](WorldState& w) { w.robots.carried_value[2] = 8.0; }, "claims"},
      {"idle state with a treasure task",
       [](WorldState& w) {
         w.robots.task[3] = Task{Task::Kind::kTreasure, TreasureId{std::size_t{0}}, {}, 0.0};
       },
       "claims"},
      {"fetching a site that does not exist",
       [](WorldState& w) {
         w.robots.task[3] = Task{Task::Kind::kTreasure, TreasureId{std::size_t{9}}, {}, 0.0};
         w.robots.state[3] = RobotState::kGoToTreasure;
       },
       "claims"},
      {"charging state without a charge task",
       [](WorldState& w) { w.robots.state[3] = RobotState::kGoToCharger; }, "claims"},
      {"delivered value off by one", [](WorldState& w) { w.treasure_value_delivered += 1.0; },
       "delivered_value"},
      {"a delivery counted twice", [](WorldState& w) { w.treasures_delivered += 1; },
       "delivered_value"},
      {"a pick-up that vanished", [](WorldState& w) { w.treasures[3].picked_up += 1; },
       "delivered_value"},
  };
  for (const Breakage& c : cases) {
    Situation s = busy_world();
    c.mutate(s.world);
    const auto broken = check_invariants(s.scenario, s.world);
    EXPECT_TRUE(breaks(broken, c.invariant)) << c.what << ": expected " << c.invariant << ", got\n"
                                             << dump(broken);
  }
}

TEST(Invariants, DeliveriesDeathsAndDropsKeepTheTotalsConsistent) {
  // Robot 0 delivers treasure 3 (value 9); robot 1 picks up treasure 1 and dies carrying it;
  // robot 2 picks up treasure 0 and drops it when sent to charge.
  Situation s(paper_with_robots({{0.8, 0.0, 0.0}, {0.0, 0.8, 0.0}, {0.0, 0.0, 0.0}}));
  StepEvents events;
  apply_commands(s.scenario, s.world,
                 std::vector<Command>{Command::fetch(TreasureId{std::size_t{3}}),
                                      Command::fetch(TreasureId{std::size_t{1}}),
                                      Command::fetch(TreasureId{std::size_t{0}})});
  resolve_arrivals(s.scenario, s.world, events);
  ASSERT_EQ(events.pickups.size(), 3u);
  s.world.robots.pose[0] = {-0.5, -0.7, 0.0};
  resolve_arrivals(s.scenario, s.world, events);
  ASSERT_EQ(s.world.treasures_delivered, 1);
  kill_robot(s.world, 1, events);
  apply_commands(s.scenario, s.world,
                 std::vector<Command>{Command{}, Command{}, Command::charge(StationId{1}, 90.0)});
  EXPECT_EQ(s.world.treasures_lost, 1);
  EXPECT_EQ(s.world.treasures_dropped, 1);
  EXPECT_EQ(dump(check_invariants(s.scenario, s.world)), dump({}));
}

}  // namespace
}  // namespace endure
