#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "endure/scenario/scenario.hpp"
#include "scenario/field_list.hpp"

namespace endure {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Case {
  std::string what;
  std::function<void(ScenarioDef&)> mutate;
  std::string key;      // the key path the problem must name
  std::string message;  // a fragment of its message
};

bool has_problem(const std::vector<InputProblem>& problems, const std::string& key,
                 const std::string& fragment) {
  for (const auto& p : problems)
    if (p.key == key && p.message.find(fragment) != std::string::npos) return true;
  return false;
}

std::string dump(const std::vector<InputProblem>& problems) {
  std::string out;
  for (const auto& p : problems) out += "  " + p.to_string() + "\n";
  return out.empty() ? "  (no problems)\n" : out;
}

TEST(Validate, PaperAndRichScenariosAreValid) {
  EXPECT_EQ(dump(validate(paper_scenario_def())), dump({}));
  EXPECT_EQ(dump(validate(testing::rich_def())), dump({}));
}

TEST(Validate, ReportsEveryKindOfProblemWithItsKeyPath) {
  const std::vector<Case> cases = {
      {"no robots", [](ScenarioDef& d) { d.robots.count = 0; }, "robots.count", "[1, 100000]"},
      {"negative robots", [](ScenarioDef& d) { d.robots.count = -3; }, "robots.count", "got -3"},
      {"absurd robots", [](ScenarioDef& d) { d.robots.count = 100001; }, "robots.count",
       "[1, 100000]"},
      {"negative iterations", [](ScenarioDef& d) { d.iterations = -1; }, "iterations",
       "[0, 1000000000]"},
      {"absurd iterations", [](ScenarioDef& d) { d.iterations = 2000000000; }, "iterations",
       "[0, 1000000000]"},
      {"zero dt", [](ScenarioDef& d) { d.dt_s = 0.0; }, "dt_s", "must be positive"},
      {"seed too big for TOML", [](ScenarioDef& d) { d.seed = ~std::uint64_t{0}; }, "seed",
       "TOML integer"},
      {"empty name", [](ScenarioDef& d) { d.name.clear(); }, "name", "empty"},
      {"unknown profile", [](ScenarioDef& d) { d.robotarium_profile = "v3"; }, "robotarium_profile",
       "\"v3\""},
      {"unknown policy", [](ScenarioDef& d) { d.policy.name = "random"; }, "policy.name",
       "\"energy-aware\", \"greedy\", \"cbaa\", \"centralized\""},
      {"empty arena x", [](ScenarioDef& d) { d.arena.x_max_m = d.arena.x_min_m; }, "arena.x_max_m",
       "arena is empty"},
      {"empty arena y", [](ScenarioDef& d) { d.arena.y_min_m = 2.0; }, "arena.y_max_m",
       "arena is empty"},
      {"zero speed", [](ScenarioDef& d) { d.robots.params.max_speed_mps = 0.0; },
       "robots.max_speed_mps", "must be positive"},
      {"negative capacity", [](ScenarioDef& d) { d.robots.params.battery_capacity_pct = -5; },
       "robots.battery_capacity_pct", "must be positive"},
      {"negative drain", [](ScenarioDef& d) { d.robots.params.move_drain_pct_per_m = -1; },
       "robots.move_drain_pct_per_m", "must not be negative"},
      {"zero charge", [](ScenarioDef& d) { d.robots.params.charge_pct = 0; }, "robots.charge_pct",
       "must be positive"},
      {"initial above capacity", [](ScenarioDef& d) { d.robots.params.initial_energy_pct = 120; },
       "robots.initial_energy_pct", "above battery_capacity_pct"},
      {"NaN scalar", [](ScenarioDef& d) { d.policy.value_weight = kNaN; }, "policy.value_weight",
       "not a finite number"},
      {"NaN in an element", [](ScenarioDef& d) { d.sites.stations[1].position_m.y = kNaN; },
       "sites.stations[1].position_m", "not a finite number"},
      {"inf in a pose list",
       [](ScenarioDef& d) {
         d.robots.initial_poses.assign(5, Pose{});
         d.robots.initial_poses[3].theta = INFINITY;
       },
       "robots.initial_poses", "not a finite number"},
      {"override of a missing robot",
       [](ScenarioDef& d) { d.robots.overrides = {testing::override_for(5)}; },
       "robots.overrides[0].robot", "does not exist"},
      {"negative override robot",
       [](ScenarioDef& d) { d.robots.overrides = {testing::override_for(-1)}; },
       "robots.overrides[0].robot", "does not exist"},
      {"robot overridden twice",
       [](ScenarioDef& d) {
         d.robots.overrides = {testing::override_for(1), testing::override_for(1)};
       },
       "robots.overrides[1].robot", "twice"},
      {"override value out of range",
       [](ScenarioDef& d) {
         RobotOverrideDef o = testing::override_for(1);
         o.max_speed_mps = -0.1;
         d.robots.overrides = {o};
       },
       "robots.overrides[0].max_speed_mps", "must be positive"},
      {"override capacity below default initial energy",
       [](ScenarioDef& d) {
         RobotOverrideDef o = testing::override_for(1);
         o.battery_capacity_pct = 50.0;
         d.robots.overrides = {o};
       },
       "robots.overrides[0].initial_energy_pct", "above battery_capacity_pct 50"},
      {"pose count mismatch",
       [](ScenarioDef& d) {
         d.robots.initial_poses = {Pose{}, Pose{}};
       },
       "robots.initial_poses", "has 2 poses but robots.count is 5"},
      {"pose outside arena",
       [](ScenarioDef& d) {
         d.robots.initial_poses.assign(5, Pose{});
         d.robots.initial_poses[4] = {2.0, 0.0, 0.0};
       },
       "robots.initial_poses[4]", "outside the arena"},
      {"too crowded to place", [](ScenarioDef& d) { d.robots.count = 1000; },
       "robots.min_spacing_m", "cannot place 1000 robots"},
      {"placement tiles along one axis only",
       [](ScenarioDef& d) { d.robots.placement_tiles_x = 2; }, "robots.placement_tiles_y",
       "must be 0 exactly when robots.placement_tiles_x is"},
      {"more placement tiles than robots",
       [](ScenarioDef& d) {
         d.robots.placement_tiles_x = 3;
         d.robots.placement_tiles_y = 2;
       },
       "robots.placement_tiles_x", "gives 6 tiles for 5 robots"},
      {"negative placement tiles",
       [](ScenarioDef& d) {
         d.robots.placement_tiles_x = -1;
         d.robots.placement_tiles_y = -1;
       },
       "robots.placement_tiles_x", "must be in [0, 100000], got -1"},
      {"too crowded for one placement tile",
       [](ScenarioDef& d) {
         d.robots.count = 150;
         d.robots.placement_tiles_x = 10;
         d.robots.placement_tiles_y = 10;
       },
       "robots.min_spacing_m",
       "cannot place 150 robots 0.2 m apart in the arena's placement tiles"},
      {"treasure outside arena",
       [](ScenarioDef& d) {
         d.sites.treasures[2].position_m = {0, -1.2};
       },
       "sites.treasures[2].position_m", "outside the arena"},
      {"bin outside arena",
       [](ScenarioDef& d) {
         d.sites.bins[0].position_m = {-1.7, 0};
       },
       "sites.bins[0].position_m", "outside the arena"},
      {"station inside a disc",
       [](ScenarioDef& d) {
         d.obstacles.discs = {{{1.3, 0.8}, 0.2}};
       },
       "sites.stations[1].position_m", "inside obstacles.discs[0]"},
      {"treasure inside a polygon",
       [](ScenarioDef& d) {
         d.obstacles.polygons = {{{{0.7, -0.1}, {0.9, -0.1}, {0.9, 0.1}, {0.7, 0.1}}}};
       },
       "sites.treasures[3].position_m", "inside obstacles.polygons[0]"},
      {"polygon with two vertices",
       [](ScenarioDef& d) {
         d.obstacles.polygons = {{{{0.1, 0.1}, {0.2, 0.2}}}};
       },
       "obstacles.polygons[0].vertices_m", "at least 3 vertices, got 2"},
      {"degenerate polygon",
       [](ScenarioDef& d) {
         d.obstacles.polygons = {{{{0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}}}};
       },
       "obstacles.polygons[0].vertices_m", "zero area"},
      {"zero disc radius",
       [](ScenarioDef& d) {
         d.obstacles.discs = {{{0.5, 0.5}, 0.0}};
       },
       "obstacles.discs[0].radius_m", "must be positive"},
      {"no treasures", [](ScenarioDef& d) { d.sites.treasures.clear(); }, "sites.treasures",
       "at least one treasure"},
      {"no bins", [](ScenarioDef& d) { d.sites.bins.clear(); }, "sites.bins",
       "at least one collection bin"},
      {"no stations", [](ScenarioDef& d) { d.sites.stations.clear(); }, "sites.stations",
       "at least one recharging station"},
      {"negative value", [](ScenarioDef& d) { d.sites.treasures[0].value = -1; },
       "sites.treasures[0].value", "must not be negative"},
      {"zero arrival radius", [](ScenarioDef& d) { d.sites.arrival_radius_m = 0; },
       "sites.arrival_radius_m", "must be positive"},
      {"zero comm range", [](ScenarioDef& d) { d.comms.comm_range_m = 0; }, "comms.comm_range_m",
       "must be positive"},
      {"no exchange rounds", [](ScenarioDef& d) { d.comms.rounds_per_iteration = 0; },
       "comms.rounds_per_iteration", "[1, 1000]"},
      {"drop probability above 1", [](ScenarioDef& d) { d.comms.drop_probability = 1.5; },
       "comms.drop_probability", "[0, 1]"},
      {"negative delay", [](ScenarioDef& d) { d.comms.delay_rounds = -1; }, "comms.delay_rounds",
       "got -1"},
      {"negative record horizon", [](ScenarioDef& d) { d.comms.record_horizon_hops = -1; },
       "comms.record_horizon_hops", "got -1"},
      {"E_min above 100", [](ScenarioDef& d) { d.policy.min_energy_pct = 101; },
       "policy.min_energy_pct", "[0, 100]"},
      {"deadlock noise above pi", [](ScenarioDef& d) { d.policy.deadlock_noise_rad = 4; },
       "policy.deadlock_noise_rad", "[0, 3.141592653589793]"},
      {"greedy target below threshold",
       [](ScenarioDef& d) { d.policy.greedy_charge_target_pct = 20; },
       "policy.greedy_charge_target_pct", "above greedy_low_battery_pct"},
      {"zero escape time", [](ScenarioDef& d) { d.policy.escape_time_s = 0; },
       "policy.escape_time_s", "must be positive"},
      {"failure of a robot that does not exist",
       [](ScenarioDef& d) {
         d.faults.robot_failures = {{0, 1.0}, {5, 2.0}};
       },
       "faults.robot_failures[1].robot", "robot 5 does not exist (robots.count is 5)"},
      {"failure before the start",
       [](ScenarioDef& d) {
         d.faults.robot_failures = {{1, -2.0}};
       },
       "faults.robot_failures[0].at_s", "must not be negative"},
      {"negative failure rate", [](ScenarioDef& d) { d.faults.robot_failure_rate_per_s = -0.1; },
       "faults.robot_failure_rate_per_s", "must not be negative"},
      {"outage of a station that does not exist",
       [](ScenarioDef& d) {
         d.faults.station_outages = {{2, 0.0, 5.0}};
       },
       "faults.station_outages[0].station", "station 2 does not exist (there are 2 stations)"},
      {"outage that ends before it starts",
       [](ScenarioDef& d) {
         d.faults.station_outages = {{0, 10.0, 10.0}};
       },
       "faults.station_outages[0].until_s", "must be after from_s (10)"},
      {"dt of 1e308 (every position turns inf)", [](ScenarioDef& d) { d.dt_s = 1e308; }, "dt_s",
       "magnitude 1e+308 is above the limit of 1000000000"},
      {"dt above a second", [](ScenarioDef& d) { d.dt_s = 2.0; }, "dt_s", "must be at most 1 s"},
      {"absurd speed", [](ScenarioDef& d) { d.robots.params.max_speed_mps = 1e12; },
       "robots.max_speed_mps", "above the limit of 1000000000"},
      {"absurd treasure value", [](ScenarioDef& d) { d.sites.treasures[1].value = 1e300; },
       "sites.treasures[1].value", "above the limit"},
      {"arena beyond the coordinate limit", [](ScenarioDef& d) { d.arena.x_max_m = 2e6; },
       "arena.x_max_m", "must be in [-1000000, 1000000] m, got 2000000"},
      {"bowtie polygon (crossing edges, non-zero area)",
       [](ScenarioDef& d) {
         d.obstacles.polygons = {{{{0.1, 0.1}, {0.5, 0.1}, {0.1, 0.4}, {0.5, 0.5}}}};
       },
       "obstacles.polygons[0].vertices_m", "not simple: edges 1-2 and 3-0 cross"},
      {"pentagram",
       [](ScenarioDef& d) {
         std::vector<Vec2> star;
         for (int k = 0; k < 5; ++k)
           star.push_back(
               {0.3 * std::cos(4.0 * M_PI * k / 5.0), 0.5 + 0.3 * std::sin(4.0 * M_PI * k / 5.0)});
         d.obstacles.polygons = {{star}};
       },
       "obstacles.polygons[0].vertices_m", "not simple"},
      {"a vertex touching another edge",
       [](ScenarioDef& d) {
         d.obstacles.polygons = {{{{0.0, 0.3}, {0.4, 0.3}, {0.4, 0.6}, {0.2, 0.3}, {0.0, 0.6}}}};
       },
       "obstacles.polygons[0].vertices_m", "not simple"},
      {"a repeated vertex",
       [](ScenarioDef& d) {
         d.obstacles.polygons = {{{{0.1, 0.1}, {0.5, 0.1}, {0.5, 0.1}, {0.3, 0.4}}}};
       },
       "obstacles.polygons[0].vertices_m", "vertices 1 and 2 coincide"},
      {"an edge folding back",
       [](ScenarioDef& d) {
         d.obstacles.polygons = {{{{0.1, 0.1}, {0.5, 0.1}, {0.3, 0.1}, {0.3, 0.4}}}};
       },
       "obstacles.polygons[0].vertices_m", "folds back"},
      {"a polygon over the vertex limit",
       [](ScenarioDef& d) {
         std::vector<Vec2> ring;
         for (int k = 0; k < 10001; ++k)
           ring.push_back({0.2 * std::cos(2.0 * M_PI * k / 10001.0),
                           0.5 + 0.2 * std::sin(2.0 * M_PI * k / 10001.0)});
         d.obstacles.polygons = {{ring}};
       },
       "obstacles.polygons[0].vertices_m", "has 10001 vertices; the limit is 10000"},
      {"more obstacle corners than the path planner can take",
       [](ScenarioDef& d) {
         d.arena = {-100.0, 100.0, -100.0, 100.0};
         for (int k = 0; k < 2000; ++k)
           d.obstacles.discs.push_back({{-90.0 + 2.0 * (k % 90), 5.0 + 2.0 * (k / 90)}, 0.05});
       },
       "obstacles",
       "about 32000 corners (16 per disc, vertices + 8 per polygon), the largest 16; the path "
       "planner's work, corners^2 x the largest, is about 1.6e+10, over its limit of 1e+10"},
      {"a polygon too large for the path planner",
       [](ScenarioDef& d) {
         d.arena = {-100.0, 100.0, -100.0, 100.0};
         std::vector<Vec2> ring;
         for (int k = 0; k < 3000; ++k)
           ring.push_back({50.0 + 2.0 * std::cos(2.0 * M_PI * k / 3000.0),
                           50.0 + 2.0 * std::sin(2.0 * M_PI * k / 3000.0)});
         d.obstacles.polygons = {{ring}};
       },
       "obstacles", "the largest 3008; the path planner's work"},
      {"a dense team at no spacing",
       [](ScenarioDef& d) {
         d.robots.count = 10000;
         d.robots.min_spacing_m = 0.0;
       },
       "robots.count", "10000 robots do not fit the 3.2 m x 2 m arena"},
      {"a dense team at a tiny spacing",
       [](ScenarioDef& d) {
         d.robots.count = 500;
         d.robots.min_spacing_m = 0.01;
       },
       "robots.count", "it holds at most 221"},
      {"one robot more than a square of the safety distance each",
       [](ScenarioDef& d) {
         d.robots.count = 222;
         d.robots.min_spacing_m = 0.0;
       },
       "robots.count", "222 robots do not fit"},
      {"a communication range that makes every robot of a large team a neighbour",
       [](ScenarioDef& d) {
         d = scaled_paper_scenario_def(20000);
         d.comms.comm_range_m = 1e6;
       },
       "comms.comm_range_m", "pairs of the 20000 robots neighbours in this arena; the limit"},
      {"outage starting before the run",
       [](ScenarioDef& d) {
         d.faults.station_outages = {{0, -1.0, 10.0}};
       },
       "faults.station_outages[0].from_s", "must not be negative"},
  };
  for (const Case& c : cases) {
    ScenarioDef def = paper_scenario_def();
    c.mutate(def);
    const auto problems = validate(def);
    EXPECT_TRUE(has_problem(problems, c.key, c.message))
        << c.what << ": expected " << c.key << ": ..." << c.message << "...; got\n"
        << dump(problems);
  }
}

TEST(Validate, TeamsUpToTheDensityAndCommunicationLimitsAreAccepted) {
  ScenarioDef dense = paper_scenario_def();
  dense.robots.count = 221;  // one robot per 0.17 m x 0.17 m square of the paper arena
  dense.robots.min_spacing_m = 0.0;
  EXPECT_TRUE(validate(dense).empty()) << dump(validate(dense));
  ScenarioDef everyone = paper_scenario_def();
  everyone.comms.comm_range_m = 1e9;  // a small team may all hear each other
  EXPECT_TRUE(validate(everyone).empty()) << dump(validate(everyone));
  ScenarioDef large = scaled_paper_scenario_def(20000);  // the paper's density, range 1 m
  EXPECT_TRUE(validate(large).empty()) << dump(validate(large));
  ScenarioDef field = paper_scenario_def();  // 1000 small discs: the planner's largest field
  field.arena = {-20.0, 20.0, -13.0, 13.0};
  for (int k = 0; k < 1000; ++k)
    field.obstacles.discs.push_back({{-19.5 + (k % 40), -12.0 + (k / 40)}, 0.05});
  EXPECT_TRUE(validate(field).empty()) << dump(validate(field));
}

TEST(Validate, SimplePolygonsOfEveryShapeAreAccepted) {
  const std::vector<std::vector<Vec2>> shapes = {
      {{-0.4, -0.45}, {0.4, -0.45}, {0.4, -0.35}, {-0.4, -0.35}},                // rectangle
      {{0.0, 0.3}, {0.2, 0.6}, {0.4, 0.3}},                                      // clockwise
      {{0.0, 0.3}, {0.4, 0.3}, {0.4, 0.4}, {0.1, 0.4}, {0.1, 0.7}, {0.0, 0.7}},  // concave L
      {{0.0, 0.3}, {0.2, 0.3}, {0.4, 0.3}, {0.4, 0.6}, {0.0, 0.6}}};             // collinear vertex
  for (const auto& shape : shapes) {
    ScenarioDef def = paper_scenario_def();
    def.obstacles.polygons = {{shape}};
    std::vector<InputProblem> polygon_problems;
    for (const InputProblem& p : validate(def))
      if (p.key.rfind("obstacles.", 0) == 0) polygon_problems.push_back(p);
    EXPECT_EQ(dump(polygon_problems), dump({})) << shape.size() << " vertices";
  }
}

TEST(Validate, AHugeArenaIsReportedOnTheArenaInReadableNumbers) {
  ScenarioDef def = paper_scenario_def();
  def.arena.x_min_m = -1e308;
  def.arena.x_max_m = 1e308;
  const auto problems = validate(def);
  EXPECT_TRUE(has_problem(problems, "arena.x_min_m", "magnitude 1e+308")) << dump(problems);
  EXPECT_TRUE(has_problem(problems, "arena.x_max_m", "magnitude 1e+308")) << dump(problems);
  for (const InputProblem& p : problems) {
    // The placement check would compute with an infinite width; it must stay silent.
    EXPECT_NE(p.key, "robots.min_spacing_m") << dump(problems);
    EXPECT_NE(p.key, "robots.count") << dump(problems);
    EXPECT_LT(p.message.size(), 200u) << p.message;
  }
}

TEST(Validate, NaNIsReportedOnceNotAlsoAsOutOfRange) {
  ScenarioDef def = paper_scenario_def();
  def.dt_s = kNaN;
  const auto problems = validate(def);
  ASSERT_EQ(problems.size(), 1u) << dump(problems);
  EXPECT_EQ(problems[0].key, "dt_s");
}

TEST(Validate, CollectsAllProblemsAtOnceAndNamesTheFile) {
  ScenarioDef def = paper_scenario_def();
  def.robots.count = 0;
  def.comms.comm_range_m = -1;
  def.sites.bins[3].position_m = {5, 5};
  const auto problems = validate(def, "my.toml");
  EXPECT_EQ(problems.size(), 3u) << dump(problems);
  for (const auto& p : problems) EXPECT_EQ(p.file, "my.toml");
  EXPECT_EQ(problems.back().to_string().rfind("my.toml: ", 0), 0u);
}

TEST(Validate, AcceptsHeterogeneousOverridesWithinTheirOwnCapacity) {
  ScenarioDef def = paper_scenario_def();
  RobotOverrideDef o = testing::override_for(3);
  o.battery_capacity_pct = 60.0;
  o.initial_energy_pct = 60.0;
  def.robots.overrides = {o};
  EXPECT_EQ(dump(validate(def)), dump({}));
}

}  // namespace
}  // namespace endure
