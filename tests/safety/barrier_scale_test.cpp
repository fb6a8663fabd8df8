// The barrier at scale: the exact fast path gives the dense QP's answer, the cutoff
// bound is sound, the decentralised barrier keeps every pair row, and whole runs are identical
// with the fast paths on and off.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "endure/metrics/run.hpp"
#include "endure/safety/barrier.hpp"
#include "endure/sim/simulation.hpp"

namespace endure {
namespace {

struct Crowd {
  std::vector<Pose> poses;
  std::vector<Twist> nominal;
  std::vector<std::uint8_t> fixed;
};

// N robots on a jittered grid about `spacing_m` apart (close enough that pairs bind, apart enough
// that several clusters form), random headings and commands (scaled by `command_scale`), every
// seventh robot fixed (dead).
Crowd crowd(int n, double spacing_m, std::uint64_t seed, double command_scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.08, 0.08), heading(-kPi, kPi), speed(-0.05, 0.2),
      turn(-2.0, 2.0);
  const int cols = static_cast<int>(std::ceil(std::sqrt(1.6 * n)));
  Crowd c;
  for (int i = 0; i < n; ++i) {
    const double x = -1.4 + spacing_m * (i % cols) + jitter(rng);
    const double y = -0.85 + spacing_m * (i / cols) + jitter(rng);
    c.poses.push_back({x, y, heading(rng)});
    c.nominal.push_back({command_scale * speed(rng), command_scale * turn(rng)});
    c.fixed.push_back(i % 7 == 3 ? 1 : 0);
  }
  return c;
}

RobotariumProfile profile_named(const std::string& name) {
  return name == "v1" ? robotarium_v1() : robotarium_v2();
}

class FastPath : public testing::TestWithParam<const char*> {};

TEST_P(FastPath, GivesTheDenseQpsAnswerOnCrowdedScenes) {
  const RobotariumProfile profile = profile_named(GetParam());
  int scenes_with_clusters = 0, feasible = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Crowd c = crowd(36, seed % 2 ? 0.36 : 0.42, seed);
    UnicycleBarrier dense(profile), fast(profile, {}, BarrierOptions{true, false});
    BarrierStats dense_stats, fast_stats;
    std::vector<Twist> a = c.nominal, b = c.nominal;
    const bool dense_ok = dense.filter(c.poses, a, dense_stats, {.fixed = c.fixed});
    const bool fast_ok = fast.filter(c.poses, b, fast_stats, {.fixed = c.fixed});
    ASSERT_EQ(dense_ok, fast_ok) << "seed " << seed;
    if (!dense_ok) continue;
    ++feasible;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(a[i].v, b[i].v, 1e-9) << "seed " << seed << " robot " << i;
      EXPECT_NEAR(a[i].omega, b[i].omega, 1e-8) << "seed " << seed << " robot " << i;
    }
    EXPECT_EQ(dense_stats.subproblems, 1);
    if (fast_stats.subproblems > 1 && fast_stats.active_rows > 0) ++scenes_with_clusters;
  }
  // The comparison exercised the split with rows binding, on most scenes.
  EXPECT_GT(feasible, 20);
  EXPECT_GT(scenes_with_clusters, feasible * 3 / 4) << feasible << " feasible scenes";
}

