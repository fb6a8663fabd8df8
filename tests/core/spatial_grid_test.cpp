#include "endure/core/spatial_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "endure/core/rng.hpp"

namespace endure {
namespace {

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;

std::vector<Vec2> random_points(std::size_t n, double half_w, double half_h, std::uint64_t seed) {
  Rng rng(seed, RngPurpose::kInitialPoses, 0);
  std::vector<Vec2> pts(n);
  for (Vec2& p : pts) p = {rng.uniform(-half_w, half_w), rng.uniform(-half_h, half_h)};
  return pts;
}

Pairs brute_pairs(const std::vector<Vec2>& pts, double r) {
  Pairs out;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size(); ++j) {
      const Vec2 d = pts[j] - pts[i];
      if (d.x * d.x + d.y * d.y <= r * r) out.emplace_back(i, j);
    }
  return out;
}

Pairs grid_pairs(const SpatialGrid& grid, double r) {
  Pairs out;
  grid.for_each_pair_within(r, [&](std::size_t i, std::size_t j) { out.emplace_back(i, j); });
  return out;
}

TEST(SpatialGrid, PairsMatchBruteForceOnRandomPoints) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto pts = random_points(400, 1.6, 1.0, seed);
    for (const double cell : {0.1, 0.3, 1.0}) {
      SpatialGrid grid(cell);
      grid.build(pts);
      // Radii below, at and above the cell size: the grid must be exact for any radius.
      for (const double r : {0.05, cell, 0.45, 1.3}) {
        Pairs got = grid_pairs(grid, r);
        for (const auto& [i, j] : got) ASSERT_LT(i, j);
        const std::size_t emitted = got.size();
        std::sort(got.begin(), got.end());
        ASSERT_EQ(std::unique(got.begin(), got.end()), got.end()) << "pair reported twice";
        ASSERT_EQ(emitted, got.size());
        EXPECT_EQ(got, brute_pairs(pts, r)) << "seed " << seed << " cell " << cell << " r " << r;
      }
    }
  }
}

TEST(SpatialGrid, PairAtExactlyTheRadiusIsIncluded) {
  const std::vector<Vec2> pts{{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}, {2.5, 0.0}};
  SpatialGrid grid(1.0);
  grid.build(pts);
  const Pairs expected{{0, 1}, {0, 2}};
  Pairs got = grid_pairs(grid, 1.0);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, expected);
}

TEST(SpatialGrid, NeighborQueryMatchesBruteForce) {
  const auto pts = random_points(500, 2.0, 2.0, 11);
  SpatialGrid grid(0.25);
  grid.build(pts);
  const auto queries = random_points(50, 2.5, 2.5, 12);  // some queries outside the points' box
  for (const Vec2 q : queries) {
    for (const double r : {0.1, 0.25, 0.7}) {
      std::vector<std::size_t> got;
      grid.for_each_neighbor(q, r, [&](std::size_t i, double d2) {
        EXPECT_NEAR(d2, norm_sq(pts[i] - q), 1e-12);
        got.push_back(i);
      });
      std::sort(got.begin(), got.end());
      std::vector<std::size_t> want;
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (norm_sq(pts[i] - q) <= r * r) want.push_back(i);
      EXPECT_EQ(got, want);
    }
  }
}

TEST(SpatialGrid, OrderIsDeterministicAcrossRebuilds) {
  const auto pts = random_points(300, 1.6, 1.0, 3);
  SpatialGrid a(0.2);
  a.build(pts);
  const Pairs first = grid_pairs(a, 0.2);
  // Rebuild the same grid over other points and back: same order of callbacks.
  a.build(random_points(1000, 5.0, 5.0, 4));
  a.build(pts);
  EXPECT_EQ(grid_pairs(a, 0.2), first);
  SpatialGrid b(0.2);
  b.build(pts);
  EXPECT_EQ(grid_pairs(b, 0.2), first);
}

TEST(SpatialGrid, RebuildAfterReserveKeepsBuffers) {
  SpatialGrid grid(0.5);
  grid.reserve(2000);
  const auto pts = random_points(2000, 10.0, 10.0, 5);
  grid.build(pts);
  const Pairs before = grid_pairs(grid, 0.5);
  grid.build(random_points(10, 1.0, 1.0, 6));
  EXPECT_EQ(grid.size(), 10u);
  grid.build(pts);
  EXPECT_EQ(grid_pairs(grid, 0.5), before);
}

