#include "endure/io/scenario_toml.hpp"

#include <gtest/gtest.h>

#include <toml++/toml.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "endure/core/geometry.hpp"
#include "endure/scenario/scenario.hpp"
#include "scenario/field_list.hpp"

namespace endure {
namespace {

const std::string kScenarios = std::string(ENDURE_SOURCE_DIR) + "/scenarios/";

/// The problems of the InputError that `f` throws (fails the test if it throws none).
template <class F>
std::vector<InputProblem> problems_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

std::vector<InputProblem> parse_problems(const std::string& text) {
  return problems_of([&] { parse_scenario_toml(text, "t.toml"); });
}

std::vector<InputProblem> set_problems(ScenarioDef& def, const std::string& assignment) {
  return problems_of([&] { apply_override(def, assignment); });
}

std::string dump(const std::vector<InputProblem>& problems) {
  std::string out;
  for (const auto& p : problems) out += p.to_string() + "\n";
  return out;
}

/// One problem, with this key, whose message contains `fragment`.
void expect_single(const std::vector<InputProblem>& problems, const std::string& key,
                   const std::string& fragment) {
  ASSERT_EQ(problems.size(), 1u) << dump(problems);
  EXPECT_EQ(problems[0].key, key) << dump(problems);
  EXPECT_NE(problems[0].message.find(fragment), std::string::npos)
      << "wanted \"" << fragment << "\" in: " << dump(problems);
}

// ---- the scenario files ----

TEST(ScenarioFiles, PaperTomlLoadsToExactlyTheEmbeddedPaperScenario) {
  const ScenarioDef loaded = load_scenario_file(kScenarios + "paper.toml");
  EXPECT_EQ(testing::list_fields(loaded), testing::list_fields(paper_scenario_def()));
  EXPECT_EQ(make_scenario(loaded).hash(), make_scenario(paper_scenario_def()).hash());
}

/// Collects the keys (and arrays of tables) of one visited scope.
struct KeyLister {
  std::vector<std::string> keys;
  template <class T>
  void field(std::string_view key, const T&) {
    keys.emplace_back(key);
  }
  template <class E>
  void table_array(std::string_view key, const std::vector<E>&) {
    keys.emplace_back(key);
  }
};

template <class E>
std::vector<std::string> element_keys() {
  KeyLister lister;
  const E element{};
  visit_fields(element, lister);
  return lister.keys;
}

TEST(ScenarioFiles, PaperTomlSpellsOutEveryKey) {
  const toml::table doc = toml::parse_file(kScenarios + "paper.toml");
  KeyLister top;
  const ScenarioDef paper = paper_scenario_def();
  visit_fields(paper, top);
  for (const std::string& key : top.keys)
    EXPECT_TRUE(doc.at_path(key).node() != nullptr) << "paper.toml does not set " << key;
  for (const auto& key : element_keys<TreasureDef>())
    EXPECT_TRUE(doc.at_path("sites.treasures[0]." + key).node()) << key;
  for (const auto& key : element_keys<BinDef>())
    EXPECT_TRUE(doc.at_path("sites.bins[0]." + key).node()) << key;
  // Element keys of empty lists are documented in comments: check the text names them.
  std::ifstream in(kScenarios + "paper.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& key : element_keys<RobotOverrideDef>())
    EXPECT_NE(text.find(key), std::string::npos) << key;
  for (const auto& key : element_keys<DiscObstacleDef>())
    EXPECT_NE(text.find(key), std::string::npos) << key;
  for (const auto& key : element_keys<PolygonObstacleDef>())
    EXPECT_NE(text.find(key), std::string::npos) << key;
}

TEST(ScenarioFiles, ObstacleScenarioIsValidWithSitesClearOfObstacles) {
  const Scenario s = make_scenario(load_scenario_file(kScenarios + "obstacles.toml"));
  const ScenarioDef& d = s.def();
  ASSERT_GE(d.obstacles.discs.size(), 1u);
  ASSERT_GE(d.obstacles.polygons.size(), 1u);
  std::vector<Vec2> sites;
  for (const auto& t : d.sites.treasures) sites.push_back(t.position_m);
  for (const auto& b : d.sites.bins) sites.push_back(b.position_m);
  for (const auto& st : d.sites.stations) sites.push_back(st.position_m);
  const double margin = d.obstacles.clearance_m + d.sites.arrival_radius_m;
  for (Vec2 p : sites) {
    for (const auto& disc : d.obstacles.discs)
      EXPECT_GT(distance(p, disc.center_m) - disc.radius_m, margin) << p.x << "," << p.y;
    for (const auto& poly : d.obstacles.polygons)
      EXPECT_GT(distance_to_polygon(p, poly.vertices_m), margin) << p.x << "," << p.y;
  }
}

TEST(ScenarioFiles, EveryShippedScenarioLoadsAndValidates) {
  std::size_t files = 0, suite = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(kScenarios)) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    if (e.path().parent_path().filename() == "suite") ++suite;
    EXPECT_NO_THROW(make_scenario(load_scenario_file(e.path().string()), e.path().string()))
        << e.path();
  }
  EXPECT_GE(files, 4u + 10u);
  EXPECT_GE(suite, 10u);  // the public scenario suite (scenarios/suite/)
}

TEST(ScenarioFiles, HeterogeneousScenarioGivesRobotsTheirOwnParameters) {
  const Scenario s = make_scenario(load_scenario_file(kScenarios + "heterogeneous.toml"));
  ASSERT_EQ(s.robot_count(), 5u);
  EXPECT_DOUBLE_EQ(s.robot(0).battery_capacity_pct, 100.0);
  EXPECT_DOUBLE_EQ(s.robot(1).max_speed_mps, 0.15);
  EXPECT_DOUBLE_EQ(s.robot(2).battery_capacity_pct, 60.0);
  EXPECT_DOUBLE_EQ(s.robot(2).move_drain_pct_per_m, 0.25);
  EXPECT_DOUBLE_EQ(s.robot(2).static_drain_pct, 0.01);  // not overridden
  EXPECT_DOUBLE_EQ(s.robot(4).charge_pct, 0.1);
  EXPECT_EQ(s.def().sites.treasures.size(), 5u);  // from base = "paper"
}

// ---- base and defaults ----

TEST(ParseScenario, StartsFromBuiltInDefaultsWithoutSites) {
  const ScenarioDef d = parse_scenario_toml("", "empty.toml");
  EXPECT_EQ(testing::list_fields(d), testing::list_fields(ScenarioDef{}));
  EXPECT_TRUE(d.sites.treasures.empty());
}

TEST(ParseScenario, BasePaperStartsFromThePaperScenarioAndListsReplace) {
  const ScenarioDef d = parse_scenario_toml(
      "base = \"paper\"\n[robots]\ncount = 3\n[[sites.stations]]\nposition_m = [0, 0.5]\n", "b");
  EXPECT_EQ(d.robots.count, 3);
  EXPECT_EQ(d.sites.treasures.size(), 5u);
  ASSERT_EQ(d.sites.stations.size(), 1u);
  EXPECT_EQ(d.sites.stations[0].position_m, (Vec2{0.0, 0.5}));
}

TEST(ParseScenario, RejectsAnUnknownBase) {
  expect_single(parse_problems("base = \"papr\"\n"), "base", "expected \"paper\"");
}

// ---- loader errors ----

TEST(LoadScenario, MissingFileNamesThePath) {
  const auto problems = problems_of([] { load_scenario_file("/no/such/dir/x.toml"); });
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].file, "/no/such/dir/x.toml");
  EXPECT_NE(problems[0].message.find("no such file"), std::string::npos);
}