TEST_P(FastPath, DecentralisedBarrierKeepsEveryPairRowItCovers) {
  // Each robot keeps half of each pair row (all of it against a fixed robot), so when every
  // robot's QP is feasible the two halves add up to the full row of the centralised QP.
  const RobotariumProfile profile = profile_named(GetParam());
  const double d = profile.barrier_projection_m;
  const double ds_sq = profile.barrier_safety_radius_m * profile.barrier_safety_radius_m;
  int binding = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Crowd c = crowd(30, 0.26, seed);
    UnicycleBarrier barrier(profile, {}, BarrierOptions{true, true});
    BarrierStats stats;
    std::vector<Twist> t = c.nominal;
    if (!barrier.filter(c.poses, t, stats, {.fixed = c.fixed})) continue;
    EXPECT_EQ(stats.subproblems,
              static_cast<std::int64_t>(std::count(c.fixed.begin(), c.fixed.end(), 0)));
    std::vector<Vec2> p(c.poses.size()), u(c.poses.size());
    for (std::size_t i = 0; i < c.poses.size(); ++i) {
      const double cs = std::cos(c.poses[i].theta), sn = std::sin(c.poses[i].theta);
      p[i] = {c.poses[i].x + d * cs, c.poses[i].y + d * sn};
      u[i] = {t[i].v * cs - d * t[i].omega * sn, t[i].v * sn + d * t[i].omega * cs};
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        if (c.fixed[i] && c.fixed[j]) continue;  // no row: neither can move
        const Vec2 dij = p[i] - p[j];
        const double h = norm_sq(dij) - ds_sq;
        const double lhs = -2.0 * (dij.x * (u[i].x - u[j].x) + dij.y * (u[i].y - u[j].y));
        const double rhs = profile.barrier_gain * h * h * h;
        // v1 clamps omega after the QP, which can only be checked loosely.
        EXPECT_LE(lhs, rhs + (GetParam() == std::string("v1") ? 2e-2 : 1e-9))
            << "seed " << seed << " pair " << i << "," << j;
        if (lhs > rhs - 1e-6 && std::abs(rhs) < 1.0) ++binding;
      }
  }
  EXPECT_GT(binding, 0);  // some pair rows were tight: the check was not vacuous
}

TEST_P(FastPath, AClusterAboveTheCapIsSolvedAsTheDecentralisedBarrierWould) {
  // 200 robots 0.2 m apart form one cluster of more than kMaxClusterRobots; each has fewer than
  // kCappedClusterNeighbours others within the cutoff, so every robot keeps all its rows and the
  // answer is the decentralised barrier's, bit for bit.
  const RobotariumProfile profile = profile_named(GetParam());
  int capped = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Crowd c = crowd(200, 0.2, seed);
    UnicycleBarrier clustered(profile, {}, BarrierOptions{true, false});
    UnicycleBarrier decentralized(profile, {}, BarrierOptions{true, true});
    BarrierStats a_stats, b_stats;
    std::vector<Twist> a = c.nominal, b = c.nominal;
    const bool a_ok = clustered.filter(c.poses, a, a_stats, {.fixed = c.fixed});
    const bool b_ok = decentralized.filter(c.poses, b, b_stats, {.fixed = c.fixed});
    EXPECT_EQ(a_ok, b_ok) << "seed " << seed;
    capped += a_stats.capped_clusters > 0 ? 1 : 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].v, b[i].v) << "seed " << seed << " robot " << i;
      EXPECT_EQ(a[i].omega, b[i].omega) << "seed " << seed << " robot " << i;
    }
  }
  EXPECT_EQ(capped, 5);
}

TEST_P(FastPath, AStackedCrowdCostsAtMostTheNeighbourCapPerRobot) {
  // 300 robots within 0.3 m of each other: every pair is within the cutoff. Each robot's QP keeps
  // the rows of its kCappedClusterNeighbours nearest only, so the rows built grow with the team,
  // not with its square (one exact QP would hold 44,850 pair rows per solve).
  const RobotariumProfile profile = profile_named(GetParam());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> at(-0.15, 0.15), heading(-kPi, kPi);
  std::vector<Pose> poses;
  for (int i = 0; i < 300; ++i) poses.push_back({at(rng), at(rng), heading(rng)});
  std::vector<Twist> twists(poses.size(), Twist{0.1, 0.0});
  UnicycleBarrier barrier(profile, {}, BarrierOptions{true, false});
  BarrierStats stats;
  barrier.filter(poses, twists, stats);
  EXPECT_EQ(stats.capped_clusters, stats.rebuilds + 1);
  EXPECT_LE(stats.pair_rows, (stats.rebuilds + 1) * 300 * kCappedClusterNeighbours);
  for (const Twist& t : twists) EXPECT_TRUE(std::isfinite(t.v) && std::isfinite(t.omega));
}

