// The energy reasoning of the energy-aware policy on hand-built inputs: the recharging planner
// (paper Algorithm 1, docs/paper-map.md) and treasure utility and feasibility (paper eqs. 1-2).
#include "endure/policy/energy_planning.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "endure/core/rng.hpp"
#include "endure/energy/energy.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "support/scenes.hpp"

namespace endure {
namespace {

// Five robots, two stations; task and recharge averages chosen so episode energy is 30%:
// ratio = ceil(250 / 100) = 3, episode_energy = 3 * 10.
RechargeInputs team_inputs() {
  RechargeInputs in;
  in.energy_pct = 60.0;
  in.capacity_pct = 100.0;
  in.min_energy_pct = 20.0;
  in.to_station_pct = 8.0;
  in.arrival_reserve_pct = 5.0;
  in.wait_pct = 0.0;
  in.alive_robots = 5;
  in.stations = 2;
  in.free_stations = 1;
  in.rank = 0;
  in.any_feasible_task = true;
  in.estimates.avg_task_energy_pct = 10.0;
  in.estimates.avg_task_iterations = 100.0;
  in.estimates.avg_recharge_iterations = 250.0;
  return in;
}

TEST(PlanRecharge, ARobotAtEMinChargesNowEvenWithAFeasibleTask) {
  RechargeInputs in = team_inputs();
  in.energy_pct = 20.0;
  in.rank = 4;  // last in line: only the floor can send it
  const RechargeDecision d = plan_recharge(in);
  EXPECT_TRUE(d.forced);
  EXPECT_TRUE(d.charge_now);
  EXPECT_FALSE(d.park);
}

TEST(PlanRecharge, ARobotWithNoTaskLeftGoesAtTheLastSafeMomentNotBefore) {
  RechargeInputs in = team_inputs();
  in.any_feasible_task = false;
  in.rank = 3;  // episode 2: its turn has not come
  in.wait_pct = 4.0;
  // Last safe moment: to_station 8 + reserve 5 + wait 4 + margin 5 = 22.
  in.energy_pct = 22.0;
  RechargeDecision d = plan_recharge(in);
  EXPECT_TRUE(d.forced);
  EXPECT_TRUE(d.charge_now);
  in.energy_pct = 22.5;
  d = plan_recharge(in);
  EXPECT_FALSE(d.charge_now);
  EXPECT_TRUE(d.park);
}

TEST(PlanRecharge, ARobotWithFeasibleTasksWaits) {
  RechargeInputs in = team_inputs();
  in.energy_pct = 35.0;
  const RechargeDecision d = plan_recharge(in);
  EXPECT_FALSE(d.charge_now);
  EXPECT_FALSE(d.forced);
  EXPECT_FALSE(d.park);
}

TEST(PlanRecharge, NoFeasibleTaskAndAFreeStationChargesALaterEpisodeParks) {
  RechargeInputs in = team_inputs();
  in.any_feasible_task = false;
  in.energy_pct = 60.0;
  in.rank = 0;  // rank 0 < free_stations 1: episode 0
  RechargeDecision d = plan_recharge(in);
  EXPECT_EQ(d.episode, 0);
  EXPECT_TRUE(d.charge_now);
  EXPECT_FALSE(d.forced);
  EXPECT_FALSE(d.park);

  in.rank = 1;  // episode 1 + (1 - 1) / 2 = 1
  d = plan_recharge(in);
  EXPECT_EQ(d.episode, 1);
  EXPECT_FALSE(d.charge_now);
  EXPECT_TRUE(d.park);

  in.rank = 3;  // episode 1 + (3 - 1) / 2 = 2, predicted 60 - 2 * 30
  d = plan_recharge(in);
  EXPECT_EQ(d.episode, 2);
  EXPECT_DOUBLE_EQ(d.predicted_pct, 0.0);
  EXPECT_TRUE(d.park);
}

TEST(PlanRecharge, AFullRobotWithNothingToDoDoesNotQueueForAPad) {
  RechargeInputs in = team_inputs();
  in.any_feasible_task = false;
  in.energy_pct = 99.0;  // above E_max - margin: charging would waste the station
  const RechargeDecision d = plan_recharge(in);
  EXPECT_FALSE(d.charge_now);
  EXPECT_TRUE(d.park);
}

TEST(PlanRecharge, ChargesOnlyAsMuchAsLastsUntilItsNextTurn) {
  RechargeInputs in = team_inputs();
  // episodes = ceil(5 / 2) = 3; episode_energy = 30: 20 + 8 + 90 = 118, capped at E_max.
  RechargeDecision d = plan_recharge(in);
  EXPECT_DOUBLE_EQ(d.episode_energy_pct, 30.0);
  EXPECT_DOUBLE_EQ(d.charge_to_pct, 100.0);
  // Cheaper tasks: episode energy 15, so 20 + 8 + 3 * 15 = 73.
  in.estimates.avg_task_energy_pct = 5.0;
  d = plan_recharge(in);
  EXPECT_DOUBLE_EQ(d.episode_energy_pct, 15.0);
  EXPECT_DOUBLE_EQ(d.charge_to_pct, 73.0);
  // One station for the five: 5 episodes, 20 + 8 + 75 = 103, capped.
  in.stations = 1;
  d = plan_recharge(in);
  EXPECT_DOUBLE_EQ(d.charge_to_pct, 100.0);
  // Three robots on two stations: 2 episodes, 20 + 8 + 30 = 58.
  in.stations = 2;
  in.alive_robots = 3;
  d = plan_recharge(in);
  EXPECT_DOUBLE_EQ(d.charge_to_pct, 58.0);
}

// Hand computation of the paper's literal energy model at the v1 cruise speed (0.15 m/s, dt 0.033
// s).
struct PaperRates {
  double iterations_per_m = 1.0 / (0.15 * 0.033);
  double alpha = 0.1, beta = 2.0, gamma = 0.1;
  double empty_pct_per_m() const { return alpha * iterations_per_m + beta; }
  double loaded_pct_per_m() const { return (alpha + gamma) * iterations_per_m + beta; }
};

TEST(EvaluateTreasures, UtilityIsValueWeightTimesValueMinusReachAndCarryEnergy) {
  const Scenario scenario = make_scenario(test::with_literal_rates(paper_scenario_def()));
  const PathPlanner planner(scenario.def().arena, scenario.def().obstacles);
  ASSERT_DOUBLE_EQ(cruise_speed_mps(scenario, 0), 0.15);
  const PaperRates k;
  std::vector<TreasureOption> options;
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.5}, 100.0, 0.0, options);
  ASSERT_EQ(options.size(), 5u);
  // Treasure 0 at (0, 0), value 5, nearest bin (-0.5, -0.7), that bin's station (-1.3, 0.8).
  const double tau = 0.5 * k.empty_pct_per_m();
  const double carry = std::sqrt(0.5 * 0.5 + 0.7 * 0.7) * k.loaded_pct_per_m();
  const double reserve = std::sqrt(0.8 * 0.8 + 1.5 * 1.5) * k.empty_pct_per_m();
  EXPECT_NEAR(options[0].tau_pct, tau, 1e-9);
  EXPECT_NEAR(options[0].carry_pct, carry, 1e-9);
  EXPECT_NEAR(options[0].reserve_pct, reserve, 1e-9);
  const double w = scenario.value_weight_pct(0);  // energy-% per value unit
  EXPECT_GT(w, 0.0);
  EXPECT_NEAR(options[0].utility, w * 5.0 - (tau + carry), 1e-9);
  EXPECT_TRUE(options[0].feasible);  // 100 >= 11.1 + 36.5 + 37.7 + 5
  // Treasure 1 at (0, 0.8), value 7, nearest bin (-0.5, -0.7): worth more but farther to carry.
  const double tau1 = 0.3 * k.empty_pct_per_m();
  const double carry1 = std::sqrt(0.5 * 0.5 + 1.5 * 1.5) * k.loaded_pct_per_m();
  EXPECT_NEAR(options[1].utility, w * 7.0 - (tau1 + carry1), 1e-9);
  EXPECT_FALSE(options[1].feasible);  // the carry alone costs 67%
}

