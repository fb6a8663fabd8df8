#include "endure/core/geometry.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace endure {

namespace {
const std::vector<Vec2> kSquare{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
const std::vector<Vec2> kUShape{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
}  // namespace

TEST(Geometry, ClosestPointOnSegmentClampsToEnds) {
  EXPECT_EQ(closest_point_on_segment({-1, 1}, {0, 0}, {2, 0}), (Vec2{0, 0}));
  EXPECT_EQ(closest_point_on_segment({1, 1}, {0, 0}, {2, 0}), (Vec2{1, 0}));
  EXPECT_EQ(closest_point_on_segment({5, -1}, {0, 0}, {2, 0}), (Vec2{2, 0}));
}

TEST(Geometry, PointInPolygonHandlesNonConvexShapes) {
  EXPECT_TRUE(point_in_polygon({0.5, 0.5}, kSquare));
  EXPECT_FALSE(point_in_polygon({1.5, 0.5}, kSquare));
  EXPECT_FALSE(point_in_polygon({1.0, 0.5}, kSquare));  // boundary is outside
  EXPECT_TRUE(point_in_polygon({0.5, 2.5}, kUShape));
  EXPECT_FALSE(point_in_polygon({1.5, 2.5}, kUShape));  // inside the notch
  EXPECT_TRUE(point_in_polygon({1.5, 0.5}, kUShape));
}

TEST(Geometry, DistanceToPolygonIsZeroInsideAndEuclideanOutside) {
  EXPECT_DOUBLE_EQ(distance_to_polygon({0.5, 0.5}, kSquare), 0.0);
  EXPECT_DOUBLE_EQ(distance_to_polygon({2.0, 0.5}, kSquare), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_polygon({4.0, 5.0}, kSquare), 5.0);
}

TEST(Geometry, SegmentsIntersectIncludingTouching) {
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 0}, {1, 0}, {1, 1}));   // shared end point
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));  // collinear, apart
  EXPECT_DOUBLE_EQ(segment_distance({0, 0}, {1, 0}, {0, 1}, {1, 1}), 1.0);
}

TEST(Geometry, SignedAreaFollowsOrientation) {
  EXPECT_DOUBLE_EQ(polygon_signed_area(kSquare), 1.0);
  const std::vector<Vec2> clockwise{kSquare.rbegin(), kSquare.rend()};
  EXPECT_DOUBLE_EQ(polygon_signed_area(clockwise), -1.0);
}

}  // namespace endure
