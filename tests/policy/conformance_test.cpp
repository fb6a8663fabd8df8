// One conformance suite over every registered policy (design.md: one harness runs all the
// siblings): whole runs of the paper scenario and of the obstacle scenario, checking the world's
// invariants after every iteration.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <tuple>

#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"
#include "endure/policy/policy.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/sim/simulation.hpp"
#include "endure/world/invariants.hpp"

namespace endure {
namespace {

// Distributed policies may briefly disagree after the graph changes; the rest never may.
bool is_distributed(const std::string& policy) {
  for (const PolicyInfo& row : policy_table())
    if (row.name == policy) return row.kind == PolicyKind::kDistributed;
  ADD_FAILURE() << policy << " is not in the policy table";
  return false;
}

// Iterations two claimants must share a component before their conflict counts as a violation;
// with lost or delayed messages, also the iterations a conflict may last before it is heard of
// (an outbid robot hears the winner's bid an iteration or more later).
constexpr std::int64_t kConsensusGraceIterations = 5;

// Checks every invariant of one run after each step and reports the first failures.
class InvariantChecker {
 public:
  explicit InvariantChecker(std::string policy) : distributed_(is_distributed(policy)) {}

  void check(const Simulation& sim) {
    const WorldState& w = sim.world();
    const RobotColumns& r = w.robots;
    const std::size_t n = r.size();
    const std::int64_t t = w.iteration;
    for (std::size_t i = 0; i < n; ++i) {
      const double capacity = sim.scenario().robot(i).battery_capacity_pct;
      EXPECT_TRUE(r.energy_pct[i] >= 0.0 && r.energy_pct[i] <= capacity)
          << "robot " << i << " energy " << r.energy_pct[i] << " at " << t;
      EXPECT_LT(static_cast<std::size_t>(r.state[i]), kRobotStateCount);
      EXPECT_EQ(r.state[i] == RobotState::kDead, r.alive[i] == 0) << "robot " << i << " at " << t;
      if (!r.alive[i]) {
        EXPECT_EQ(r.task[i].kind, Task::Kind::kNone)
            << "dead robot " << i << " has a task at " << t;
        EXPECT_FALSE(r.carrying[i].valid()) << "dead robot " << i << " carries at " << t;
      }
      // The state is what the robot's task says (one state, and the right one).
      if (r.state[i] == RobotState::kGoToTreasure) {
        EXPECT_TRUE(r.task[i].kind == Task::Kind::kTreasure && !r.carrying[i].valid());
      }
      if (r.state[i] == RobotState::kGoToBin) {
        EXPECT_TRUE(r.carrying[i].valid());
      }
      if (r.state[i] == RobotState::kCharging) {
        EXPECT_EQ(r.task[i].kind, Task::Kind::kCharge);
      }
    }
    check_stations(w);
    check_claims(sim);
    // The world's own list (world/invariants.hpp), which debug builds also assert in step().
    for (const BrokenInvariant& b : check_invariants(sim.scenario(), w))
      ADD_FAILURE() << b.name << ": " << b.detail << " at " << t;
    for (const Delivery& d : sim.events().deliveries) {
      EXPECT_EQ(d.value, sim.scenario().def().sites.treasures[d.treasure.index()].value);
      delivered_value_ += d.value;
      ++delivered_;
    }
    EXPECT_EQ(w.treasures_delivered, delivered_) << "at " << t;
    EXPECT_NEAR(w.treasure_value_delivered, delivered_value_, 1e-9) << "at " << t;
  }

  std::int64_t delivered() const { return delivered_; }

 private:
  void check_stations(const WorldState& w) {
    // No station serves two robots, and no robot is at two stations (or twice at one).
    std::vector<int> places(w.robots.size(), 0);
    for (std::size_t s = 0; s < w.stations.size(); ++s) {
      const StationState& st = w.stations[s];
      if (st.occupant.valid()) ++places[st.occupant.index()];
      for (RobotId q : st.queue) ++places[q.index()];
      int charging_here = 0;
      for (std::size_t i = 0; i < w.robots.size(); ++i)
        charging_here +=
            w.robots.state[i] == RobotState::kCharging && w.robots.task[i].station == StationId{s};
      EXPECT_LE(charging_here, 1) << "station " << s << " at " << w.iteration;
    }
    for (std::size_t i = 0; i < places.size(); ++i)
      EXPECT_LE(places[i], 1) << "robot " << i << " at " << w.iteration;
  }

