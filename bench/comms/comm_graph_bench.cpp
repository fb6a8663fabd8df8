// Communication graph construction at paper-like density (5 robots per 6.4 m^2, 1 m range):
// the arena grows with the team so that each robot keeps about the same number of neighbours.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "endure/comms/comm_graph.hpp"
#include "endure/core/rng.hpp"

namespace endure {
namespace {

std::vector<Pose> paper_density_poses(std::size_t n) {
  Rng rng(1, RngPurpose::kInitialPoses, n);
  const double scale = std::sqrt(static_cast<double>(n) / 5.0);
  std::vector<Pose> poses(n);
  for (Pose& p : poses)
    p = {rng.uniform(-1.6 * scale, 1.6 * scale), rng.uniform(-scale, scale), 0.0};
  return poses;
}

void BM_BuildCommGraph(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto poses = paper_density_poses(n);
  const std::vector<std::uint8_t> alive(n, 1);
  CommGraph graph;
  SpatialGrid grid;
  NearPairs near;
  for (auto _ : state) {
    find_near_pairs(poses, 1.0, grid, near);
    build_comm_graph(near, alive, graph);
    benchmark::DoNotOptimize(graph.component_count);
  }
  state.counters["edges"] = static_cast<double>(graph.edge_count());
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_BuildCommGraph)->Arg(100)->Arg(1000)->Arg(10000)->Complexity(benchmark::oN);

void BM_CommGraphReference(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto poses = paper_density_poses(n);
  const std::vector<std::uint8_t> alive(n, 1);
  for (auto _ : state) {
    const CommGraph graph = comm_graph_reference(poses, alive, 1.0);
    benchmark::DoNotOptimize(graph.component_count);
  }
}
BENCHMARK(BM_CommGraphReference)->Arg(10)->Arg(100)->Arg(1000);

}  // namespace
}  // namespace endure
