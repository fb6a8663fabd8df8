// One Simulation::step() of the paper scenario (5 robots, barrier on), per policy, against the
// 3 us target (the Python reference takes about 1.7 ms, robotarium-model.md).
#include <benchmark/benchmark.h>

#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

void BM_PaperStep(benchmark::State& state, const char* policy, bool barrier) {
  ScenarioDef def = paper_scenario_def();
  def.safety.barrier = barrier;
  const Scenario scenario = make_scenario(def);
  Simulation sim(scenario, policy, 1);
  // Warm up past the start so the measured steps are a steady mix of states.
  for (int k = 0; k < 100; ++k) sim.step();
  std::int64_t steps = 0;
  for (auto _ : state) {
    sim.step();
    ++steps;
    if (steps % 500 == 0) {  // greedy robots die within ~650 iterations: measure live runs
      state.PauseTiming();
      sim = Simulation(scenario, policy, static_cast<std::uint64_t>(steps));
      for (int k = 0; k < 100; ++k) sim.step();
      state.ResumeTiming();
    }
  }
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps) * 5.0, benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_PaperStep, greedy_barrier, "greedy", true);
BENCHMARK_CAPTURE(BM_PaperStep, energy_aware_barrier, "energy-aware", true);
BENCHMARK_CAPTURE(BM_PaperStep, energy_aware_no_barrier, "energy-aware", false);

}  // namespace
}  // namespace endure
