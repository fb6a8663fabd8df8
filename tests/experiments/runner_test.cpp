#include "endure/experiments/runner.hpp"

#include <gtest/gtest.h>

#include <set>

#include "endure/core/errors.hpp"
#include "endure/experiments/reproduce.hpp"
#include "endure/io/run_output.hpp"
#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"

namespace endure {
namespace {

std::vector<RunSpec> small_runs() {
  ReproduceOptions options;
  options.seeds = 3;
  options.iterations = {150};
  return reproduce_runs(options);
}

TEST(Runner, ResultsAreIdenticalForAnyJobCount) {
  const std::vector<RunSpec> specs = small_runs();
  const auto one = run_all(paper_scenario_def(), specs, 1);
  const auto two = run_all(paper_scenario_def(), specs, 2);
  const auto four = run_all(paper_scenario_def(), specs, 4);
  ASSERT_EQ(one.size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_EQ(one[i].spec.index, i);
    EXPECT_EQ(two[i].spec.index, i);
    EXPECT_EQ(one[i].summary.world_hash, two[i].summary.world_hash) << "run " << i;
    EXPECT_EQ(one[i].summary.world_hash, four[i].summary.world_hash) << "run " << i;
    // As JSON: a metric that does not apply is NaN, which never equals itself.
    EXPECT_EQ(summary_to_json(one[i].summary), summary_to_json(two[i].summary)) << "run " << i;
  }
}

TEST(Runner, EveryRunIsTheRunOfItsRow) {
  // A run inside the pool equals `endure run` of the same scenario, seed and length.
  const std::vector<RunSpec> specs = small_runs();
  const auto records = run_all(paper_scenario_def(), specs, 2);
  const RunSpec& spec = specs[4];
  ScenarioDef def = paper_scenario_def();
  apply_overrides(def, spec.overrides);
  def.seed = spec.seed;
  def.iterations = spec.iterations;
  const Scenario alone = make_scenario(def);
  RunRequest request;
  request.seed = spec.seed;
  const RunSummary expected = run_simulation(alone, request);
  EXPECT_EQ(records[4].summary.scenario_hash, alone.hash_hex());
  EXPECT_EQ(records[4].summary.world_hash, expected.world_hash);
  EXPECT_EQ(records[4].summary.seed, spec.seed);
}

TEST(Runner, CallsBackOncePerRun) {
  const std::vector<RunSpec> specs = small_runs();
  std::multiset<std::size_t> seen;
  run_all(paper_scenario_def(), specs, 2, [&](const RunRecord& r) { seen.insert(r.spec.index); });
  ASSERT_EQ(seen.size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) EXPECT_EQ(seen.count(i), 1u);
}

TEST(Runner, ABadRunStopsThePoolWithItsError) {
  std::vector<RunSpec> specs = small_runs();
  specs[2].overrides.push_back("robots.no_such_key=3");
  EXPECT_THROW(run_all(paper_scenario_def(), specs, 2), InputError);
}

TEST(Reproduce, RunsEveryConfigurationOnTheSameSeeds) {
  ReproduceOptions options;
  options.seeds = 4;
  options.iterations = {100, 200};
  const auto runs = reproduce_runs(options);
  ASSERT_EQ(runs.size(), 5u * 2u * 4u);
  std::set<std::string> configs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].index, i);
    EXPECT_EQ(runs[i].seed, i % 4 + 1);
    configs.insert(runs[i].configuration);
  }
  EXPECT_EQ(configs,
            (std::set<std::string>{"baseline", "no-deadlock-avoidance", "deadlock-avoidance",
                                   "no-connectivity", "connectivity"}));
  // The ablation switches the tables name are really in the overrides.
  const auto& c = paper_configurations();
  EXPECT_EQ(c[0].overrides.front(), "policy.name=\"greedy\"");
  EXPECT_NE(std::find(c[1].overrides.begin(), c[1].overrides.end(), "safety.barrier=false"),
            c[1].overrides.end());
  EXPECT_NE(std::find(c[3].overrides.begin(), c[3].overrides.end(),
                      "policy.connectivity_maintenance=false"),
            c[3].overrides.end());
}

TEST(Reproduce, ReportHasBothTablesThePaperNumbersAndAVerdictPerClaim) {
  ReproduceOptions options;
  options.seeds = 3;
  options.iterations = {120};
  const auto records = run_all(paper_scenario_def(), reproduce_runs(options), 2);
  const ReproduceReport report =
      build_reproduce_report(paper_scenario_def(), records, options, "endure reproduce --seeds 3");
  EXPECT_EQ(report.runs.rows.size(), records.size());
  EXPECT_EQ(report.claims.size(), paper_claims().size());
  const std::string& md = report.tables_markdown;
  EXPECT_NE(md.find("endure reproduce --seeds 3"), std::string::npos);
  EXPECT_NE(md.find("Table 1, 120 iterations (n = 3 seeds"), std::string::npos);
  EXPECT_NE(md.find("Table 2, 120 iterations (n = 3 seeds"), std::string::npos);
  EXPECT_NE(md.find("357.9"), std::string::npos);  // the paper's value, deadlock avoidance
  for (const ClaimResult& r : report.claims) {
    EXPECT_NE(md.find(r.claim->text), std::string::npos);
    EXPECT_EQ(r.comparison.n, 3u);
  }
  EXPECT_NE(report.summary_json.find("\"comparisons\""), std::string::npos);
}

}  // namespace
}  // namespace endure
