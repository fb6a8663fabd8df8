#include "endure/motion/path_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "endure/core/geometry.hpp"
#include "endure/core/rng.hpp"
#include "endure/motion/shape_tests.hpp"

namespace endure {
namespace {

PolygonObstacleDef rect(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

// A U opening upward: outer square [-0.5, 0.5]^2, cavity [-0.3, 0.3] x [-0.3, 0.5].
PolygonObstacleDef u_shape() {
  return {{{-0.5, -0.5},
           {0.5, -0.5},
           {0.5, 0.5},
           {0.3, 0.5},
           {0.3, -0.3},
           {-0.3, -0.3},
           {-0.3, 0.5},
           {-0.5, 0.5}}};
}

// Distance from p to the nearest true (uninflated) obstacle.
double obstacle_distance(const ObstaclesDef& obs, Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& disc : obs.discs) d = std::min(d, distance(p, disc.center_m) - disc.radius_m);
  for (const auto& poly : obs.polygons) d = std::min(d, distance_to_polygon(p, poly.vertices_m));
  return d;
}

double polyline_length(const std::vector<Vec2>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += distance(path[i - 1], path[i]);
  return len;
}

// Smallest obstacle distance along the polyline, sampled every 5 mm.
double min_clearance_along(const ObstaclesDef& obs, const std::vector<Vec2>& path) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = distance(path[i - 1], path[i]);
    const int samples = 1 + static_cast<int>(len / 0.005);
    for (int k = 0; k <= samples; ++k)
      d = std::min(
          d, obstacle_distance(obs, path[i - 1] + (k / double(samples)) * (path[i] - path[i - 1])));
  }
  return d;
}

// Shortest path around a disc of radius rho between two points outside it, blocked segment.
double tangent_arc_length(Vec2 s, Vec2 g, Vec2 o, double rho) {
  const double ds = distance(s, o);
  const double dg = distance(g, o);
  const double angle = std::acos(std::clamp(dot(s - o, g - o) / (ds * dg), -1.0, 1.0));
  const double arc = angle - std::acos(rho / ds) - std::acos(rho / dg);
  return std::sqrt(ds * ds - rho * rho) + std::sqrt(dg * dg - rho * rho) + rho * arc;
}

TEST(PathPlanner, WithoutObstaclesEverythingIsAStraightLine) {
  const PathPlanner planner(ArenaDef{}, ObstaclesDef{});
  EXPECT_FALSE(planner.has_obstacles());
  const Vec2 a{-1.0, -0.5}, b{1.2, 0.7};
  EXPECT_DOUBLE_EQ(planner.path_length_m(a, b), distance(a, b));
  EXPECT_EQ(planner.next_waypoint(a, b), b);
  EXPECT_EQ(planner.shortest_path(a, b), (std::vector<Vec2>{a, b}));
  EXPECT_TRUE(planner.is_free(a));
  EXPECT_FALSE(planner.is_free({2.0, 0.0}));  // outside the arena
}

TEST(PathPlanner, ClearSegmentIsTakenDirectlyEvenWithObstacles) {
  ObstaclesDef obs;
  obs.discs.push_back({{0.0, 0.0}, 0.2});
  const PathPlanner planner(ArenaDef{}, obs);
  const Vec2 a{-1.0, 0.6}, b{1.0, 0.6};
  EXPECT_DOUBLE_EQ(planner.path_length_m(a, b), distance(a, b));
  EXPECT_EQ(planner.next_waypoint(a, b), b);
  EXPECT_EQ(planner.shortest_path(a, b).size(), 2u);
}

TEST(PathPlanner, AroundADiscMatchesTheTangentArcLength) {
  ObstaclesDef obs;
  obs.discs.push_back({{0.1, -0.05}, 0.25});
  obs.clearance_m = 0.1;
  const PathPlanner planner(ArenaDef{}, obs);
  const double rho = 0.25 + 0.1;
  // The 16-gon lies between the inflated disc and the disc through its corners.
  const double outer = rho / std::cos(kPi / PathPlanner::kDiscSides);
  for (const auto& [s, g] : std::vector<std::pair<Vec2, Vec2>>{
           {{-1.2, 0.0}, {1.2, 0.0}}, {{-1.0, -0.3}, {1.3, 0.2}}, {{-0.8, 0.5}, {0.9, -0.6}}}) {
    const double len = planner.path_length_m(s, g);
    EXPECT_GE(len, tangent_arc_length(s, g, obs.discs[0].center_m, rho) - 1e-9);
    EXPECT_LE(len, tangent_arc_length(s, g, obs.discs[0].center_m, outer) + 1e-9);
    const auto path = planner.shortest_path(s, g);
    EXPECT_GT(path.size(), 2u);
    EXPECT_NEAR(polyline_length(path), len, 1e-9);
    EXPECT_GE(min_clearance_along(obs, path), obs.clearance_m - 1e-6);
  }
}