TEST(EvaluateTreasures, FeasibleExactlyWhenTheTripLeavesTheWayToAStationAndTheReserve) {
  const Scenario scenario = make_scenario(test::with_literal_rates(paper_scenario_def()));
  const PathPlanner planner(scenario.def().arena, scenario.def().obstacles);
  std::vector<TreasureOption> options;
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.5}, 100.0, 0.0, options);
  const TreasureOption& o = options[0];
  const double need = o.tau_pct + o.carry_pct + o.reserve_pct + 5.0;  // arrival_reserve_pct
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.5}, need + 1e-9, 0.0, options);
  EXPECT_TRUE(options[0].feasible);
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.5}, need - 0.01, 0.0, options);
  EXPECT_FALSE(options[0].feasible);
  // An expected wait at the station is kept in reserve too.
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.5}, need + 1.0, 2.0, options);
  EXPECT_FALSE(options[0].feasible);
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.5}, need + 2.0 + 1e-9, 2.0, options);
  EXPECT_TRUE(options[0].feasible);
}

TEST(EvaluateTreasures, AtEMinNoTaskIsFeasibleHoweverCheap) {
  ScenarioDef def = paper_scenario_def();  // at the paper's rates the trip costs under 10%
  const Scenario scenario = make_scenario(def);
  const PathPlanner planner(def.arena, def.obstacles);
  std::vector<TreasureOption> options;
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.1}, 20.0, 0.0, options);
  EXPECT_FALSE(options[0].feasible);
  evaluate_treasures(scenario, planner, 0, Vec2{0.0, 0.1}, 20.01, 0.0, options);
  EXPECT_TRUE(options[0].feasible);
}

