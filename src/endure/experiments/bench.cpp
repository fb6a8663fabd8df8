#include "endure/experiments/bench.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <string>

#include "endure/core/assert.hpp"
#include "endure/experiments/runner.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {

std::vector<std::int64_t> default_bench_robot_counts() {
  return {5, 20, 50, 100, 1000, 10000};
}

namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

Scenario bench_scenario(const BenchRequest& request, const std::string& file) {
  RunSpec spec;
  // The bench's own default first, so a --set of the same key wins.
  spec.overrides = {"comms.record_horizon_hops=" + std::to_string(kBenchRecordHorizonHops)};
  spec.overrides.insert(spec.overrides.end(), request.overrides.begin(), request.overrides.end());
  spec.overrides.push_back("policy.name=\"" + request.policy + "\"");
  spec.seed = request.seed;
  spec.iterations = request.warmup_iterations + request.segment_iterations;
  return make_run_scenario(scaled_paper_scenario_def(request.robots), spec, file);
}

BenchResult run_bench(const BenchRequest& request) {
  const Scenario scenario = bench_scenario(request);

  std::int64_t iterations = 0;
  double seconds = 0.0;
  for (std::uint64_t segment = 0;
       iterations < request.min_iterations || seconds < request.min_seconds; ++segment) {
    Simulation sim(scenario, scenario.def().policy.name, request.seed + segment);
    for (std::int64_t k = 0; k < request.warmup_iterations; ++k) sim.step();
    const double start = thread_cpu_seconds();
    for (std::int64_t k = 0; k < request.segment_iterations; ++k) sim.step();
    seconds += thread_cpu_seconds() - start;
    iterations += request.segment_iterations;
  }
  BenchResult r;
  r.robots = request.robots;
  r.iterations = iterations;
  r.us_per_iteration = seconds * 1e6 / static_cast<double>(iterations);
  r.robot_steps_per_s = static_cast<double>(request.robots * iterations) / seconds;
  r.real_time_factor = scenario.def().dt_s * static_cast<double>(iterations) / seconds;
  r.peak_memory_mb = peak_memory_mb();
  return r;
}

BenchSummary summarize_repeats(std::vector<BenchResult> runs) {
  ENDURE_ASSERT(!runs.empty(), "at least one run to summarise");
  std::sort(runs.begin(), runs.end(), [](const BenchResult& a, const BenchResult& b) {
    return a.us_per_iteration < b.us_per_iteration;
  });
  BenchSummary s;
  s.median = runs[(runs.size() - 1) / 2];
  s.us_per_iteration_min = runs.front().us_per_iteration;
  s.us_per_iteration_max = runs.back().us_per_iteration;
  s.repeats = static_cast<std::int64_t>(runs.size());
  return s;
}

double peak_memory_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  return 0.0;
}

double scaling_exponent(const std::vector<BenchResult>& results, std::int64_t min_robots,
                        std::int64_t max_robots) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const BenchResult& r : results) {
    if (r.robots < min_robots || r.robots > max_robots || !(r.us_per_iteration > 0)) continue;
    const double x = std::log(static_cast<double>(r.robots));
    const double y = std::log(r.us_per_iteration);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double denominator = n * sxx - sx * sx;
  return n >= 2 && denominator > 0 ? (n * sxy - sx * sy) / denominator : 0.0;
}

}  // namespace endure