TEST(PathPlanner, AroundAWallThePathGoesOverItsFreeEnd) {
  ObstaclesDef obs;
  obs.polygons.push_back(rect(-0.02, -1.0, 0.02, 0.6));  // touches the bottom wall
  obs.clearance_m = 0.1;
  const PathPlanner planner(ArenaDef{}, obs);
  const Vec2 s{-0.5, 0.0}, g{0.5, 0.0};
  const auto path = planner.shortest_path(s, g);
  double top = -1.0;
  for (const Vec2 p : path) top = std::max(top, p.y);
  EXPECT_GE(top, 0.6 + obs.clearance_m - 1e-9);
  // The exact path with 0.1 m clearance: on each side a 0.762 m tangent and a 0.103 m arc
  // around a wall corner, plus 0.04 m across the top: 1.770 m. Polygonising adds under 1%.
  EXPECT_GE(planner.path_length_m(s, g), 1.769);
  EXPECT_LE(planner.path_length_m(s, g), 1.770 * 1.01);
  EXPECT_GE(min_clearance_along(obs, path), obs.clearance_m - 1e-6);
  const Vec2 w = planner.next_waypoint(s, g);
  EXPECT_LT(w.x, 0.0);  // first corner is on the start's side of the wall
  EXPECT_GT(w.y, 0.6);
}

TEST(PathPlanner, OutOfAUShapeThroughItsOpening) {
  ObstaclesDef obs;
  obs.polygons.push_back(u_shape());
  obs.clearance_m = 0.1;
  const PathPlanner planner(ArenaDef{}, obs);
  const Vec2 s{0.0, 0.0}, g{0.0, -0.8};  // inside the cavity, goal below the U
  ASSERT_TRUE(planner.is_free(s));
  const auto path = planner.shortest_path(s, g);
  double top = -1.0;
  for (const Vec2 p : path) top = std::max(top, p.y);
  EXPECT_GE(top, 0.6 - 1e-9);  // above the inflated arms
  // Up out of the opening, over an arm, down the outside, under the base: about 2.9 m.
  const double len = planner.path_length_m(s, g);
  EXPECT_GT(len, 2.7);
  EXPECT_LT(len, 3.1);
  EXPECT_GE(min_clearance_along(obs, path), obs.clearance_m - 1e-6);
  // The reverse query is as long.
  EXPECT_NEAR(planner.path_length_m(g, s), len, 1e-9);
}

ObstaclesDef cluttered_world() {
  ObstaclesDef obs;
  obs.discs.push_back({{-0.8, 0.3}, 0.15});
  obs.discs.push_back({{0.6, -0.4}, 0.2});
  obs.discs.push_back({{0.75, -0.2}, 0.12});  // overlaps the previous one once inflated
  obs.polygons.push_back(u_shape());
  obs.polygons.push_back(rect(1.0, 0.2, 1.1, 1.0));
  obs.polygons.push_back({{{-1.3, -0.6}, {-0.9, -0.8}, {-1.0, -0.3}}});  // clockwise triangle
  obs.clearance_m = 0.08;
  return obs;
}

std::vector<Vec2> random_free_points(const PathPlanner& planner, std::size_t n,
                                     std::uint64_t seed) {
  Rng rng(seed, RngPurpose::kInitialPoses, 0);
  std::vector<Vec2> out;
  while (out.size() < n) {
    const Vec2 p{rng.uniform(-1.5, 1.5), rng.uniform(-0.9, 0.9)};
    if (planner.is_free(p)) out.push_back(p);
  }
  return out;
}

TEST(PathPlanner, PathsNeverEnterObstaclesAndAreConsistent) {
  const ObstaclesDef obs = cluttered_world();
  const PathPlanner planner(ArenaDef{}, obs);
  ASSERT_GT(planner.vertex_count(), 0u);
  const auto pts = random_free_points(planner, 40, 21);
  for (std::size_t k = 0; k + 1 < pts.size(); k += 2) {
    const Vec2 s = pts[k], g = pts[k + 1];
    const auto path = planner.shortest_path(s, g);
    const double len = planner.path_length_m(s, g);
    ASSERT_TRUE(std::isfinite(len));
    EXPECT_EQ(path.front(), s);
    EXPECT_EQ(path.back(), g);
    EXPECT_NEAR(polyline_length(path), len, 1e-9);
    EXPECT_GE(len, distance(s, g) - 1e-12);
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_TRUE(planner.is_free(path[i]));
      EXPECT_GE(obstacle_distance(obs, path[i]), obs.clearance_m - 1e-6);
      if (i > 0) {
        EXPECT_TRUE(planner.segment_is_free(path[i - 1], path[i]));
      }
    }
    EXPECT_GE(min_clearance_along(obs, path), obs.clearance_m - 1e-6);
    // Symmetric lengths, and the first waypoint is the path's second point.
    EXPECT_NEAR(planner.path_length_m(g, s), len, 1e-9);
    EXPECT_EQ(planner.next_waypoint(s, g), path[1]);
  }
}