TEST(BestOption, PicksTheHighestFeasibleAllowedUtilityTiesToTheLowerIndex) {
  std::vector<TreasureOption> options(4);
  const double utilities[] = {5.0, 9.0, 9.0, 20.0};
  for (std::size_t j = 0; j < 4; ++j) {
    options[j].treasure = TreasureId{j};
    options[j].utility = utilities[j];
    options[j].feasible = j != 3;  // the best one is out of reach
  }
  EXPECT_EQ(best_option(options), 1);
  EXPECT_EQ(best_option(options, {1, 0, 1, 1}), 2);
  EXPECT_EQ(best_option(options, {0, 0, 0, 1}), -1);
}

// The plain answer NearestSites must give: every site within energy reach scored, the feasible
// ones kept, best_option() over those `allowed` accepts.
struct PlainSites {
  std::vector<TreasureOption> feasible;

  PlainSites(const Scenario& scenario, const PathPlanner& planner, Vec2 p, double energy_pct,
             double extra_pct) {
    std::vector<std::int32_t> within;
    scenario.treasures_within(p, energy_reach_m(scenario, 0, energy_pct), within);
    evaluate_treasure_list(scenario, planner, 0, p, energy_pct, extra_pct, within, feasible);
    std::erase_if(feasible, [](const TreasureOption& o) { return !o.feasible; });
  }
  template <class Allowed>
  const TreasureOption* best(Allowed&& allowed) const {
    std::vector<std::uint8_t> mask;
    for (const TreasureOption& o : feasible) mask.push_back(allowed(o) ? 1 : 0);
    const std::int64_t b = best_option(feasible, mask);
    return b < 0 ? nullptr : &feasible[static_cast<std::size_t>(b)];
  }
};

bool same_option(const TreasureOption* a, const TreasureOption* b) {
  if (a == nullptr || b == nullptr) return a == b;
  return a->treasure == b->treasure && a->utility == b->utility && a->tau_pct == b->tau_pct &&
         a->carry_pct == b->carry_pct && a->reserve_pct == b->reserve_pct &&
         a->task_iterations == b->task_iterations && a->feasible == b->feasible;
}

// Random robots on a scene: NearestSites answers every question as the plain functions do,
// bit for bit, ties included, whatever it has scored before. Returns how many trials stopped
// short of the reach (so a test can check the bound was exercised).
int expect_nearest_sites_match_plain(const ScenarioDef& def, std::uint64_t seed) {
  const Scenario scenario = make_scenario(def);
  const PathPlanner planner(def.arena, def.obstacles);
  const SiteUtilityBound top = site_utility_bound(scenario);
  Rng rng(seed, RngPurpose::kPolicy);
  NearestSites sites;
  int stopped_early = 0;  // trials whose best site was found before the reach was scored
  for (int trial = 0; trial < 300; ++trial) {
    const Vec2 p{rng.uniform(def.arena.x_min_m, def.arena.x_max_m),
                 rng.uniform(def.arena.y_min_m, def.arena.y_max_m)};
    // Low energies too: reach shorter than the first ring, no feasible site at all.
    const double energy = trial % 4 == 0 ? rng.uniform(0.0, 25.0) : rng.uniform(20.0, 100.0);
    const double extra = trial % 3 == 0 ? rng.uniform(0.0, 10.0) : 0.0;
    const PlainSites plain(scenario, planner, p, energy, extra);
    sites.start(scenario, planner, 0, p, energy, extra, top);
    // Sites it may not take: a pseudo-random third of them, or all but the worst ones.
    const std::uint64_t salt = rng();
    const auto some = [&](const TreasureOption& o) {
      return mix64(salt ^ o.treasure.index()) % 3 != 0;
    };
    const auto few = [&](const TreasureOption& o) { return o.utility < -1.0; };
    const auto all = [](const TreasureOption&) { return true; };
    if (trial % 2 == 0) {
      EXPECT_EQ(sites.any_feasible(), !plain.feasible.empty());
    }
    EXPECT_TRUE(same_option(sites.best(some), plain.best(some))) << "trial " << trial;
    EXPECT_TRUE(same_option(sites.best(few), plain.best(few))) << "trial " << trial;
    EXPECT_TRUE(same_option(sites.best(all), plain.best(all))) << "trial " << trial;
    if (sites.radius_m() < energy_reach_m(scenario, 0, energy)) ++stopped_early;
    EXPECT_EQ(sites.any_feasible(), !plain.feasible.empty());
    for (std::size_t j = 0; j < def.sites.treasures.size(); ++j) {
      const auto it =
          std::find_if(plain.feasible.begin(), plain.feasible.end(),
                       [&](const TreasureOption& o) { return o.treasure.index() == j; });
      EXPECT_TRUE(
          same_option(sites.option(TreasureId{j}), it == plain.feasible.end() ? nullptr : &*it))
          << "trial " << trial << " site " << j;
    }
  }
  return stopped_early;
}

