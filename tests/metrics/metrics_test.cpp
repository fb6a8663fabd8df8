// The run summary's key set and its null values, through the one JSON and CSV writers.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "endure/io/results_csv.hpp"
#include "endure/io/run_output.hpp"
#include "endure/metrics/run.hpp"
#include "endure/policy/policy.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {
namespace {

std::vector<std::string> keys_of(const RunSummary& s) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : s.metrics) keys.push_back(key);
  return keys;
}

RunSummary run(ScenarioDef def, const std::string& policy, std::int64_t iterations) {
  RunRequest request;
  request.policy = policy;
  request.seed = 3;
  request.iterations = iterations;
  return run_simulation(make_scenario(std::move(def)), request);
}

TEST(Metrics, EveryPolicyReportsTheSameKeys) {
  const std::vector<std::string> reference = keys_of(run(paper_scenario_def(), "greedy", 0));
  for (const std::string& policy : policy_names())
    for (const std::int64_t iterations : {0, 60}) {
      const RunSummary s = run(paper_scenario_def(), policy, iterations);
      EXPECT_EQ(keys_of(s), reference) << policy << " after " << iterations << " iterations";
    }
  // One unit per quantity: no time is also reported in iterations, and no metric could be
  // mistaken for a swept scenario key in runs.csv.
  for (const std::string& key : reference) {
    EXPECT_EQ(key.find("_iterations"), std::string::npos) << key;
    if (key != "iterations") {  // an identity column of runs.csv as well as a scenario key
      EXPECT_FALSE(is_parameter_column(key)) << key;
    }
  }
  // The documented defaults of counters a policy does not report.
  const RunSummary greedy = run(paper_scenario_def(), "greedy", 60);
  EXPECT_EQ(greedy.at("messages_sent"), 0.0);
  EXPECT_TRUE(is_not_applicable(greedy.at("deadlocks_detected")));
  EXPECT_TRUE(is_not_applicable(greedy.at("auction_rounds")));
}

TEST(Metrics, WhatDoesNotApplyIsNullNeverMinusOne) {
  const RunSummary alive = run(paper_scenario_def(), "energy-aware", 100);
  ASSERT_TRUE(alive.death_times_s.empty());
  const auto j = nlohmann::json::parse(summary_to_json(alive));
  EXPECT_TRUE(j["first_death_s"].is_null());
  EXPECT_TRUE(j["death_times_s"].empty());
  const std::string csv = robots_to_csv(alive);
  EXPECT_EQ(csv.find("-1"), std::string::npos) << csv;
  // Alive robots have an empty death_time_s cell (the 6th column).
  const std::string first_row = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1));
  const auto fields = *parse_csv_line(first_row.substr(0, first_row.find('\n')));
  EXPECT_EQ(fields.at(5), "");
  EXPECT_NE(csv.find("charging_s"), std::string::npos);
  EXPECT_EQ(csv.find("_iterations"), std::string::npos);

  ScenarioDef one = paper_scenario_def();
  one.robots.count = 1;
  const auto single = nlohmann::json::parse(summary_to_json(run(one, "greedy", 20)));
  EXPECT_TRUE(single["min_robot_distance_m"].is_null());
  const auto none = nlohmann::json::parse(summary_to_json(run(paper_scenario_def(), "greedy", 0)));
  EXPECT_TRUE(none["connected_fraction"].is_null());

  ScenarioDef starving = paper_scenario_def();
  starving.robots.params.initial_energy_pct = 0.2;
  starving.robots.params.static_drain_pct = 0.1;
  const RunSummary dying = run(starving, "greedy", 400);
  ASSERT_FALSE(dying.death_times_s.empty());
  EXPECT_EQ(dying.at("first_death_s"), dying.death_times_s.front());
  EXPECT_GT(dying.at("first_death_s"), 0.0);
}

TEST(Metrics, NullIsAnEmptyCsvCell) {
  EXPECT_EQ(format_number(kNotApplicable), "");
  EXPECT_EQ(format_number(3.0), "3");
  EXPECT_EQ(format_number(0.5), "0.5");
}

}  // namespace
}  // namespace endure
