#include <gtest/gtest.h>

#include <cmath>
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
  EXPECT_EQ(s.hash_hex(), "da2dc14a40e3efad");
  EXPECT_EQ(s.hash_hex().size(), 16u);
}

TEST(ScenarioHash, EqualDefsHashEqual) {
  EXPECT_EQ(make_scenario(testing::rich_def()).hash(), make_scenario(testing::rich_def()).hash());
}

// One station, two sites: site 0 (value 2) is 1 m from the station and 1 m from its bin, which is
// sqrt(2) m from the station; site 1 (value 6) is farther on every leg.
ScenarioDef two_site_scene() {
  ScenarioDef def = paper_scenario_def();
  def.sites.stations = {{{0.0, -0.5}}};
  def.sites.treasures = {{{1.0, -0.5}, 2.0}, {{-1.2, -0.5}, 6.0}};
  def.sites.bins = {{{1.0, 0.5}}, {{-1.0, 0.5}}};
  return def;
}

TEST(ValueWeight, IsTheKeyTimesTheCheapestCycleOverTheMeanValue) {
  const ScenarioDef def = two_site_scene();
  const Scenario s = make_scenario(def);
  // Paper rates at the v1 profile's 0.15 m/s: alpha / (v dt) + beta per metre driving empty,
  // plus gamma / (v dt) per metre carrying.
  const double per_iteration_m = 0.15 * def.dt_s;
  const double empty_pct_per_m = 0.01 / per_iteration_m + 0.2;
  const double carry_pct_per_m = 0.02 / per_iteration_m + 0.2;
  const double cycle_pct = empty_pct_per_m * (1.0 + std::sqrt(2.0)) + carry_pct_per_m * 1.0;
  EXPECT_NEAR(s.value_weight_pct(0), def.policy.value_weight * cycle_pct / 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(def.policy.value_weight, 0.12);
}

TEST(ValueWeight, KeepsUtilitiesInProportionWhenEnergyOrValueScalesChange) {
  ScenarioDef def = two_site_scene();
  const double base = make_scenario(def).value_weight_pct(0);
  ScenarioDef values = def;  // ten times the value: a tenth of the weight per value unit
  for (TreasureDef& t : values.sites.treasures) t.value *= 10.0;
  EXPECT_NEAR(make_scenario(values).value_weight_pct(0), base / 10.0, 1e-12);
  ScenarioDef energy = def;  // ten times every drain: ten times the weight
  energy.robots.params.static_drain_pct *= 10.0;
  energy.robots.params.move_drain_pct_per_m *= 10.0;
  energy.robots.params.carry_drain_pct *= 10.0;
  EXPECT_NEAR(make_scenario(energy).value_weight_pct(0), base * 10.0, 1e-12);
}

TEST(ValueWeight, IsPerRobotOnAHeterogeneousTeam) {
  ScenarioDef def = two_site_scene();
  RobotOverrideDef o = testing::override_for(1);
  o.move_drain_pct_per_m = 0.4;  // twice beta: its cycle costs more, so value weighs more
  def.robots.overrides = {o};
  const Scenario s = make_scenario(def);
  EXPECT_GT(s.value_weight_pct(1), s.value_weight_pct(0));
  EXPECT_DOUBLE_EQ(s.value_weight_pct(2), s.value_weight_pct(0));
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
