// The barrier filter on a paper-like 5-robot run, and the QP solver alone at n = 10, 40, 100.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "endure/safety/barrier.hpp"

namespace endure {
namespace {

// One recorded step of a 5-robot run: poses and the nominal (unfiltered) commands.
struct Frame {
  std::vector<Pose> poses;
  std::vector<Twist> nominal;
};

Twist si_to_uni(Vec2 dxi, const Pose& p) {
  const double f = std::cos(p.theta) * dxi.x + std::sin(p.theta) * dxi.y;
  const double q = -std::sin(p.theta) * dxi.x + std::cos(p.theta) * dxi.y;
  return Twist{f, 2.0 * std::atan2(q, f)};
}

// Five robots crossing the arena between treasure- and bin-like goals, through the barrier,
// so that pairs meet and rows bind on part of the frames (like the paper scenario).
std::vector<Frame> paper_like_run(const RobotariumProfile& profile, int steps) {
  std::vector<Pose> poses = {
      {-1.2, -0.6, 0.0}, {-1.2, 0.6, 0.0}, {0.0, 0.0, 1.0}, {1.2, -0.6, kPi}, {1.2, 0.6, kPi}};
  const std::vector<Vec2> goals[2] = {
      {{1.0, 0.5}, {1.0, -0.5}, {0.0, 0.7}, {-1.0, 0.5}, {-1.0, -0.5}},
      {{-1.2, -0.6}, {-1.2, 0.6}, {0.0, -0.7}, {1.2, -0.6}, {1.2, 0.6}}};
  UnicycleBarrier barrier(profile);
  BarrierStats stats;
  std::vector<Frame> frames;
  std::vector<Twist> twists(poses.size());
  for (int step = 0; step < steps; ++step) {
    const auto& goal = goals[(step / 300) % 2];
    for (size_t i = 0; i < poses.size(); ++i) {
      Vec2 e = goal[i] - poses[i].position();
      const double n = norm(e);
      if (n > 0.15) e = (0.15 / n) * e;
      twists[i] = si_to_uni(e, poses[i]);
    }
    frames.push_back({poses, twists});
    barrier.filter(poses, twists, stats);
    for (size_t i = 0; i < poses.size(); ++i) {
      poses[i].x += 0.033 * twists[i].v * std::cos(poses[i].theta);
      poses[i].y += 0.033 * twists[i].v * std::sin(poses[i].theta);
      poses[i].theta = wrap_angle(poses[i].theta + 0.033 * twists[i].omega);
    }
  }
  return frames;
}

// The timed loop: the same poses and nominal commands filtered every iteration.
BarrierStats time_filter(benchmark::State& state, UnicycleBarrier& barrier,
                         const std::vector<Pose>& poses, const std::vector<Twist>& nominal) {
  BarrierStats stats;
  std::vector<Twist> twists(nominal.size());
  for (auto _ : state) {
    twists = nominal;
    barrier.filter(poses, twists, stats);
    benchmark::DoNotOptimize(twists.data());
  }
  return stats;
}

void filter_paper_like(benchmark::State& state, const RobotariumProfile& profile) {
  const std::vector<Frame> frames = paper_like_run(profile, 1200);
  UnicycleBarrier barrier(profile);
  BarrierStats stats;
  std::vector<Twist> twists(5);
  size_t k = 0;
  for (auto _ : state) {
    const Frame& f = frames[k];
    twists = f.nominal;
    barrier.filter(f.poses, twists, stats);
    benchmark::DoNotOptimize(twists.data());
    k = k + 1 == frames.size() ? 0 : k + 1;
  }
  const auto solves = static_cast<double>(stats.solves);
  state.counters["active_rows_per_solve"] = static_cast<double>(stats.active_rows) / solves;
  state.counters["iterations_per_solve"] = static_cast<double>(stats.iterations) / solves;
}

void BM_BarrierFilter5RobotsV1(benchmark::State& state) {
  filter_paper_like(state, robotarium_v1());
}
void BM_BarrierFilter5RobotsV2(benchmark::State& state) {
  filter_paper_like(state, robotarium_v2());
}
BENCHMARK(BM_BarrierFilter5RobotsV1);
BENCHMARK(BM_BarrierFilter5RobotsV2);

// N robots on a jittered grid (about 0.3 m apart) with random commands: the scale case.
void BM_BarrierFilterCrowdV1(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05), heading(-kPi, kPi);
  const int cols = static_cast<int>(std::ceil(std::sqrt(1.6 * n)));
  std::vector<Pose> poses;
  std::vector<Twist> nominal;
  for (int i = 0; i < n; ++i) {
    const double x = -1.4 + 2.8 * (i % cols + 0.5) / cols;
    const double y = -0.8 + 1.6 * (i / cols + 0.5) / std::ceil(static_cast<double>(n) / cols);
    poses.push_back({x + jitter(rng), y + jitter(rng), heading(rng)});
    nominal.push_back({0.15, jitter(rng) * 20.0});
  }
  UnicycleBarrier barrier(robotarium_v1());
  const BarrierStats stats = time_filter(state, barrier, poses, nominal);
  state.counters["active_rows_per_solve"] =
      static_cast<double>(stats.active_rows) / static_cast<double>(stats.solves);
  state.counters["rows"] = barrier.last_qp().m;
}
BENCHMARK(BM_BarrierFilterCrowdV1)->Arg(20)->Arg(50);

// Random QP with m = 3n rows through a feasible point and a target outside, so rows bind.
struct RandomQp {
  int n = 0, m = 0;
  std::vector<double> h, g, a, b;
  DenseQp view() const { return DenseQp{n, m, h, g, a, b}; }
};

RandomQp random_qp(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RandomQp p;
  p.n = n;
  p.m = 3 * n;
  std::vector<double> mm(static_cast<size_t>(n * n));
  for (double& v : mm) v = normal(rng);
  p.h.assign(static_cast<size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.h[i * n + j] += mm[i * n + k] * mm[j * n + k] / n;
    p.h[i * n + i] += 1.0;
  }
  p.g.resize(n);
  for (double& v : p.g) v = 3.0 * normal(rng);
  for (int r = 0; r < p.m; ++r) {
    for (int i = 0; i < n; ++i) p.a.push_back(normal(rng));
    p.b.push_back(unit(rng));  // x = 0 is feasible
  }
  return p;
}

void qp_bench(benchmark::State& state, bool scaled_identity) {
  const int n = static_cast<int>(state.range(0));
  const RandomQp p = random_qp(n, 42);
  QpSolver solver;
  std::vector<double> x(n);
  QpResult res;
  for (auto _ : state) {
    res = scaled_identity ? solver.solve_scaled_identity(1.0, p.view(), x)
                          : solver.solve(p.view(), x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["active"] = static_cast<double>(solver.active_set().size());
  state.counters["iterations"] = res.iterations;
  state.counters["rows"] = p.m;
}

void BM_QpScaledIdentity(benchmark::State& state) {
  qp_bench(state, true);
}
void BM_QpDenseHessian(benchmark::State& state) {
  qp_bench(state, false);
}
BENCHMARK(BM_QpScaledIdentity)->Arg(10)->Arg(40)->Arg(100);
BENCHMARK(BM_QpDenseHessian)->Arg(10)->Arg(40)->Arg(100);

// N robots at the paper's density (5 per 6.4 m^2) with 0.15 m/s commands in random directions:
// the barrier as `endure bench` sees it, dense QP (one QP with all N(N-1)/2 pair rows) against
// the exact fast path (cut rows, one QP per cluster). Same answer (tests/safety).
void barrier_at_paper_density(benchmark::State& state, bool fast_paths) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::mt19937_64 rng(7);
  const double scale = std::sqrt(static_cast<double>(n) / 5.0);
  std::uniform_real_distribution<double> x(-1.6 * scale, 1.6 * scale), y(-scale, scale),
      heading(-kPi, kPi);
  std::vector<Pose> poses(n);
  std::vector<Twist> nominal(n);
  for (std::size_t i = 0; i < n; ++i) {
    poses[i] = {x(rng), y(rng), heading(rng)};
    nominal[i] = {0.15, heading(rng)};
  }
  RobotariumProfile profile = robotarium_v1();
  profile.boundary_x_min_m = -1.6 * scale;
  profile.boundary_x_max_m = 1.6 * scale;
  profile.boundary_y_min_m = -scale;
  profile.boundary_y_max_m = scale;
  UnicycleBarrier barrier(profile, {}, BarrierOptions{fast_paths, false});
  const BarrierStats stats = time_filter(state, barrier, poses, nominal);
  state.counters["qps_per_filter"] =
      static_cast<double>(stats.subproblems) / static_cast<double>(stats.solves);
  state.counters["robot_filters_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate);
}

void BM_BarrierDensePaperDensity(benchmark::State& state) {
  barrier_at_paper_density(state, false);
}
void BM_BarrierFastPaperDensity(benchmark::State& state) {
  barrier_at_paper_density(state, true);
}
BENCHMARK(BM_BarrierDensePaperDensity)->Arg(20)->Arg(50)->Arg(100);
BENCHMARK(BM_BarrierFastPaperDensity)->Arg(20)->Arg(50)->Arg(100)->Arg(1000)->Arg(10000);

}  // namespace
}  // namespace endure
