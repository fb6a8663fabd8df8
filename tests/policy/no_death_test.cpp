// The paper's claim: under energy-aware no robot dies. Checked over 100 seeds of the paper
// scenario at 10000 iterations; on the per-iteration reading (scenarios/paper-literal.toml),
// where no policy can keep every robot alive (docs/paper-map.md), what does hold is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "endure/io/scenario_toml.hpp"
#include "endure/metrics/run.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {
namespace {

// Runs `policy` on seeds [0, seeds) on every hardware thread; returns each run's summary. Each
// run is independent and lands in its own slot, so the result does not depend on scheduling.
std::vector<RunSummary> run_seeds(const Scenario& scenario, const std::string& policy,
                                  std::uint64_t seeds, std::int64_t iterations) {
  std::vector<RunSummary> out(seeds);
  std::atomic<std::uint64_t> next{0};
  auto worker = [&] {
    for (std::uint64_t s = next++; s < seeds; s = next++)
      out[s] = run_simulation(scenario, RunRequest{policy, s, iterations});
  };
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> others;
  for (unsigned t = 1; t < threads; ++t) others.emplace_back(worker);
  worker();
  for (std::thread& t : others) t.join();
  return out;
}

// The paper's claim; the assertion must not be loosened.
TEST(NoDeath, EnergyAwareKeepsEveryRobotAliveOnThePaperScenarioOver100Seeds) {
  const Scenario scenario = make_scenario(paper_scenario_def());
  const auto runs = run_seeds(scenario, "energy-aware", 100, 10000);
  for (const RunSummary& r : runs) {
    EXPECT_TRUE(r.death_times_s.empty()) << "seed " << r.seed << ": " << r.death_times_s.size()
                                         << " deaths, first at " << r.death_times_s.front() << " s";
  }
}

TEST(NoDeath, OnThePaperLiteralScenarioEnergyAwareKeepsMoreRobotsAliveThanGreedy) {
  // Read per iteration, a full battery lasts 1000 iterations and no trip and return fits in one
  // charge from either station, so robots die under every policy (docs/paper-map.md). What the
  // planner still buys: more robots alive on average over the run, over 20 seeds.
  const Scenario scenario = make_scenario(
      load_scenario_file(std::string(ENDURE_SOURCE_DIR) + "/scenarios/paper-literal.toml"));
  const auto aware = run_seeds(scenario, "energy-aware", 20, 10000);
  const auto greedy = run_seeds(scenario, "greedy", 20, 10000);
  double aware_alive = 0.0, greedy_alive = 0.0;
  for (const RunSummary& r : aware) aware_alive += r.at("alive_robots_mean");
  for (const RunSummary& r : greedy) greedy_alive += r.at("alive_robots_mean");
  EXPECT_GT(aware_alive, greedy_alive);
}

}  // namespace
}  // namespace endure