TEST(NearestSites, AnswersAsScoringEverySiteWithinReachOnASwarmScene) {
  EXPECT_GT(expect_nearest_sites_match_plain(scaled_paper_scenario_def(300), 1), 100);
}

TEST(NearestSites, AnswersAsScoringEverySiteWithinReachAtTheLiteralRatesWithTiedValues) {
  // Ten times the energy per metre: reach of a few metres; equal values make ties common.
  ScenarioDef def = test::with_literal_rates(scaled_paper_scenario_def(200));
  for (TreasureDef& t : def.sites.treasures) t.value = 4.0;
  EXPECT_GT(expect_nearest_sites_match_plain(def, 2), 30);
}

TEST(NearestSites, AnswersAsScoringEverySiteWithinReachWhenValueOutweighsDistance) {
  // Sites on a 1 m grid, each with its bin 0.3 m east (every carry the same, so the bound is
  // tight) and a station within 3 m, values 1-9 worth about a metre of driving each: a valuable
  // site rings farther out often beats a near one (weight 2.7: about 2 % per value unit).
  ScenarioDef def = paper_scenario_def();
  def.policy.value_weight = 2.7;
  def.arena = {0.0, 16.0, 0.0, 16.0};
  def.sites.treasures.clear();
  def.sites.bins.clear();
  def.sites.stations.clear();
  Rng values(7, RngPurpose::kPolicy);
  for (int x = 1; x < 15; ++x)
    for (int y = 1; y < 15; ++y) {
      const Vec2 at{x + 0.1 * values.uniform01(), y + 0.1 * values.uniform01()};
      def.sites.treasures.push_back({at, std::floor(values.uniform(1.0, 10.0))});
      def.sites.bins.push_back({at + Vec2{0.3, 0.0}});
    }
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y) def.sites.stations.push_back({{2.5 + 4.0 * x, 2.5 + 4.0 * y}});
  EXPECT_GT(expect_nearest_sites_match_plain(def, 4), 30);
}

TEST(NearestSites, AnswersAsScoringEverySiteWithinReachAroundObstacles) {
  ScenarioDef def = scaled_paper_scenario_def(20);
  def.obstacles.discs = {{{0.4, 0.4}, 0.15}, {{3.6, 0.4}, 0.15}};
  expect_nearest_sites_match_plain(def, 3);
}

// cheapest_station_nearest_first() picks what cheapest_station() picks among the stations within
// the radius, on random positions, waits and outages, ties included.
void expect_nearest_station_matches_plain(const ScenarioDef& def, std::uint64_t seed) {
  const Scenario scenario = make_scenario(def);
  const PathPlanner planner(def.arena, def.obstacles);
  Rng rng(seed, RngPurpose::kPolicy);
  const std::size_t count = def.sites.stations.size();
  std::vector<double> waits(count);
  std::vector<std::uint8_t> in_service(count);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec2 p{rng.uniform(def.arena.x_min_m, def.arena.x_max_m),
                 rng.uniform(def.arena.y_min_m, def.arena.y_max_m)};
    for (std::size_t s = 0; s < count; ++s) {
      // A few with no queue, most with queues worth up to 20 m of driving; equal
      // waits make ties between equidistant stations.
      waits[s] = rng.uniform01() < 0.3 ? 0.0 : std::floor(rng.uniform(0.0, 8.0)) * 400.0;
      in_service[s] = rng.uniform01() < 0.9 ? 1 : 0;
    }
    const auto wait = [&](StationId s) { return waits[s.index()]; };
    const auto usable = [&](StationId s) { return in_service[s.index()] != 0; };
    const double within_m =
        trial % 3 == 0 ? std::numeric_limits<double>::infinity() : rng.uniform(0.5, 12.0);
    std::vector<std::int32_t> candidates;
    if (std::isinf(within_m)) {
      for (std::size_t s = 0; s < count; ++s) candidates.push_back(static_cast<std::int32_t>(s));
    } else {
      scenario.stations_within(p, within_m, candidates);
    }
    const StationChoice plain =
        candidates.empty() ? StationChoice{}
                           : cheapest_station(scenario, planner, 0, p, wait, usable, candidates);
    const StationChoice fast =
        cheapest_station_nearest_first(scenario, planner, 0, p, wait, usable, within_m);
    EXPECT_EQ(fast.station, plain.station) << "trial " << trial;
    EXPECT_EQ(fast.travel_pct, plain.travel_pct) << "trial " << trial;
    EXPECT_EQ(fast.wait_iterations, plain.wait_iterations) << "trial " << trial;
  }
}

