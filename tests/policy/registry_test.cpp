// The policy table: built-in rows, register_policy() from outside the library, and the agent
// host that runs one Agent per robot.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include "endure/core/errors.hpp"
#include "endure/metrics/run.hpp"
#include "endure/policy/agent.hpp"
#include "endure/policy/policy.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {
namespace {

TEST(PolicyTable, BuiltInRowsHaveDescriptionsAndEachNameOnce) {
  const std::vector<PolicyInfo> table = policy_table();
  ASSERT_GE(table.size(), 4u);
  EXPECT_EQ(table.front().name, ScenarioDef{}.policy.name);  // the default comes first
  std::set<std::string> names;
  for (const PolicyInfo& row : table) {
    EXPECT_TRUE(names.insert(row.name).second) << row.name;
    EXPECT_FALSE(row.description.empty()) << row.name;
    EXPECT_TRUE(is_policy_name(row.name));
  }
  EXPECT_EQ(policy_names().size(), table.size());
}

TEST(PolicyTable, RejectsATakenNameAMissingFactoryAndAnUnknownKey) {
  const auto make = [](const PolicySetup& s) { return make_policy("greedy", s.model, s.seed); };
  EXPECT_THROW(register_policy({"greedy", "again", PolicyKind::kWholeWorld, {}}, make),
               std::invalid_argument);
  EXPECT_THROW(register_policy({"", "no name", PolicyKind::kWholeWorld, {}}, make),
               std::invalid_argument);
  EXPECT_THROW(register_policy({"no-factory", "x", PolicyKind::kWholeWorld, {}}, {}),
               std::invalid_argument);
  EXPECT_THROW(
      register_policy({"bad-key", "x", PolicyKind::kWholeWorld, {"policy.no_such_key"}}, make),
      std::invalid_argument);
  EXPECT_FALSE(is_policy_name("no-factory"));
  EXPECT_FALSE(is_policy_name("bad-key"));
}

TEST(PolicyTable, ARegisteredPolicyValidatesAndRuns) {
  ScenarioDef def = paper_scenario_def();
  def.policy.name = "greedy-again";
  EXPECT_THROW(make_scenario(def), InputError);
  register_policy({"greedy-again",
                   "the greedy baseline under another name",
                   PolicyKind::kWholeWorld,
                   {"policy.greedy_low_battery_pct"}},
                  [](const PolicySetup& s) { return make_policy("greedy", s.model, s.seed); });
  const Scenario scenario = make_scenario(def);
  const RunSummary again = run_simulation(scenario, {"", 3, 400});
  const RunSummary greedy = run_simulation(scenario, {"greedy", 3, 400});
  EXPECT_EQ(again.world_hash, greedy.world_hash);
  EXPECT_EQ(policy_names().back(), "greedy-again");
}

// An agent that records what its view holds and walks to the first treasure site.
class RecordingAgent final : public Agent {
 public:
  Command decide(const AgentView& view, RobotRecord& broadcast) override {
    ++decisions_;
    heard_max_ = std::max(heard_max_, view.heard.size());
    for (const HeardRecord& e : view.heard)
      if (static_cast<std::size_t>(e.about) != view.self && e.record.stamp >= view.iteration)
        ++from_the_future_;  // others' records are at least one iteration old
    broadcast.bid_utility = static_cast<double>(view.self);
    if (view.own.task.kind == Task::Kind::kNone && !view.own.carrying.valid())
      return Command::fetch(TreasureId{view.self % view.scenario.def().sites.treasures.size()});
    return {};
  }
  PolicyCounters counters() const override {
    return {{"decisions", static_cast<double>(decisions_)},
            {"heard_max", static_cast<double>(heard_max_)},
            {"from_the_future", static_cast<double>(from_the_future_)}};
  }

 private:
  std::int64_t decisions_ = 0;
  std::size_t heard_max_ = 0;
  std::int64_t from_the_future_ = 0;
};

TEST(AgentPolicy, RunsOneAgentPerAliveRobotOverTheMessageNetwork) {
  register_agent_policy(
      {"recording-agents", "test agents", PolicyKind::kWholeWorld, {}},
      [](const PolicySetup&, std::size_t) { return std::make_unique<RecordingAgent>(); });
  for (const PolicyInfo& p : policy_table())
    if (p.name == "recording-agents") {
      EXPECT_EQ(p.kind, PolicyKind::kDistributed);
    }
  const Scenario scenario = make_scenario(paper_scenario_def());
  const RunSummary a = run_simulation(scenario, {"recording-agents", 2, 1500});
  const RunSummary b = run_simulation(scenario, {"recording-agents", 2, 1500});
  EXPECT_EQ(a.world_hash, b.world_hash);
  EXPECT_GT(a.at("decisions"), 0.0);
  EXPECT_LE(a.at("decisions"), 1500.0 * static_cast<double>(scenario.robot_count()));
  EXPECT_GT(a.at("messages_sent"), 0.0);
  EXPECT_GT(a.at("heard_max"), 1.0);  // it heard of other robots
  EXPECT_EQ(a.at("from_the_future"), 0.0);
  EXPECT_GT(a.at("treasures_delivered"), 0.0);
}

}  // namespace
}  // namespace endure