// The fast paths take their candidate pairs from the step's near pairs when those reach the cutoff
// plus both look-ahead offsets, and sweep their own grid otherwise: the answer and the work are the
// same bit for bit either way. Lists from 0.45 to 0.6 m reach the cutoff (about 0.43 m for v1)
// but not always the offsets as well.
TEST_P(FastPath, NearPairsGiveTheSameAnswerAsTheBarriersOwnGrid) {
  const RobotariumProfile profile = profile_named(GetParam());
  int rechecked = 0, rebuilt = 0;  // with the 1 m list, which covers every reach here
  for (const bool decentralized : {false, true})
    for (std::uint64_t seed = 1; seed <= 80; ++seed) {
      // Ordinary crowds, then slow commands in tight crowds (the speed bound breaks: dropped rows
      // are re-checked, and some cutoffs widened), as in the test below.
      const Crowd c =
          seed <= 20 ? crowd(40, seed % 2 ? 0.3 : 0.4, seed) : crowd(36, 0.18, seed, 0.1);
      const BarrierOptions options{true, decentralized};
      UnicycleBarrier own(profile, {}, options);
      BarrierStats own_stats;
      std::vector<Twist> expected = c.nominal;
      const bool ok = own.filter(c.poses, expected, own_stats, {.fixed = c.fixed});
      for (const double radius_m : {1.0, 0.6, 0.55, 0.5, 0.45, 0.3, 0.2}) {
        SCOPED_TRACE(testing::Message()
                     << "seed " << seed << " radius " << radius_m << " dec " << decentralized);
        NearPairs near;
        SpatialGrid grid;
        find_near_pairs(c.poses, radius_m, grid, near);
        UnicycleBarrier shared(profile, {}, options);
        BarrierStats stats;
        std::vector<Twist> t = c.nominal;
        ASSERT_EQ(shared.filter(c.poses, t, stats, {.fixed = c.fixed, .near = &near}), ok);
        for (std::size_t i = 0; i < t.size(); ++i) {
          ASSERT_EQ(t[i].v, expected[i].v) << "robot " << i;
          ASSERT_EQ(t[i].omega, expected[i].omega) << "robot " << i;
        }
        EXPECT_EQ(stats.subproblems, own_stats.subproblems);
        EXPECT_EQ(stats.active_rows, own_stats.active_rows);
        EXPECT_EQ(stats.pair_rows, own_stats.pair_rows);
        EXPECT_EQ(stats.rows_rechecked, own_stats.rows_rechecked);
        EXPECT_EQ(stats.rebuilds, own_stats.rebuilds);
        if (radius_m == 1.0) {
          rechecked += stats.rows_rechecked > 0 ? 1 : 0;
          rebuilt += stats.rebuilds > 0 ? 1 : 0;
        }
      }
    }
  EXPECT_GT(rechecked, 10);  // both outcomes of the re-check ran on the list
  EXPECT_GT(rebuilt, 0);
}

INSTANTIATE_TEST_SUITE_P(BothProfiles, FastPath, testing::Values("v1", "v2"));

// Slow commands in a tight crowd: robots pushed apart answer faster than any nominal command,
// so the speed bound the rows were dropped with breaks. Then the dropped rows of the robots that
// broke it are checked, and the cutoff is widened only when one of them fails; either way the
// answer is the dense QP's.
TEST_P(FastPath, RebuildsOnlyWhenADroppedRowFailsAtTheAnswer) {
  const RobotariumProfile profile = profile_named(GetParam());
  int rechecked = 0, rebuilt = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const Crowd c = crowd(36, 0.18, seed, 0.1);
    UnicycleBarrier dense(profile), fast(profile, {}, BarrierOptions{true, false});
    BarrierStats dense_stats, fast_stats;
    std::vector<Twist> a = c.nominal, b = c.nominal;
    const bool dense_ok = dense.filter(c.poses, a, dense_stats, {.fixed = c.fixed});
    ASSERT_EQ(dense_ok, fast.filter(c.poses, b, fast_stats, {.fixed = c.fixed})) << "seed " << seed;
    if (!dense_ok) continue;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(a[i].v, b[i].v, 1e-9) << "seed " << seed << " robot " << i;
      EXPECT_NEAR(a[i].omega, b[i].omega, 1e-8) << "seed " << seed << " robot " << i;
    }
    rechecked += fast_stats.rows_rechecked > 0 ? 1 : 0;
    rebuilt += fast_stats.rebuilds > 0 ? 1 : 0;
  }
  EXPECT_GT(rechecked, 10);  // both branches were taken
  EXPECT_GT(rebuilt, 0);
}

