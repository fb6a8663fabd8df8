#include "endure/motion/shape_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "endure/core/geometry.hpp"
#include "endure/core/rng.hpp"
#include "endure/motion/path_planner.hpp"

namespace endure {
namespace {

// A star of `spikes` spikes between radii r_in and r_out (randomly jittered), counter-clockwise.
std::vector<Vec2> random_star(Rng& rng, int spikes, Vec2 centre, double r_in, double r_out) {
  std::vector<Vec2> pts;
  for (int k = 0; k < 2 * spikes; ++k) {
    const double r = (k % 2 == 0 ? r_out : r_in) * rng.uniform(0.8, 1.0);
    const double a = 2.0 * kPi * (k + rng.uniform(-0.3, 0.3)) / (2 * spikes);
    pts.push_back(centre + r * Vec2{std::cos(a), std::sin(a)});
  }
  return pts;
}

// An axis-aligned comb on a 0.1 m lattice: long collinear runs, parallel edges and vertices that
// lattice segments pass exactly through.
std::vector<Vec2> comb(int teeth) {
  std::vector<Vec2> pts{{0.0, 0.0}, {0.2 * teeth, 0.0}};
  for (int k = teeth - 1; k >= 0; --k) {
    const double x = 0.2 * k;
    pts.push_back({x + 0.2, 0.5 + 0.1 * (k % 3)});
    pts.push_back({x + 0.1, 0.5 + 0.1 * (k % 3)});
    pts.push_back({x + 0.1, 0.1});
    pts.push_back({x, 0.1});
  }
  return pts;
}

// The shapes the planner works on: a star inflated by the planner's offset (arcs at the tips).
std::vector<Vec2> inflated_star(Rng& rng, int spikes) {
  ObstaclesDef obs;
  obs.clearance_m = 0.05;
  obs.polygons.push_back({random_star(rng, spikes, {0.0, 0.0}, 0.4, 0.9)});
  const PathPlanner planner(ArenaDef{}, obs);
  return planner.inflated_obstacles().at(0);
}

// Query points: random ones around the polygon, its vertices, points on and near its edges.
Vec2 query_point(Rng& rng, const std::vector<Vec2>& pts, Vec2 lo, Vec2 hi) {
  const auto vertex = [&] {
    return pts[static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(pts.size())))];
  };
  const double kind = rng.uniform01();
  if (kind < 0.4) return {rng.uniform(lo.x - 0.1, hi.x + 0.1), rng.uniform(lo.y - 0.1, hi.y + 0.1)};
  if (kind < 0.6) return vertex();
  const std::size_t i = static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(pts.size())));
  const Vec2 c = pts[i], d = pts[(i + 1) % pts.size()];
  const Vec2 on = c + rng.uniform01() * (d - c);
  if (kind < 0.8) return on;
  const Vec2 normal{d.y - c.y, c.x - d.x};
  return on + (rng.uniform(-1e-8, 1e-8) / norm(normal)) * normal;
}

struct Counts {
  int blocked = 0;
  int free = 0;
  int inside = 0;
  int outside = 0;
};

Counts expect_same_answers(const std::vector<Vec2>& pts, std::uint64_t seed, int queries) {
  const PolygonEdgeIndex index(pts);
  Vec2 lo = pts[0], hi = pts[0];
  for (const Vec2 p : pts) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  Rng rng(seed, RngPurpose::kInitialPoses, 1);
  Counts counts;
  for (int q = 0; q < queries; ++q) {
    const Vec2 a = query_point(rng, pts, lo, hi);
    Vec2 b = query_point(rng, pts, lo, hi);
    if (q % 3 == 1) b = a + Vec2{rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)};
    if (q % 5 == 0) {
      // Along an edge, past its ends, or from a vertex straight through the next one.
      const auto i = static_cast<std::size_t>(q / 5) % pts.size();
      const Vec2 c = pts[i], d = pts[(i + 1) % pts.size()];
      b = q % 2 == 0 ? c + 3.0 * (d - c) : d;
    }
    if (a == b) continue;
    const bool want = polygon_blocks_segment(pts, a, b);
    EXPECT_EQ(index.blocks_segment(a, b), want)
        << "seed " << seed << " query " << q << ": (" << a.x << ", " << a.y << ") -> (" << b.x
        << ", " << b.y << ")";
    (want ? counts.blocked : counts.free) += 1;
    const bool in = polygon_deep_inside(a, pts);
    EXPECT_EQ(index.deep_inside(a), in) << "seed " << seed << " point " << q;
    (in ? counts.inside : counts.outside) += 1;
  }
  return counts;
}

