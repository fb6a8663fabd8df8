#include "endure/comms/comm_graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "endure/core/rng.hpp"

namespace endure {
namespace {

std::vector<std::int32_t> ids(std::span<const std::int32_t> s) {
  return {s.begin(), s.end()};
}

// The graph as the simulation builds it: pairs within range from the grid, then the rows.
void fast_graph(std::span<const Pose> poses, std::span<const std::uint8_t> alive, double range_m,
                CommGraph& out) {
  SpatialGrid grid;
  NearPairs near;
  find_near_pairs(poses, range_m, grid, near);
  build_comm_graph(near, alive, out);
}
CommGraph fast_graph(std::span<const Pose> poses, std::span<const std::uint8_t> alive,
                     double range_m) {
  CommGraph g;
  fast_graph(poses, alive, range_m, g);
  return g;
}

std::vector<Pose> chain(std::size_t n, double spacing_m) {
  std::vector<Pose> poses;
  for (std::size_t i = 0; i < n; ++i)
    poses.push_back({static_cast<double>(i) * spacing_m, 0.0, 0.0});
  return poses;
}

TEST(CommGraph, ChainOfFourIsThreeHopsEndToEnd) {
  const auto poses = chain(4, 0.9);
  const std::vector<std::uint8_t> alive(4, 1);
  const CommGraph g = fast_graph(poses, alive, 1.0);
  EXPECT_EQ(g.robot_count(), 4u);
  EXPECT_EQ(g.edge_count(), 3u);
  EXPECT_EQ(ids(g.neighbors_of(0)), (std::vector<std::int32_t>{1}));
  EXPECT_EQ(ids(g.neighbors_of(1)), (std::vector<std::int32_t>{0, 2}));
  EXPECT_EQ(g.component_count, 1);
  EXPECT_TRUE(g.same_component(0, 3));
  EXPECT_EQ(hop_distances(g, 0), (std::vector<std::int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(hop_distances(g, 2), (std::vector<std::int32_t>{2, 1, 0, 1}));
}

TEST(CommGraph, RangeIsInclusive) {
  const std::vector<Pose> poses{{0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}};
  const std::vector<std::uint8_t> alive(2, 1);
  EXPECT_EQ(fast_graph(poses, alive, 0.5).edge_count(), 1u);
  EXPECT_EQ(fast_graph(poses, alive, 0.4999).edge_count(), 0u);
}

TEST(CommGraph, TwoClustersAreTwoComponentsNumberedBySmallestMember) {
  // Robots 1 and 3 on the left, 0, 2 and 4 on the right.
  const std::vector<Pose> poses{
      {1.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {1.2, 0.1, 0.0}, {-1.1, 0.2, 0.0}, {1.3, -0.2, 0.0}};
  const std::vector<std::uint8_t> alive(5, 1);
  const CommGraph g = fast_graph(poses, alive, 0.5);
  EXPECT_EQ(g.component_count, 2);
  EXPECT_EQ(g.component, (std::vector<std::int32_t>{0, 1, 0, 1, 0}));
  EXPECT_FALSE(g.same_component(0, 1));
  EXPECT_TRUE(g.same_component(1, 3));
  EXPECT_EQ(hop_distances(g, 1), (std::vector<std::int32_t>{-1, 0, -1, 1, -1}));
}

TEST(CommGraph, DeadRelaySplitsAChain) {
  const auto poses = chain(5, 0.9);
  std::vector<std::uint8_t> alive(5, 1);
  alive[2] = 0;
  const CommGraph g = fast_graph(poses, alive, 1.0);
  EXPECT_TRUE(g.neighbors_of(2).empty());
  EXPECT_EQ(ids(g.neighbors_of(1)), (std::vector<std::int32_t>{0}));
  EXPECT_EQ(g.edge_count(), 2u);
  // {0,1}, {2} (dead, alone), {3,4}.
  EXPECT_EQ(g.component_count, 3);
  EXPECT_EQ(g.component, (std::vector<std::int32_t>{0, 0, 1, 2, 2}));
  EXPECT_FALSE(g.same_component(0, 4));
  EXPECT_EQ(hop_distances(g, 0), (std::vector<std::int32_t>{0, 1, -1, -1, -1}));
}

TEST(CommGraph, DeadRobotsOnTheSameSpotAreStillSeparate) {
  const std::vector<Pose> poses(3, Pose{0.2, 0.2, 0.0});
  const std::vector<std::uint8_t> alive{0, 0, 1};
  const CommGraph g = fast_graph(poses, alive, 1.0);
  EXPECT_EQ(g.edge_count(), 0u);
  EXPECT_EQ(g.component_count, 3);
}

TEST(CommGraph, EmptyTeam) {
  const CommGraph g = fast_graph({}, {}, 1.0);
  EXPECT_EQ(g.robot_count(), 0u);
  EXPECT_EQ(g.component_count, 0);
  EXPECT_TRUE(hop_distances(g, 0).empty());
}

// Reference components: smallest reachable index, found by BFS from every robot.
std::vector<std::int32_t> min_reachable(const CommGraph& g) {
  std::vector<std::int32_t> out(g.robot_count());
  for (std::size_t i = 0; i < g.robot_count(); ++i) {
    const auto hops = hop_distances(g, i);
    std::size_t m = i;
    for (std::size_t j = 0; j < hops.size(); ++j)
      if (hops[j] >= 0) m = std::min(m, j);
    out[i] = static_cast<std::int32_t>(m);
  }
  return out;
}

void expect_same_graph(const CommGraph& a, const CommGraph& b) {
  EXPECT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.component, b.component);
  EXPECT_EQ(a.component_count, b.component_count);
}

TEST(CommGraph, FastAndReferenceAgreeOnRandomTeams) {
  for (const std::size_t n : {10u, 47u, 48u, 200u, 1500u}) {
    Rng rng(7, RngPurpose::kInitialPoses, n);
    // Paper-like density: the Robotarium arena grows with the team (5 robots per 6.4 m^2).
    const double half_w = 1.6 * std::sqrt(static_cast<double>(n) / 5.0);
    const double half_h = 1.0 * std::sqrt(static_cast<double>(n) / 5.0);
    std::vector<Pose> poses(n);
    std::vector<std::uint8_t> alive(n);
    for (std::size_t i = 0; i < n; ++i) {
      poses[i] = {rng.uniform(-half_w, half_w), rng.uniform(-half_h, half_h), 0.0};
      alive[i] = rng.bernoulli(0.9) ? 1 : 0;
    }
    for (const double range : {0.3, 1.0}) {
      const CommGraph brute = comm_graph_reference(poses, alive, range);
      CommGraph grid;
      fast_graph(poses, alive, range, grid);
      SCOPED_TRACE(testing::Message() << "n " << n << " range " << range);
      expect_same_graph(brute, grid);
      // Every edge joins two alive robots within range, both rows list it, rows ascend.
      for (std::size_t i = 0; i < n; ++i) {
        const auto row = grid.neighbors_of(i);
        EXPECT_TRUE(std::is_sorted(row.begin(), row.end()));
        for (const std::int32_t j : row) {
          EXPECT_TRUE(alive[i] && alive[static_cast<std::size_t>(j)]);
          EXPECT_LE(distance(poses[i].position(), poses[static_cast<std::size_t>(j)].position()),
                    range);
          const auto back = grid.neighbors_of(static_cast<std::size_t>(j));
          EXPECT_TRUE(std::binary_search(back.begin(), back.end(), static_cast<std::int32_t>(i)));
        }
      }
      if (n <= 200) {
        // Components: same id exactly when the smallest reachable robot is the same.
        const auto roots = min_reachable(grid);
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = 0; j < n; ++j)
            ASSERT_EQ(grid.same_component(i, j), roots[i] == roots[j]);
      }
    }
  }
}

TEST(CommGraph, RebuildingIntoTheSameGraphGivesTheSameResult) {
  const auto poses = chain(60, 0.5);
  const std::vector<std::uint8_t> alive(60, 1);
  CommGraph g;
  fast_graph(poses, alive, 1.0, g);
  const CommGraph first = g;
  fast_graph(chain(100, 0.1), std::vector<std::uint8_t>(100, 1), 1.0, g);
  fast_graph(poses, alive, 1.0, g);
  expect_same_graph(first, g);
  EXPECT_EQ(g.edge_count(), 59u + 58u);
}

}  // namespace
}  // namespace endure