  void check_claims(const Simulation& sim) {
    // Two claimants of one treasure in one component: tolerated for a distributed policy only
    // until they have shared the component for kConsensusGraceIterations.
    const WorldState& w = sim.world();
    const CommGraph& g = sim.graph();
    const std::size_t n = w.robots.size();
    std::map<std::pair<std::size_t, std::size_t>, std::int64_t> together;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b)
        if (g.same_component(a, b) && w.robots.alive[a] && w.robots.alive[b])
          together[{a, b}] = together_[{a, b}] + 1;
    together_ = std::move(together);
    const bool lossy = sim.scenario().def().comms.drop_probability > 0.0 ||
                       sim.scenario().def().comms.delay_rounds > 0;
    std::map<std::tuple<std::size_t, std::size_t, std::size_t>, std::int64_t> conflicts;
    for (std::size_t j = 0; j < w.treasures.size(); ++j) {
      const std::vector<RobotId> c = claimants_of(w, TreasureId{j});
      for (std::size_t x = 0; x < c.size(); ++x)
        for (std::size_t y = x + 1; y < c.size(); ++y) {
          // Copied: std::minmax returns references, here to temporaries (found by ASan).
          const std::pair<std::size_t, std::size_t> key = std::minmax(c[x].index(), c[y].index());
          const auto it = together_.find(key);
          if (it == together_.end()) continue;
          const std::int64_t lasted = conflicts[{key.first, key.second, j}] =
              conflicts_[{key.first, key.second, j}] + 1;
          if (!distributed_ || (it->second >= kConsensusGraceIterations &&
                                (!lossy || lasted >= kConsensusGraceIterations)))
            ADD_FAILURE() << "robots " << key.first << " and " << key.second
                          << " both claim treasure " << j << " at " << w.iteration << " after "
                          << it->second << " iterations together";
        }
    }
    conflicts_ = std::move(conflicts);
  }

  bool distributed_;
  std::map<std::pair<std::size_t, std::size_t>, std::int64_t> together_;
  /// Consecutive iterations each (robot, robot, treasure) conflict has lasted.
  std::map<std::tuple<std::size_t, std::size_t, std::size_t>, std::int64_t> conflicts_;
  std::int64_t delivered_ = 0;
  double delivered_value_ = 0.0;
};

// Runs `iterations` of `scenario` under `policy` with the checker; returns the summary.
RunSummary checked_run(const Scenario& scenario, const std::string& policy, std::uint64_t seed,
                       std::int64_t iterations, std::int64_t* delivered = nullptr) {
  InvariantChecker checker(policy);
  const RunSummary summary = run_simulation(scenario, RunRequest{policy, seed, iterations},
                                            [&](const Simulation& sim) { checker.check(sim); });
  if (delivered) *delivered = checker.delivered();
  return summary;
}

class PolicyConformance : public testing::TestWithParam<std::string> {};

TEST_P(PolicyConformance, KeepsEveryInvariantOnThePaperScenario) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  std::int64_t total = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::int64_t delivered = 0;
    checked_run(scenario, GetParam(), seed, 2500, &delivered);
    total += delivered;
    if (HasFailure()) FAIL() << "seed " << seed;
  }
  EXPECT_GT(total, 0) << "a policy that never delivers anything checks nothing";
}

TEST_P(PolicyConformance, KeepsEveryInvariantAmongObstacles) {
  const Scenario scenario = make_scenario(
      load_scenario_file(std::string(ENDURE_SOURCE_DIR) + "/scenarios/obstacles.toml"));
  checked_run(scenario, GetParam(), 11, 2000);
}

TEST_P(PolicyConformance, KeepsEveryInvariantUnderFaults) {
  // Random robot failures, a station out of service for a while, lossy and delayed messages.
  ScenarioDef def = paper_scenario_def();
  def.faults.robot_failure_rate_per_s = 0.01;
  def.faults.robot_failures = {{1, 5.0}};
  def.faults.station_outages = {{0, 10.0, 50.0}};
  def.comms.drop_probability = 0.2;
  def.comms.delay_rounds = 2;
  const RunSummary summary = checked_run(make_scenario(def), GetParam(), 4, 2500);
  EXPECT_GE(summary.at("robots_failed"), 1.0);
  EXPECT_NEAR(summary.at("station_outage_s"), 40.0, def.dt_s);
}

TEST_P(PolicyConformance, SameSeedSameResultDifferentSeedDifferentResult) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  const auto hash = [&](std::uint64_t seed) {
    return run_simulation(scenario, RunRequest{GetParam(), seed, 1500}).world_hash;
  };
  const std::string first = hash(5);
  EXPECT_EQ(first, hash(5));
  EXPECT_NE(first, hash(6));
}

INSTANTIATE_TEST_SUITE_P(AllPolicies, PolicyConformance, testing::ValuesIn(policy_names()),
                         [](const testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace endure