TEST(PairRowCutoff, NoPairBeyondTheCutoffCanBind) {
  for (double speed : {0.01, 0.1, 0.2, 1.0, 5.0}) {
    const double cutoff = pair_row_cutoff_m(100.0, 0.17, speed);
    EXPECT_GT(cutoff, 0.17);
    for (double r = cutoff; r < cutoff + 3.0; r += 0.01) {
      const double bound = 100.0 * std::pow(r * r - 0.17 * 0.17, 3);
      EXPECT_GE(bound, 4.0 * r * speed) << "speed " << speed << " r " << r;
    }
    // And it is tight: a little closer the bound no longer holds.
    const double closer = cutoff - 1e-3;
    EXPECT_LT(100.0 * std::pow(closer * closer - 0.17 * 0.17, 3), 4.0 * closer * speed);
  }
  EXPECT_EQ(pair_row_cutoff_m(100.0, 0.17, 0.0), 0.17);
}

// Whole runs: the world after every iteration is bit-identical with the fast paths on and off.
void expect_identical_runs(ScenarioDef def, const char* policy, int iterations) {
  ScenarioDef slow = def;
  def.safety.barrier_solver = BarrierSolver::kClustered;
  slow.safety.barrier_solver = BarrierSolver::kDense;
  Simulation a(make_scenario(def), policy, 3), b(make_scenario(slow), policy, 3);
  for (int k = 0; k < iterations; ++k) {
    a.step();
    b.step();
    ASSERT_EQ(world_hash(a.world()), world_hash(b.world())) << policy << " iteration " << k;
  }
  EXPECT_GT(a.barrier_stats().subproblems, a.barrier_stats().solves);  // the split was used
  EXPECT_EQ(b.barrier_stats().subproblems, b.barrier_stats().solves);
  EXPECT_GT(a.barrier_stats().active_rows, 0);
}

TEST(FastPathRuns, AreIdenticalToTheDenseBarrierForGreedy) {
  expect_identical_runs(scaled_paper_scenario_def(20), "greedy", 1500);
}

TEST(FastPathRuns, AreIdenticalToTheDenseBarrierForEnergyAwareUnderV2) {
  ScenarioDef def = scaled_paper_scenario_def(20);
  def.robotarium_profile = "v2";
  expect_identical_runs(def, "energy-aware", 1500);
}

TEST(ScaledScenario, TilesThePaperArenaAndSitesAtThePaperDensity) {
  for (std::int64_t n : {5, 20, 50, 1000}) {
    const ScenarioDef def = scaled_paper_scenario_def(n);
    const std::int64_t tiles = (n + 4) / 5;
    const double cols = std::round((def.arena.x_max_m - def.arena.x_min_m) / 3.2);
    const double rows = std::round((def.arena.y_max_m - def.arena.y_min_m) / 2.0);
    // A near-square grid of tiles with at most one partly empty row.
    EXPECT_GE(cols * rows, static_cast<double>(tiles));
    EXPECT_LT(cols * rows - static_cast<double>(tiles), cols);
    EXPECT_EQ(def.sites.treasures.size(), static_cast<std::size_t>(5 * tiles));
    EXPECT_EQ(def.sites.bins.size(), static_cast<std::size_t>(5 * tiles));
    EXPECT_EQ(def.sites.stations.size(), static_cast<std::size_t>(2 * tiles));
    EXPECT_EQ(def.robots.count, n);
    EXPECT_NO_THROW(make_scenario(def));
  }
  const ScenarioDef one = scaled_paper_scenario_def(5);
  EXPECT_EQ(one.sites.treasures[3].position_m.x,
            paper_scenario_def().sites.treasures[3].position_m.x);
  EXPECT_EQ(one.arena.x_max_m, paper_scenario_def().arena.x_max_m);
}

}  // namespace
}  // namespace endure