TEST(PathPlanner, LandmarkTablesGiveTheSameAnswers) {
  const ObstaclesDef obs = cluttered_world();
  const std::vector<Vec2> sites{{0.0, -0.8}, {0.0, 0.0}, {1.3, 0.8}, {-1.3, 0.8}};
  const PathPlanner plain(ArenaDef{}, obs);
  const PathPlanner with_sites(ArenaDef{}, obs, sites);
  for (const Vec2 s : random_free_points(plain, 20, 5)) {
    for (const Vec2 g : sites) {
      EXPECT_NEAR(with_sites.path_length_m(s, g), plain.path_length_m(s, g), 1e-9);
      EXPECT_EQ(with_sites.shortest_path(s, g), plain.shortest_path(s, g));
    }
  }
}

TEST(PathPlanner, StartInsideAnInflatedObstacleSteersOutFirst) {
  ObstaclesDef obs;
  obs.discs.push_back({{0.0, 0.0}, 0.2});
  obs.clearance_m = 0.1;
  const PathPlanner planner(ArenaDef{}, obs);
  const Vec2 s{0.25, 0.0};  // within the clearance band, pushed there by the barrier
  ASSERT_FALSE(planner.is_free(s));
  const Vec2 w = planner.next_waypoint(s, {-1.0, 0.0});
  EXPECT_TRUE(planner.is_free(w));
  // The nearest free point is just outside the 16-gon: straight out, less than 0.1 m away.
  EXPECT_LT(distance(s, w), 0.1);
  EXPECT_GT(w.x, s.x);
  const auto path = planner.shortest_path(s, {-1.0, 0.0});
  EXPECT_EQ(path[1], w);
  EXPECT_TRUE(std::isfinite(planner.path_length_m(s, {-1.0, 0.0})));
}