TEST(LoadScenario, MalformedTomlGivesLineAndColumn) {
  const auto problems = parse_problems("seed = 1\n[robots]\ncount = = 4\n");
  ASSERT_EQ(problems.size(), 1u) << dump(problems);
  EXPECT_EQ(problems[0].file, "t.toml");
  EXPECT_NE(problems[0].message.find("line 3, column"), std::string::npos) << dump(problems);
}

TEST(LoadScenario, UnknownKeySuggestsTheClosestKnownKey) {
  expect_single(parse_problems("[robots]\ncout = 5\n"), "robots.cout",
                "did you mean \"robots.count\"?");
  expect_single(parse_problems("[robot]\ncount = 5\n"), "robot", "did you mean \"robots\"?");
  expect_single(parse_problems("[[sites.treasures]]\nposition_m = [0, 0]\nvalu = 3\n"),
                "sites.treasures[0].valu", "did you mean \"sites.treasures[0].value\"?");
  expect_single(parse_problems("[policy]\nname = \"greedy\"\nzzzzzzzzzzzz = 1\n"),
                "policy.zzzzzzzzzzzz", "unknown key");
}

TEST(LoadScenario, AChoiceIsOneOfItsNames) {
  expect_single(
      parse_problems("[safety]\nbarrier_solver = \"fast\"\n"), "safety.barrier_solver",
      "unknown name \"fast\"; expected one of \"dense\", \"clustered\", \"decentralized\"");
  expect_single(parse_problems("[motion]\ncontroller = 3\n"), "motion.controller",
                "\"si_position\", \"unicycle_position\"");
  ScenarioDef d;
  expect_single(set_problems(d, "motion.controller=pid"), "motion.controller",
                "expected one of \"si_position\", \"unicycle_position\"");
  apply_override(d, "safety.barrier_solver=dense");  // a bare word names a choice
  EXPECT_EQ(d.safety.barrier_solver, BarrierSolver::kDense);
  EXPECT_EQ(parse_scenario_toml("[safety]\nbarrier_solver = \"decentralized\"\n", "t")
                .safety.barrier_solver,
            BarrierSolver::kDecentralized);
}