TEST(PolygonEdgeIndex, AnswersAsThePlainTestsOnRandomStars) {
  Counts total;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed, RngPurpose::kInitialPoses, 0);
    const int spikes = 20 + 30 * static_cast<int>(seed);
    const Counts c =
        expect_same_answers(random_star(rng, spikes, {0.3, -0.2}, 0.5, 1.5), seed, 3000);
    total.blocked += c.blocked;
    total.free += c.free;
    total.inside += c.inside;
    total.outside += c.outside;
  }
  // Both answers came up often: the comparison was not vacuous.
  EXPECT_GT(total.blocked, 3000);
  EXPECT_GT(total.free, 3000);
  EXPECT_GT(total.inside, 2000);
  EXPECT_GT(total.outside, 3000);
}

TEST(PolygonEdgeIndex, AnswersAsThePlainTestsOnInflatedStars) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Rng rng(seed, RngPurpose::kInitialPoses, 0);
    const Counts c =
        expect_same_answers(inflated_star(rng, 40 * static_cast<int>(seed)), seed, 3000);
    EXPECT_GT(c.blocked, 300) << seed;
    EXPECT_GT(c.free, 150) << seed;
    EXPECT_GT(c.inside, 100) << seed;
  }
}

TEST(PolygonEdgeIndex, AnswersAsThePlainTestsOnALatticeComb) {
  const std::vector<Vec2> pts = comb(40);
  ASSERT_GT(polygon_signed_area(pts), 0.0);
  const Counts c = expect_same_answers(pts, 7, 4000);
  EXPECT_GT(c.blocked, 300);
  EXPECT_GT(c.free, 300);
  // Lattice segments: horizontal and vertical ones along and across the comb's edges.
  const PolygonEdgeIndex index(pts);
  int blocked = 0;
  for (int i = -1; i <= 82; ++i)
    for (int j = -1; j <= 8; ++j) {
      const Vec2 p{0.1 * i, 0.1 * j};
      for (const Vec2 q : {p + Vec2{0.7, 0.0}, p + Vec2{0.0, 0.4}, p + Vec2{0.3, 0.3}}) {
        const bool want = polygon_blocks_segment(pts, p, q);
        EXPECT_EQ(index.blocks_segment(p, q), want) << i << " " << j;
        blocked += want ? 1 : 0;
      }
      EXPECT_EQ(index.deep_inside(p), polygon_deep_inside(p, pts)) << i << " " << j;
    }
  EXPECT_GT(blocked, 100);
}

TEST(PolygonEdgeIndex, TestsFarFewerEdgesThanThePlainWalk) {
  Rng rng(3, RngPurpose::kInitialPoses, 0);
  const std::vector<Vec2> pts = random_star(rng, 1000, {0.0, 0.0}, 2.5, 5.0);
  const PolygonEdgeIndex index(pts);
  Rng q(4, RngPurpose::kInitialPoses, 1);
  const std::uint64_t before = shape_edge_tests_on_this_thread();
  constexpr int kQueries = 200;
  for (int k = 0; k < kQueries; ++k) {
    const Vec2 a = pts[static_cast<std::size_t>(q.uniform(0.0, 2000.0))];
    const Vec2 b{q.uniform(-6.0, 6.0), q.uniform(-6.0, 6.0)};
    if (!(a == b)) (void)index.blocks_segment(a, b);
    (void)index.deep_inside(b);
  }
  const std::uint64_t indexed = shape_edge_tests_on_this_thread() - before;
  // The plain walk looks at all 2000 edges at least once per segment.
  EXPECT_LT(indexed, kQueries * 2000u / 4u);
  EXPECT_GT(indexed, 0u);
}

}  // namespace
}  // namespace endure
