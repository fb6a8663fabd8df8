// `endure bench`: the library measurement, the fitted exponent, and the command's
// output and errors as a user sees them.
#include "endure/experiments/bench.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "endure/core/errors.hpp"
#include "support/run_cli.hpp"

namespace endure {
namespace {

TEST(Bench, MeasuresAWorkingSceneAndReportsConsistentNumbers) {
  BenchRequest request;
  request.robots = 20;
  request.min_seconds = 0.0;
  request.min_iterations = 30;
  request.segment_iterations = 20;
  request.warmup_iterations = 5;
  const BenchResult r = run_bench(request);
  EXPECT_EQ(r.robots, 20);
  EXPECT_EQ(r.iterations, 40);  // two segments of 20 reach the 30 asked for
  EXPECT_GT(r.us_per_iteration, 0.0);
  EXPECT_NEAR(r.us_per_iteration * r.robot_steps_per_s, 20e6, 20e6 * 1e-9);
  EXPECT_NEAR(r.real_time_factor, 0.033 * 1e6 / r.us_per_iteration, 1e-6 * r.real_time_factor);
  EXPECT_GT(r.peak_memory_mb, 0.0);
}

TEST(Bench, BadOverridesAreInputErrors) {
  BenchRequest request;
  request.robots = 5;
  request.overrides = {"safety.barrier_solver=\"sideways\""};
  EXPECT_THROW(run_bench(request), InputError);
}

TEST(Bench, ScalingExponentFitsAPowerLaw) {
  std::vector<BenchResult> rows;
  for (std::int64_t n : {5, 100, 1000, 10000}) {
    BenchResult r;
    r.robots = n;
    r.us_per_iteration = 3.0 * std::pow(static_cast<double>(n), 1.2);
    rows.push_back(r);
  }
  rows[0].us_per_iteration = 1e9;  // outside the fitted range: ignored
  EXPECT_NEAR(scaling_exponent(rows, 100, 10000), 1.2, 1e-12);
  EXPECT_EQ(scaling_exponent(rows, 100, 100), 0.0);  // one point fits nothing
}

TEST(Bench, RepeatsAreSummarisedByTheMedianRunAndTheRange) {
  std::vector<BenchResult> runs;
  for (const double us : {30.0, 10.0, 20.0, 25.0}) {
    BenchResult r;
    r.robots = 100;
    r.us_per_iteration = us;
    r.peak_memory_mb = us;  // to tell the runs apart
    runs.push_back(r);
  }
  BenchSummary s = summarize_repeats(runs);
  EXPECT_EQ(s.repeats, 4);
  EXPECT_EQ(s.median.us_per_iteration, 20.0);  // the lower middle of 10, 20, 25, 30
  EXPECT_EQ(s.median.peak_memory_mb, 20.0);    // the whole run, not a mix of runs
  EXPECT_EQ(s.us_per_iteration_min, 10.0);
  EXPECT_EQ(s.us_per_iteration_max, 30.0);
  runs.pop_back();
  EXPECT_EQ(summarize_repeats(runs).median.us_per_iteration, 20.0);  // 10, 20, 30
}

using test::run_cli;
using Cli = test::CliResult;

TEST(BenchCli, JsonIsOneObjectPerRobotCountWithTheDocumentedKeys) {
  const Cli r = run_cli("bench --robots 5,20 --seconds 0 --json");
  ASSERT_EQ(r.exit_code, 0);
  const auto list = nlohmann::json::parse(r.out);
  ASSERT_TRUE(list.is_array());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["robots"], 5);
  EXPECT_EQ(list[1]["robots"], 20);
  for (const auto& row : list)
    for (const char* key : {"robots", "us_per_iteration", "robot_steps_per_s", "real_time_factor",
                            "peak_memory_mb"}) {
      ASSERT_TRUE(row.contains(key)) << key;
      EXPECT_GT(row[key].get<double>(), 0.0) << key;
    }
}

TEST(BenchCli, RepeatReportsTheMedianRunAndTheRange) {
  const Cli r = run_cli("bench --robots 5,20 --seconds 0 --repeat 3 --json");
  ASSERT_EQ(r.exit_code, 0);
  const auto list = nlohmann::json::parse(r.out);
  ASSERT_EQ(list.size(), 2u);
  for (const auto& row : list) {
    EXPECT_EQ(row["repeats"], 3);
    const double us = row["us_per_iteration"].get<double>();
    EXPECT_LE(row["us_per_iteration_min"].get<double>(), us);
    EXPECT_GE(row["us_per_iteration_max"].get<double>(), us);
  }
  const Cli table = run_cli("bench --robots 5 --seconds 0 --repeat 2");
  ASSERT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("median of 2 interleaved runs"), std::string::npos);
  EXPECT_NE(table.out.find("us/iteration range"), std::string::npos);
}

TEST(BenchCli, TableNamesTheColumns) {
  const Cli r =
      run_cli("bench --robots 5 --seconds 0 --set safety.barrier_solver=\\\"decentralized\\\"");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("robot-steps/s"), std::string::npos);
  EXPECT_NE(r.out.find("decentralized"), std::string::npos);
}

TEST(BenchCli, AllPoliciesSideBySideWithTheirRatiosToGreedy) {
  const Cli r = run_cli("bench --policy all --robots 5 --seconds 0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto list = nlohmann::json::parse(r.out);
  std::vector<std::string> policies;
  for (const auto& row : list) policies.push_back(row["policy"]);
  EXPECT_EQ(policies,
            (std::vector<std::string>{"greedy", "energy-aware", "cbaa", "centralized", "booking"}));
  const Cli table = run_cli("bench --policy greedy,cbaa --robots 5 --seconds 0 --repeat 2");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("ratio to greedy"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("(x "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("median of 2"), std::string::npos) << table.out;
}

TEST(BenchCli, AnUnknownPolicyIsReportedAgainstPolicy) {
  const Cli r = run_cli("bench --robots 5 --policy nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--policy: unknown policy \"nope\""), std::string::npos) << r.err;
}

TEST(BenchCli, BadInputExitsTwo) {
  EXPECT_EQ(run_cli("bench --robots 1").exit_code, 2);
  EXPECT_EQ(run_cli("bench --robots 5 --set safety.barrier_solver=\\\"sideways\\\"").exit_code, 2);
  EXPECT_EQ(run_cli("bench --robots 5 --policy nobody").exit_code, 2);
  EXPECT_EQ(run_cli("bench --robots 5 --repeat 0").exit_code, 2);
}

}  // namespace
}  // namespace endure