TEST(LoadScenario, TheReplacedBarrierKeysNameTheirReplacement) {
  expect_single(parse_problems("[safety]\nbarrier_mode = \"decentralized\"\n"),
                "safety.barrier_mode", "replaced by safety.barrier_solver");
  expect_single(parse_problems("[safety]\nbarrier_fast_paths = false\n"),
                "safety.barrier_fast_paths", "replaced by safety.barrier_solver = \"dense\"");
  ScenarioDef d;
  expect_single(set_problems(d, "safety.barrier_mode=decentralized"), "safety.barrier_mode",
                "replaced by safety.barrier_solver");
}

TEST(LoadScenario, UnknownKeyNamesItsLine) {
  const auto problems = parse_problems("seed = 3\n\n[comms]\ncomm_range = 2.0\n");
  ASSERT_EQ(problems.size(), 1u) << dump(problems);
  EXPECT_NE(problems[0].message.find("(line 4)"), std::string::npos) << dump(problems);
}

TEST(LoadScenario, WrongTypesAreReportedWithExpectedAndActualType) {
  expect_single(parse_problems("[robots]\ncount = \"five\"\n"), "robots.count",
                "expected an integer, got a string");
  expect_single(parse_problems("[robots]\ncount = 5.0\n"), "robots.count",
                "expected an integer, got a floating-point number");
  expect_single(parse_problems("dt_s = true\n"), "dt_s", "expected a number, got a boolean");
  expect_single(parse_problems("[[sites.bins]]\nposition_m = [1]\n"), "sites.bins[0].position_m",
                "expected [x, y], got 1 elements");
  expect_single(parse_problems("robots = 5\n"), "robots", "expected a table, got an integer");
  expect_single(parse_problems("[sites]\ntreasures = 3\n"), "sites.treasures",
                "expected an array of tables");
  expect_single(parse_problems("[safety]\nbarrier = 1\n"), "safety.barrier", "expected a boolean");
  expect_single(parse_problems("seed = -4\n"), "seed", "must not be negative");
}

TEST(LoadScenario, NonFiniteNumbersAreRejected) {
  expect_single(parse_problems("dt_s = nan\n"), "dt_s", "not a finite number");
  expect_single(parse_problems("[robots]\ninitial_poses = [[0, 0, inf]]\n"), "robots.initial_poses",
                "element 0: element 2: not a finite number");
}

TEST(LoadScenario, ReportsEveryProblemInOnePass) {
  const auto problems = parse_problems(
      "sed = 1\n[robots]\ncount = \"x\"\n[[sites.treasures]]\nvalue = \"big\"\n[polcy]\n");
  EXPECT_EQ(problems.size(), 4u) << dump(problems);
  for (const auto& p : problems) EXPECT_EQ(p.file, "t.toml");
}