TEST(PathPlanner, EnclosedGoalIsUnreachable) {
  ObstaclesDef obs;
  obs.polygons = {rect(-0.5, -0.5, 0.5, -0.45), rect(-0.5, 0.45, 0.5, 0.5),
                  rect(-0.5, -0.5, -0.45, 0.5), rect(0.45, -0.5, 0.5, 0.5)};
  obs.clearance_m = 0.05;
  const PathPlanner planner(ArenaDef{}, obs);
  EXPECT_EQ(planner.path_length_m({1.2, 0.0}, {0.0, 0.0}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(planner.shortest_path({1.2, 0.0}, {0.0, 0.0}).size(), 2u);
}

TEST(PathPlanner, FollowingNextWaypointReachesTheGoalSafely) {
  const ObstaclesDef obs = cluttered_world();
  const PathPlanner planner(ArenaDef{}, obs);
  const auto pts = random_free_points(planner, 12, 8);
  const std::vector<std::pair<Vec2, Vec2>> trips{
      {{0.0, 0.0}, {0.0, -0.8}}, {pts[0], pts[1]}, {pts[2], pts[3]},  {pts[4], pts[5]},
      {pts[6], pts[7]},          {pts[8], pts[9]}, {pts[10], pts[11]}};
  for (const auto& [start, goal] : trips) {
    // Single integrator that slows near its waypoint, like the Robotarium si controller.
    Vec2 p = start;
    double closest = std::numeric_limits<double>::infinity();
    int steps = 0;
    for (; steps < 4000 && distance(p, goal) > 0.005; ++steps) {
      const Vec2 w = planner.next_waypoint(p, goal);
      const double d = distance(p, w);
      const double step = std::min(0.2 * 0.033, 0.5 * d);
      p += (step / d) * (w - p);
      closest = std::min(closest, obstacle_distance(obs, p));
    }
    EXPECT_LE(distance(p, goal), 0.005) << "stuck at " << p.x << ", " << p.y;
    // Corners are cut by at most kWaypointReachedM.
    EXPECT_GE(closest, obs.clearance_m - PathPlanner::kWaypointReachedM - 1e-9);
  }
}

TEST(PathPlanner, ArenaWallsCloseGapsNarrowerThanTheClearance) {
  ObstaclesDef obs;
  obs.discs.push_back({{0.0, -0.9}, 0.05});  // 0.05 m from the bottom wall
  obs.clearance_m = 0.1;
  const PathPlanner planner(ArenaDef{}, obs);
  const auto path = planner.shortest_path({-0.3, -0.9}, {0.3, -0.9});
  for (const Vec2 p : path)
    EXPECT_GE(p.y, -0.9);  // goes over the disc, not between it and the wall
  EXPECT_GT(path.size(), 2u);
}

// A random field: discs (some overlapping once inflated), rectangles, triangles of either
// orientation and an L, inside the paper arena.
ObstaclesDef random_field(std::uint64_t seed, int discs, int polygons) {
  Rng rng(seed, RngPurpose::kInitialPoses, 1);
  ObstaclesDef obs;
  obs.clearance_m = rng.uniform(0.0, 0.1);
  for (int k = 0; k < discs; ++k)
    obs.discs.push_back(
        {{rng.uniform(-1.4, 1.4), rng.uniform(-0.8, 0.8)}, rng.uniform(0.02, 0.15)});
  for (int k = 0; k < polygons; ++k) {
    const Vec2 c{rng.uniform(-1.3, 1.3), rng.uniform(-0.7, 0.7)};
    const double w = rng.uniform(0.05, 0.3), h = rng.uniform(0.05, 0.3);
    switch (k % 3) {
      case 0:
        obs.polygons.push_back(rect(c.x - w, c.y - h, c.x + w, c.y + h));
        break;
      case 1:
        obs.polygons.push_back({{{c.x, c.y}, {c.x + w, c.y + 0.3 * h}, {c.x + 0.2 * w, c.y + h}}});
        break;
      default:
        obs.polygons.push_back({{{c.x, c.y},
                                 {c.x + w, c.y},
                                 {c.x + w, c.y + 0.3 * h},
                                 {c.x + 0.3 * w, c.y + 0.3 * h},
                                 {c.x + 0.3 * w, c.y + h},
                                 {c.x, c.y + h}}});
    }
  }
  return obs;
}

TEST(PathPlanner, TheSparseMethodFindsTheReferencesPaths) {
  int around = 0;  // queries whose path bends around a corner
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const ObstaclesDef obs =
        random_field(seed, 4 + static_cast<int>(seed % 5) * 4, static_cast<int>(seed % 4));
    const PathPlanner reference(ArenaDef{}, obs, {}, PathPlanner::Method::kReference);
    const auto sites = random_free_points(reference, 4, seed + 100);
    const PathPlanner sparse(ArenaDef{}, obs, sites);
    const PathPlanner sparse_plain(ArenaDef{}, obs);
    ASSERT_EQ(sparse.vertex_count(), reference.vertex_count());
    const auto pts = random_free_points(reference, 30, seed);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Vec2 s = pts[k];
      std::vector<Vec2> goals = sites;
      goals.push_back(pts[(k + 1) % pts.size()]);
      goals.push_back({s.x + 0.1, s.y - 1.7});  // often blocked or outside: moved or refused
      for (const Vec2 g : goals) {
        const double want = reference.path_length_m(s, g);
        for (const PathPlanner* planner : {&sparse, &sparse_plain}) {
          const double got = planner->path_length_m(s, g);
          if (std::isinf(want)) {
            EXPECT_TRUE(std::isinf(got)) << "seed " << seed << " query " << k;
            continue;
          }
          EXPECT_NEAR(got, want, 1e-9 * (1.0 + want)) << "seed " << seed << " query " << k;
          const auto path = planner->shortest_path(s, g);
          EXPECT_NEAR(polyline_length(path), got, 1e-9 * (1.0 + want));
          for (std::size_t i = 1; i < path.size(); ++i)
            EXPECT_TRUE(reference.segment_is_free(path[i - 1], path[i]) ||
                        !reference.is_free(path[i - 1]) || !reference.is_free(path[i]))
                << "seed " << seed << " query " << k << " leg " << i;
        }
        around += reference.shortest_path(s, g).size() > 2 ? 1 : 0;
      }
      // The grid's visibility and freedom tests are the plain ones.
      const Vec2 q = pts[(k + 7) % pts.size()];
      EXPECT_EQ(sparse.segment_is_free(s, q), reference.segment_is_free(s, q));
      const Vec2 m = 0.5 * (s + q);
      EXPECT_EQ(sparse.is_free(m), reference.is_free(m));
    }
  }
  EXPECT_GT(around, 500);  // most queries went around obstacles: the comparison was not vacuous
}