TEST(CheapestStationNearestFirst, PicksAsTheScanOnASwarmScene) {
  expect_nearest_station_matches_plain(scaled_paper_scenario_def(500), 5);
}

TEST(CheapestStationNearestFirst, PicksAsTheScanOnThePaperScene) {
  expect_nearest_station_matches_plain(paper_scenario_def(), 8);
}

TEST(CheapestStationNearestFirst, PicksAsTheScanOnAStationGridWithTies) {
  // Stations on a regular grid: a robot on a grid line is equally far from two.
  ScenarioDef def = paper_scenario_def();
  def.arena = {0.0, 12.0, 0.0, 12.0};
  def.sites.stations.clear();
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y) def.sites.stations.push_back({{1.0 + 2.0 * x, 1.0 + 2.0 * y}});
  def.sites.bins = {{{0.5, 0.5}}};
  def.sites.treasures = {{{11.5, 11.5}, 1.0}};
  expect_nearest_station_matches_plain(def, 6);
}

TEST(CheapestStationNearestFirst, PicksAsTheScanAroundObstacles) {
  ScenarioDef def = scaled_paper_scenario_def(20);
  def.obstacles.discs = {{{0.4, 0.4}, 0.15}, {{3.6, 0.4}, 0.15}};
  expect_nearest_station_matches_plain(def, 7);
}

// PointCounter counts what Scenario::stations_within() lists, at every radius from none to all,
// on points placed at random and on a grid (points on cell edges and on the query's rim).
TEST(PointCounter, CountsWhatStationsWithinLists) {
  for (const bool on_grid : {false, true}) {
    ScenarioDef def = scaled_paper_scenario_def(500);
    Rng rng(on_grid ? 9 : 8, RngPurpose::kPolicy);
    if (on_grid) {
      def.sites.stations.clear();
      for (int x = 0; x < 20; ++x)
        for (int y = 0; y < 15; ++y)
          def.sites.stations.push_back(
              {{def.arena.x_min_m + 0.25 + 0.5 * x, def.arena.y_min_m + 0.25 + 0.5 * y}});
    }
    const Scenario scenario = make_scenario(def);
    const PointCounter counter = station_counter(scenario);
    ASSERT_EQ(counter.size(), def.sites.stations.size());
    std::vector<std::int32_t> listed;
    for (int trial = 0; trial < 2000; ++trial) {
      Vec2 p{rng.uniform(def.arena.x_min_m - 2.0, def.arena.x_max_m + 2.0),
             rng.uniform(def.arena.y_min_m - 2.0, def.arena.y_max_m + 2.0)};
      double radius_m = rng.uniform(0.0, trial % 5 == 0 ? 60.0 : 8.0);
      if (trial % 7 == 0) {  // exactly through a station
        const Vec2 q =
            def.sites.stations[static_cast<std::size_t>(trial) % def.sites.stations.size()]
                .position_m;
        radius_m = std::sqrt((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y));
      }
      if (trial % 11 == 0) p = def.sites.stations[0].position_m;  // on a station
      scenario.stations_within(p, radius_m, listed);
      EXPECT_EQ(counter.count_within(p, radius_m), listed.size())
          << "trial " << trial << " at (" << p.x << ", " << p.y << ") r " << radius_m;
    }
    EXPECT_EQ(counter.count_within({0.0, 0.0}, std::numeric_limits<double>::infinity()),
              def.sites.stations.size());
  }
}

}  // namespace
}  // namespace endure