TEST(LoadScenario, RefusesOversizedInputBeforeParsing) {
  const std::string big(kMaxScenarioFileBytes + 1, '#');
  expect_single(parse_problems(big), "", "the limit is 8388608");
  const std::string path =
      (std::filesystem::temp_directory_path() / "endure_scen_big_test.toml").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << big;
  }
  const auto problems = problems_of([&] { load_scenario_file(path); });
  std::filesystem::remove(path);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].file, path);
  EXPECT_NE(problems[0].message.find("limit"), std::string::npos);
}

TEST(LoadScenario, RefusesDeepNestingBeforeParsing) {
  const std::string deep = "x = " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  expect_single(parse_problems(deep), "", "nested 5000 deep (line 1)");
  // Brackets inside strings and comments do not count.
  const std::string quoted = "name = \"" + std::string(40, '[') + "\" # " + std::string(40, '{');
  EXPECT_EQ(parse_scenario_toml(quoted, "q").name, std::string(40, '['));
}

// ---- --set ----

TEST(ApplyOverride, SetsScalarsStringsAndBooleans) {
  ScenarioDef d = paper_scenario_def();
  apply_override(d, "robots.count=20");
  apply_override(d, " dt_s = 0.05 ");
  apply_override(d, "policy.name=greedy");  // bare word for a string key
  apply_override(d, "motion.controller=\"unicycle_position\"");
  apply_override(d, "safety.barrier=false");
  apply_override(d, "seed=42");
  apply_override(d, "robots.max_speed_mps=1");  // integer syntax for a float key
  EXPECT_EQ(d.robots.count, 20);
  EXPECT_EQ(d.dt_s, 0.05);
  EXPECT_EQ(d.policy.name, "greedy");
  EXPECT_EQ(d.motion.controller, Controller::kUnicyclePosition);
  EXPECT_FALSE(d.safety.barrier);
  EXPECT_EQ(d.seed, 42u);
  EXPECT_EQ(d.robots.params.max_speed_mps, 1.0);
}

TEST(ApplyOverride, SetsArraysAndElementsOfArraysOfTables) {
  ScenarioDef d = paper_scenario_def();
  apply_override(d, "robots.initial_poses=[[0, 0, 0], [0.5, 0, 1.5]]");
  ASSERT_EQ(d.robots.initial_poses.size(), 2u);
  EXPECT_EQ(d.robots.initial_poses[1], (Pose{0.5, 0.0, 1.5}));
  apply_override(d, "sites.treasures[2].value=4");
  EXPECT_EQ(d.sites.treasures[2].value, 4.0);
  apply_override(d, "sites.treasures[1].position_m=[0.1, 0.2]");
  EXPECT_EQ(d.sites.treasures[1].position_m, (Vec2{0.1, 0.2}));
  apply_override(d, "sites.bins[5].position_m=[1.3, -0.7]");  // index == size appends
  ASSERT_EQ(d.sites.bins.size(), 6u);
  EXPECT_EQ(d.sites.bins[5].position_m, (Vec2{1.3, -0.7}));
  apply_override(d, "robots.overrides[0]={robot = 1, max_speed_mps = 0.1}");
  ASSERT_EQ(d.robots.overrides.size(), 1u);
  EXPECT_EQ(d.robots.overrides[0].robot, 1);
  EXPECT_EQ(d.robots.overrides[0].max_speed_mps, 0.1);
  EXPECT_FALSE(d.robots.overrides[0].charge_pct.has_value());
  apply_override(d, "robots.overrides[0].charge_pct=0.8");
  EXPECT_EQ(d.robots.overrides[0].charge_pct, 0.8);
  apply_override(d, "sites.stations=[{position_m = [0, 0.5]}]");
  ASSERT_EQ(d.sites.stations.size(), 1u);
  EXPECT_EQ(d.sites.stations[0].position_m, (Vec2{0.0, 0.5}));
  apply_override(d, "obstacles.polygons[0].vertices_m=[[0.3,0.3],[0.5,0.3],[0.4,0.5]]");
  ASSERT_EQ(d.obstacles.polygons.size(), 1u);
  EXPECT_EQ(d.obstacles.polygons[0].vertices_m.size(), 3u);
}