TEST(PathPlanner, TheSparseGraphKeepsOnlyTangentPairs) {
  // 300 small discs on a grid: the full graph would test 4800^2 / 2 pairs and keep most of the
  // visible ones; the tangent pairs are a few per pair of discs that see each other.
  ObstaclesDef obs;
  for (int k = 0; k < 300; ++k)
    obs.discs.push_back({{-9.0 + 0.9 * (k % 20), -7.0 + 0.9 * (k / 20)}, 0.05});
  obs.clearance_m = 0.05;
  const ArenaDef arena{-10.0, 10.0, -10.0, 10.0};
  const PathPlanner planner(arena, obs);
  ASSERT_EQ(planner.vertex_count(), 4800u);
  EXPECT_LT(planner.edge_count(), 300u * 300u);
  const double len = planner.path_length_m({-9.45, -7.0}, {8.55, 5.6});
  EXPECT_GE(len, distance(Vec2{-9.45, -7.0}, Vec2{8.55, 5.6}));
  EXPECT_LT(len, 1.01 * distance(Vec2{-9.45, -7.0}, Vec2{8.55, 5.6}));
}

// A star polygon of `vertices` vertices alternating between radii r_out and r_out / 2 around c.
PolygonObstacleDef star(int vertices, Vec2 c, double r_out) {
  PolygonObstacleDef p;
  for (int k = 0; k < vertices; ++k) {
    const double r = k % 2 == 0 ? r_out : 0.5 * r_out;
    const double a = 2.0 * kPi * k / vertices;
    p.vertices_m.push_back(c + r * Vec2{std::cos(a), std::sin(a)});
  }
  return p;
}

TEST(PathPlanner, TheSparseMethodFindsTheReferencesPathsAroundALargePolygon) {
  // 160 vertices: the sparse planner indexes the inflated star's edges, the reference walks them.
  ObstaclesDef obs;
  obs.clearance_m = 0.005;
  obs.polygons.push_back(star(160, {0.2, 0.0}, 0.6));
  obs.discs.push_back({{-1.2, 0.5}, 0.1});
  const PathPlanner reference(ArenaDef{}, obs, {}, PathPlanner::Method::kReference);
  const PathPlanner sparse(ArenaDef{}, obs);
  ASSERT_EQ(sparse.vertex_count(), reference.vertex_count());
  ASSERT_GT(reference.inflated_obstacles().at(1).size(), 160u);
  const auto pts = random_free_points(reference, 60, 5);
  int around = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Vec2 s = pts[k], g = pts[(k + 1) % pts.size()];
    const double want = reference.path_length_m(s, g);
    EXPECT_NEAR(sparse.path_length_m(s, g), want, 1e-9 * (1.0 + want)) << "query " << k;
    around += reference.shortest_path(s, g).size() > 2 ? 1 : 0;
    const Vec2 q = pts[(k + 7) % pts.size()];
    EXPECT_EQ(sparse.segment_is_free(s, q), reference.segment_is_free(s, q)) << "query " << k;
    const Vec2 m = 0.5 * (s + q);
    EXPECT_EQ(sparse.is_free(m), reference.is_free(m)) << "query " << k;
  }
  EXPECT_GT(around, 20);
}

TEST(PathPlanner, ALargePolygonCostsAboutTheEdgesNearEachTestNotAllOfThem) {
  // A 2000-vertex star in a 40 m x 26 m arena: the set-up tests the tangent pairs of its 4000
  // corners. Walking all of the inflated star's 5000 edges in every test took 1.0e10 edge
  // tests; through its edge grid a test looks at the edges near the segment (4.4e7 in all).
  ObstaclesDef obs;
  obs.clearance_m = 0.01;
  obs.polygons.push_back(star(2000, {12.0, 0.0}, 5.0));
  const ArenaDef arena{-20.0, 20.0, -13.0, 13.0};
  const std::uint64_t before = shape_edge_tests_on_this_thread();
  const PathPlanner planner(arena, obs);
  const std::uint64_t tests = shape_edge_tests_on_this_thread() - before;
  ASSERT_GT(planner.vertex_count(), 1500u);
  EXPECT_GT(tests, 0u);
  EXPECT_LT(tests, 200'000'000u);
  // Still a correct planner: around the star, not through it.
  const Vec2 from{5.0, 0.0}, to{19.0, 0.0};
  EXPECT_FALSE(planner.segment_is_free(from, to));
  EXPECT_GT(planner.path_length_m(from, to), distance(from, to));
  EXPECT_LT(planner.path_length_m(from, to), 2.0 * distance(from, to));
}

}  // namespace
}  // namespace endure
