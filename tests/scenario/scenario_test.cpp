#include <gtest/gtest.h>

#include <set>
#include <string>

#include "endure/scenario/scenario.hpp"
#include "scenario/field_list.hpp"

namespace endure {
namespace {

TEST(MakeScenario, ThrowsInputErrorListingEveryProblem) {
  ScenarioDef def = paper_scenario_def();
  def.robots.count = 0;
  def.policy.name = "nope";
  try {
    make_scenario(def, "bad.toml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 2u) << e.what();
    EXPECT_EQ(e.problems()[0].file, "bad.toml");
    EXPECT_NE(std::string(e.what()).find("bad.toml: policy.name: "), std::string::npos);
  }
}

TEST(MakeScenario, ResolvesPerRobotParametersFromOverrides) {
  ScenarioDef def = paper_scenario_def();
  def.robots.params.max_speed_mps = 0.18;
  RobotOverrideDef o = testing::override_for(3);
  o.battery_capacity_pct = 70.0;
  o.initial_energy_pct = 65.0;
  def.robots.overrides = {o};
  const Scenario s = make_scenario(def);
  ASSERT_EQ(s.robot_count(), 5u);
  EXPECT_DOUBLE_EQ(s.robot(3).battery_capacity_pct, 70.0);
  EXPECT_DOUBLE_EQ(s.robot(3).initial_energy_pct, 65.0);
  EXPECT_DOUBLE_EQ(s.robot(3).max_speed_mps, 0.18);  // not overridden: the team default
  EXPECT_DOUBLE_EQ(s.robot(2).battery_capacity_pct, 100.0);
  EXPECT_DOUBLE_EQ(s.robot(4).max_speed_mps, 0.18);
  EXPECT_EQ(s.def().robots.overrides.size(), 1u);
}

TEST(MakeScenario, KnowsWhetherAnySiteHasARespawnDelay) {
  ScenarioDef def = paper_scenario_def();
  EXPECT_FALSE(make_scenario(def).has_respawn_delays());
  def.sites.treasures.back().respawn_s = 0.5;
  EXPECT_TRUE(make_scenario(def).has_respawn_delays());
}

TEST(ScenarioHash, IsStableAcrossRunsAndBuilds) {
  // A literal: if this changes, every stored result's scenario identity changes with it. Update
  // it only on purpose (a new field, or a changed paper default), and say so in the commit.
  const Scenario s = make_scenario(paper_scenario_def());
  EXPECT_EQ(s.hash_hex(), "49fc790ae6be7008");
  EXPECT_EQ(s.hash_hex().size(), 16u);
}

TEST(ScenarioHash, EqualDefsHashEqual) {
  EXPECT_EQ(make_scenario(testing::rich_def()).hash(), make_scenario(testing::rich_def()).hash());
}

TEST(ScenarioHash, ChangesWhenAnyFieldChanges) {
  const ScenarioDef base = testing::rich_def();
  const std::uint64_t base_hash = scenario_def_hash(base);
  EXPECT_EQ(make_scenario(base).hash(), base_hash);
  testing::FieldChanger counter(-1);
  ScenarioDef scratch = base;
  visit_fields(scratch, counter);
  ASSERT_GT(counter.count, 60);  // every key of fields.hpp, element keys included
  std::set<std::uint64_t> seen{base_hash};
  for (long k = 0; k < counter.count; ++k) {
    ScenarioDef changed = base;
    testing::FieldChanger changer(k);
    visit_fields(changed, changer);
    ASSERT_NE(testing::list_fields(changed), testing::list_fields(base)) << changer.changed_key;
    EXPECT_TRUE(seen.insert(scenario_def_hash(changed)).second)
        << "hash did not change (or collided) when changing " << changer.changed_key;
  }
}

TEST(ScenarioHash, DistinguishesValuesMovedBetweenFields) {
  // Same multiset of values in different places must not collide (values are keyed by path).
  ScenarioDef a = paper_scenario_def();
  ScenarioDef b = paper_scenario_def();
  a.policy.deadlock_time_s = 1.5;
  a.policy.escape_time_s = 3.0;
  b.policy.deadlock_time_s = 3.0;
  b.policy.escape_time_s = 1.5;
  EXPECT_NE(scenario_def_hash(a), scenario_def_hash(b));
  ScenarioDef c = paper_scenario_def();
  c.sites.bins.push_back(BinDef{});
  ScenarioDef d = paper_scenario_def();
  d.sites.stations.push_back(StationDef{});
  EXPECT_NE(scenario_def_hash(c), scenario_def_hash(d));
}

TEST(ScenarioHash, HexIsSixteenLowerCaseDigits) {
  const std::string hex = make_scenario(paper_scenario_def()).hash_hex();
  ASSERT_EQ(hex.size(), 16u);
  for (char c : hex) EXPECT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << hex;
}

}  // namespace
}  // namespace endure