TEST(SpatialGrid, SparseOrDegeneratePointSets) {
  SpatialGrid grid(0.01);
  grid.build(std::span<const Vec2>{});
  EXPECT_TRUE(grid_pairs(grid, 1.0).empty());
  // Two clusters very far apart with a tiny cell: the grid must widen its cells, not explode.
  std::vector<Vec2> pts{{-1e6, -1e6}, {-1e6, -1e6 + 0.005}, {1e6, 1e6}, {1e6 + 0.002, 1e6}};
  grid.build(pts);
  Pairs got = grid_pairs(grid, 0.01);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (Pairs{{0, 1}, {2, 3}}));
  // All points on one spot.
  std::vector<Vec2> same(5, Vec2{0.3, -0.2});
  grid.build(same);
  EXPECT_EQ(grid_pairs(grid, 0.0).size(), 10u);
}

TEST(SpatialGrid, BuildsFromPoses) {
  const std::vector<Pose> poses{{0.0, 0.0, 1.0}, {0.3, 0.0, 2.0}, {5.0, 5.0, 0.0}};
  SpatialGrid grid(0.5);
  grid.build(poses);
  EXPECT_EQ(grid.size(), 3u);
  EXPECT_EQ(grid_pairs(grid, 0.5), (Pairs{{0, 1}}));
}

}  // namespace
}  // namespace endure

namespace endure {
namespace {

// nearest() must be the linear scan's answer exactly (first strict minimum), including ties and
// query points far outside the grid.
std::size_t nearest_by_scan(const std::vector<Vec2>& points, Vec2 p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (norm_sq(points[i] - p) < norm_sq(points[best] - p)) best = i;
  return best;
}

TEST(SpatialGridNearest, EqualsTheLinearScanIncludingTiesAndFarQueries) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-5.0, 5.0), far(-80.0, 80.0);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Vec2> points;
    const int n = 1 + trial * 7;
    for (int i = 0; i < n; ++i) points.push_back({std::round(coord(rng)), std::round(coord(rng))});
    SpatialGrid grid(trial % 2 ? 0.5 : 2.0);
    grid.build(points);
    for (int q = 0; q < 200; ++q) {
      // Integer points on an integer lattice make exact ties common.
      const Vec2 p = q % 4 == 0 ? Vec2{far(rng), far(rng)}
                                : Vec2{std::round(coord(rng)), std::round(coord(rng) * 2) / 2};
      ASSERT_EQ(grid.nearest(p), nearest_by_scan(points, p)) << trial << " " << p.x << "," << p.y;
    }
  }
}

}  // namespace
}  // namespace endure

namespace endure {
namespace {

// for_each_neighbor() gives the points within the radius, each once, for few points (tested
// one by one) and many (the cell walk) alike, and visits them in the grid's cell order.
TEST(SpatialGridNeighbors, AreThePointsWithinTheRadiusForFewAndManyPoints) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> coord(-4.0, 4.0);
  for (std::size_t n = 1; n <= 2 * SpatialGrid::kScanAllPoints + 3; ++n) {
    std::vector<Vec2> points;
    for (std::size_t i = 0; i < n; ++i) points.push_back({coord(rng), coord(rng)});
    SpatialGrid grid(1.0);
    grid.build(points);
    for (int q = 0; q < 100; ++q) {
      const Vec2 p{coord(rng) * 1.5, coord(rng) * 1.5};
      const double radius_m = q % 10 == 0 ? points[0].x - p.x : 0.5 + 0.05 * q;
      std::vector<std::size_t> seen, expected;
      grid.for_each_neighbor(p, radius_m, [&](std::size_t i) { seen.push_back(i); });
      for (std::size_t i = 0; i < n; ++i)
        if (radius_m >= 0.0 && norm_sq(points[i] - p) <= radius_m * radius_m) expected.push_back(i);
      std::vector<std::size_t> sorted = seen;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(sorted, expected) << n << " points, query " << q;
    }
  }
}

}  // namespace
}  // namespace endure