TEST(ApplyOverride, ReportsErrorsWithTheKeyPath) {
  ScenarioDef d = paper_scenario_def();
  const ScenarioDef before = d;
  expect_single(set_problems(d, "robots.cout=3"), "robots.cout", "did you mean \"robots.count\"?");
  expect_single(set_problems(d, "robots.count=abc"), "robots.count", "not a TOML value");
  expect_single(set_problems(d, "robots.count=2.5"), "robots.count", "expected an integer");
  expect_single(set_problems(d, "dt_s=inf"), "dt_s", "not a finite number");
  expect_single(set_problems(d, "sites.treasures[9].value=1"), "sites.treasures[9].value",
                "index 9 is out of range: the list has 5 elements");
  expect_single(set_problems(d, "sites.treasures[x].value=1"), "sites.treasures[x].value",
                "expected sites.treasures[index]");
  expect_single(set_problems(d, "sites.treasures[0].valu=1"), "sites.treasures[0].valu",
                "did you mean \"sites.treasures[0].value\"?");
  expect_single(set_problems(d, "robots=5"), "robots", "names a table");
  expect_single(set_problems(d, "robots.count"), "robots.count", "expected key=value");
  expect_single(set_problems(d, "robots.count=1\nseed=3"), "robots.count",
                "expected a single TOML value");
  // A failed append leaves no half-made element; a failed set changes nothing.
  expect_single(set_problems(d, "sites.bins[5].position_m=[1]"), "sites.bins[5].position_m",
                "expected [x, y]");
  EXPECT_EQ(testing::list_fields(d), testing::list_fields(before));
}

TEST(ApplyOverrides, CollectsEveryProblemUnderTheSetSource) {
  ScenarioDef d = paper_scenario_def();
  const auto problems = problems_of([&] {
    apply_overrides(d, {"robots.count=7", "nope=1", "dt_s=\"fast\"", "policy.name=cbaa"});
  });
  ASSERT_EQ(problems.size(), 2u) << dump(problems);
  EXPECT_EQ(problems[0].file, "--set");
  EXPECT_EQ(problems[0].key, "nope");
  EXPECT_EQ(problems[1].key, "dt_s");
  EXPECT_EQ(problems[1].to_string(), "--set: dt_s: expected a number, got a string");
}

// ---- writer ----

TEST(ToToml, RoundTripsEveryFieldExactly) {
  ScenarioDef d = testing::rich_def();
  testing::FieldChanger change_all(-1);
  visit_fields(d, change_all);
  d.name = "quote \" backslash \\ newline \n tab \t bell \x07 unicode \xc3\xa9";
  d.dt_s = 0.1 + 0.2;  // not the shortest decimal of anything simple
  d.policy.value_weight = 1e-300;
  d.sites.arrival_radius_m = 5e-324;  // denormal
  d.comms.comm_range_m = 123456789012345.0;
  d.robots.params.static_drain_pct = -0.0;
  d.seed = 9223372036854775807u;
  const std::string text = to_toml(d);
  const ScenarioDef back = parse_scenario_toml(text, "roundtrip");
  EXPECT_EQ(testing::list_fields(back), testing::list_fields(d)) << text;
  EXPECT_EQ(to_toml(back), text);
}

TEST(ToToml, RoundTripsDefaultsAndThePaperScenario) {
  for (const ScenarioDef& d : {ScenarioDef{}, paper_scenario_def()}) {
    const ScenarioDef back = parse_scenario_toml(to_toml(d), "roundtrip");
    EXPECT_EQ(testing::list_fields(back), testing::list_fields(d));
    EXPECT_EQ(scenario_def_hash(back), scenario_def_hash(d));
  }
}

TEST(ToToml, EmptiesAListEvenOverAPaperBase) {
  ScenarioDef d = paper_scenario_def();
  d.sites.treasures.clear();
  const ScenarioDef back = parse_scenario_toml("base = \"paper\"\n" + to_toml(d), "b");
  EXPECT_TRUE(back.sites.treasures.empty());
}

}  // namespace
}  // namespace endure
