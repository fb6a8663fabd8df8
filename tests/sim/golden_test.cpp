// Determinism: the same scenario, seed and binary give bit-identical worlds. The literal hashes
// pin the paper scenario's trajectory; a change that alters it on purpose updates them here.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "endure/io/run_output.hpp"
#include "endure/metrics/run.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

constexpr const char* kGoldenGreedyHash = "af6e01869636c2cb";

std::uint64_t hash_after(const Scenario& scenario, const char* policy, std::uint64_t seed,
                         int steps) {
  Simulation sim(scenario, policy, seed);
  for (int k = 0; k < steps; ++k) sim.step();
  return world_hash(sim.world());
}

TEST(Determinism, SameSeedGivesBitIdenticalWorlds) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  for (const char* policy : {"greedy", "energy-aware"}) {
    EXPECT_EQ(hash_after(scenario, policy, 7, 1500), hash_after(scenario, policy, 7, 1500))
        << policy;
    EXPECT_NE(hash_after(scenario, policy, 7, 1500), hash_after(scenario, policy, 8, 1500))
        << policy;
  }
}

TEST(Determinism, RunSummaryCarriesTheWorldHash) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  RunRequest request;
  request.policy = "greedy";
  request.seed = 3;
  request.iterations = 500;
  const RunSummary a = run_simulation(scenario, request);
  EXPECT_EQ(a.world_hash, fmt::format("{:016x}", hash_after(scenario, "greedy", 3, 500)));
  // Compared as JSON: a metric that does not apply is NaN, which never equals itself.
  EXPECT_EQ(summary_to_json(a), summary_to_json(run_simulation(scenario, request)));
}

// Golden values: the greedy baseline's first 2000 iterations of the paper scenario, seed 1.
// Only the greedy baseline is pinned: it is the stable reference while policies evolve.
TEST(Determinism, GoldenHashOfThePaperScenario) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  EXPECT_EQ(fmt::format("{:016x}", hash_after(scenario, "greedy", 1, 2000)), kGoldenGreedyHash);
}

}  // namespace
}  // namespace endure
