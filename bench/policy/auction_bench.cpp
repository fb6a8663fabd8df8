// One allocation round (Policy::decide: for energy-aware the exchange rounds, the auction with
// re-bids and the recharging planner) on the scaled paper scene after a warm-up, per policy
// and team size: how allocation grows with N (docs/performance.md, "Allocation at scale").
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "endure/comms/comm_graph.hpp"
#include "endure/motion/model.hpp"
#include "endure/policy/policy.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

void BM_PolicyDecide(benchmark::State& state, const char* policy_name) {
  const auto n = static_cast<std::int64_t>(state.range(0));
  const Model model(make_scenario(scaled_paper_scenario_def(n)));
  const Scenario& scenario = model.scenario();
  Simulation sim(scenario, policy_name, 1);
  for (int k = 0; k < 60; ++k) sim.step();
  const WorldState world = sim.world();
  SpatialGrid grid;
  NearPairs near;
  find_near_pairs(world.robots.pose, scenario.def().comms.comm_range_m, grid, near);
  CommGraph graph;
  build_comm_graph(near, world.robots.alive, graph);
  std::unique_ptr<Policy> policy = make_policy(policy_name, model, 1);
  std::vector<Command> commands(world.robots.size());
  for (auto _ : state) {
    std::fill(commands.begin(), commands.end(), Command{});
    policy->decide(PolicyView{scenario, world, graph, model.planner()}, commands);
    benchmark::DoNotOptimize(commands.data());
  }
  state.counters["robots"] = static_cast<double>(n);
}

BENCHMARK_CAPTURE(BM_PolicyDecide, greedy, "greedy")->Arg(5)->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK_CAPTURE(BM_PolicyDecide, energy_aware, "energy-aware")
    ->Arg(5)
    ->Arg(20)
    ->Arg(100)
    ->Arg(200);
BENCHMARK_CAPTURE(BM_PolicyDecide, cbaa, "cbaa")->Arg(5)->Arg(20)->Arg(100)->Arg(200);
BENCHMARK_CAPTURE(BM_PolicyDecide, centralized, "centralized")->Arg(5)->Arg(20)->Arg(100);

}  // namespace
}  // namespace endure
