#include "endure/core/near_pairs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "endure/core/rng.hpp"

namespace endure {
namespace {

using Pairs = std::vector<std::pair<std::int32_t, std::int32_t>>;

// The pairs as given, checking i < j in each and the promised ascending (i, j) order.
Pairs pairs_of(const NearPairs& near) {
  Pairs out;
  for (const RobotPair& p : near.pairs) {
    EXPECT_LT(p.i, p.j);
    out.emplace_back(p.i, p.j);
  }
  EXPECT_TRUE(std::is_sorted(out.begin(), out.end()));
  return out;
}

// Both paths (all pairs below kNearPairsGridThreshold, the grid at or above it) find exactly the
// pairs the squared-distance test accepts, each once, including pairs exactly radius_m apart, in
// ascending (i, j) order.
TEST(NearPairs, FindsExactlyThePairsWithinTheRadius) {
  for (const std::size_t n : {0u, 1u, 10u, 47u, 48u, 400u}) {
    Rng rng(3, RngPurpose::kInitialPoses, n);
    std::vector<Pose> poses(n);
    for (Pose& p : poses) p = {rng.uniform(-4.0, 4.0), rng.uniform(-2.5, 2.5), 0.0};
    if (n >= 10) {
      poses[1] = {poses[0].x + 0.5, poses[0].y, 0.0};  // exactly 0.5 m: on the boundary
      poses[2] = poses[3];                             // same spot
    }
    for (const double radius_m : {0.0, 0.5, 1.0}) {
      SCOPED_TRACE(testing::Message() << "n " << n << " radius " << radius_m);
      Pairs expected;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
          const Vec2 d = poses[j].position() - poses[i].position();
          if (d.x * d.x + d.y * d.y <= radius_m * radius_m)
            expected.emplace_back(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
        }
      NearPairs near;
      SpatialGrid grid;
      find_near_pairs(poses, radius_m, grid, near);
      EXPECT_EQ(near.radius_m, radius_m);
      EXPECT_EQ(pairs_of(near), expected);
      if (n >= 10) {
        EXPECT_FALSE(expected.empty());
      }
    }
  }
}

TEST(NearPairs, CoversADistanceOnlyWithRoomForBothOffsets) {
  NearPairs near;
  near.radius_m = 1.0;
  EXPECT_TRUE(near.covers(0.5, 0.05));
  EXPECT_TRUE(near.covers(0.89, 0.05));
  EXPECT_FALSE(near.covers(0.95, 0.05));  // 0.95 + 2 x 0.05 > 1
  EXPECT_FALSE(near.covers(1.0, 0.0));    // no room for rounding
}

// Robots drifting a few millimetres per call, as in a simulation, and once one jumping: every call
// finds exactly the pairs a fresh sweep finds, and the grid is swept again only when some robot
// has moved half the skin since the last sweep.
TEST(NearPairFinder, KeepsFindingExactlyTheFreshSweepsPairsWithFewerSweeps) {
  const std::size_t n = 300;
  Rng rng(5, RngPurpose::kInitialPoses, n);
  std::vector<Pose> poses(n);
  std::vector<Vec2> velocity(n);
  for (std::size_t i = 0; i < n; ++i) {
    poses[i] = {rng.uniform(-6.0, 6.0), rng.uniform(-4.0, 4.0), 0.0};
    velocity[i] = {rng.uniform(-0.0066, 0.0066), rng.uniform(-0.0066, 0.0066)};
  }
  NearPairFinder finder(0.1);
  NearPairs kept, fresh;
  SpatialGrid grid;
  const int calls = 60;
  for (int call = 0; call < calls; ++call) {
    if (call == 40) poses[7] = {poses[8].x + 0.3, poses[8].y, 0.0};  // a jump: sweep again
    finder.find(poses, 1.0, kept);
    find_near_pairs(poses, 1.0, grid, fresh);
    ASSERT_EQ(pairs_of(kept), pairs_of(fresh)) << "call " << call;
    EXPECT_EQ(kept.radius_m, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      poses[i].x += velocity[i].x;
      poses[i].y += velocity[i].y;
    }
  }
  // At most 9.3 mm per call, so half the 0.1 m skin lasts at least 5 calls.
  EXPECT_GE(finder.sweeps(), 2);
  EXPECT_LE(finder.sweeps(), calls / 5 + 2);
  const std::int64_t before = finder.sweeps();
  finder.find(poses, 0.5, kept);  // another radius: sweep again
  EXPECT_EQ(finder.sweeps(), before + 1);
  find_near_pairs(poses, 0.5, grid, fresh);
  EXPECT_EQ(pairs_of(kept), pairs_of(fresh));
}

}  // namespace
}  // namespace endure
