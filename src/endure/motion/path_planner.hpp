// PathPlanner: shortest collision-free paths around the static obstacles of a scenario
// (paper-spec.md, "Obstacles"; the paper's "world complexity").
//
// Design note. Obstacles are inflated by clearance_m: a disc becomes the regular kDiscSides-gon
// circumscribing the inflated disc, a polygon is offset outward (mitred at reflex corners, its
// convex corners rounded by circumscribed arcs of at most 45 degrees), so every inflated shape
// contains the true clearance region. The convex corners of the inflated shapes are the
// vertices of a visibility graph. A query (from, to) is: the direct segment if visible, else
// min over vertices u visible from `from` of |from u| + h(u), where h(u) is the graph distance
// from u to `to`. A start or goal inside an inflated obstacle is first moved to the nearest
// free point. Notches narrower than 2 * clearance_m get filled by the offset, which is
// conservative.
//
// Two methods give the same paths (lengths agree to rounding):
// - kSparse (the default): a shortest path bends only around corners, and leaves each corner
//   along a line that keeps the corner's obstacle on one side, so only such tangent pairs of
//   vertices are tested for visibility, through a grid of the shapes (and, within a shape of
//   many edges, a grid of its edges: shape_tests.hpp). h comes from a Dijkstra
//   search from the goal over these edges: done once per landmark (sites), and on demand,
//   with a small cache, for other goals. Work grows with the tangent pairs, not V^3.
// - kReference: every pair of vertices is tested against every shape and all-pairs distances
//   are tabulated (Floyd-Warshall): O(V^2) memory and O(V^3) time. The plain reference the
//   sparse method is tested against.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "endure/core/vec2.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

class PolygonEdgeIndex;

/// Shortest paths around inflated static obstacles inside the arena. Immutable after
/// construction: const queries are safe to run from several threads at once.
class PathPlanner {
 public:
  /// Sides of the regular polygon that circumscribes each inflated disc.
  static constexpr int kDiscSides = 16;
  /// next_waypoint() treats a path vertex closer than this (m) as reached and steers to the
  /// next one, so a controller that slows near its goal never stalls at a corner.
  static constexpr double kWaypointReachedM = 0.01;

  /// How paths are found (design note above).
  enum class Method { kSparse, kReference };

  /// Precomputes the visibility graph of `obstacles` (inflated by clearance_m) in `arena`.
  /// `landmarks` are goal points queried often (treasures, bins, stations): queries whose
  /// `to` equals a landmark exactly skip the goal-side visibility checks and search.
  PathPlanner(const ArenaDef& arena, const ObstaclesDef& obstacles,
              std::span<const Vec2> landmarks = {}, Method method = Method::kSparse);

  /// True if the scenario has at least one obstacle.
  bool has_obstacles() const { return !shapes_.empty(); }

  /// Length (m) of the shortest collision-free path; straight-line distance without obstacles
  /// or when the segment is clear. +infinity if `to` cannot be reached (enclosed).
  double path_length_m(Vec2 from, Vec2 to) const;

  /// The point to steer toward now: `to` if visible, else the first vertex of the shortest
  /// path (or the nearest free point when `from` is inside an inflated obstacle).
  Vec2 next_waypoint(Vec2 from, Vec2 to) const;

  /// The shortest path as a polyline: from, [escape point], vertices..., [free goal], to.
  /// Just {from, to} when no path exists.
  std::vector<Vec2> shortest_path(Vec2 from, Vec2 to) const;

  /// True if p is outside every inflated obstacle (the boundary counts as free) and inside
  /// the arena.
  bool is_free(Vec2 p) const;

  /// True if the segment [a, b] does not enter the interior of any inflated obstacle.
  bool segment_is_free(Vec2 a, Vec2 b) const;

  /// The inflated obstacles, counter-clockwise polygons (for obstacle barrier rows and plots).
  std::vector<std::vector<Vec2>> inflated_obstacles() const;

  /// Number of visibility-graph vertices (convex corners of the inflated obstacles that are
  /// free and inside the arena shrunk by clearance_m).
  std::size_t vertex_count() const { return vertices_.size(); }
  /// Visibility edges of the graph the sparse method searches (0 with kReference).
  std::size_t edge_count() const { return adj_.size() / 2; }

 private:
  struct Shape {
    std::vector<Vec2> pts;  // counter-clockwise
    Vec2 lo;                // bounding box
    Vec2 hi;
    std::shared_ptr<const PolygonEdgeIndex> edges;  // sparse method, shapes of many edges
  };
  // Shortest-path tree toward one goal (sparse method): graph distance to the goal and the
  // next vertex on the way (-1: the goal itself is next).
  struct GoalTree {
    Vec2 goal;
    std::vector<double> dist_m;
    std::vector<std::int32_t> toward;
  };
  struct GoalCache;
  struct Plan {
    double length_m;
    Vec2 start;          // free start (== from unless from was blocked)
    Vec2 goal;           // free goal (== to unless to was blocked)
    std::int32_t first;  // first graph vertex, -1 for a direct segment
    std::int32_t last;   // last graph vertex (reference method)
    bool reachable;
    const std::int32_t* toward = nullptr;   // sparse method: the goal's tree
    std::shared_ptr<const GoalTree> owner;  // keeps a cached tree alive
  };

  bool blocked(Vec2 p) const;
  bool shape_blocks_segment(const Shape& s, Vec2 a, Vec2 b) const;
  static bool shape_deep_inside(const Shape& s, Vec2 p);
  bool segment_is_free_plain(Vec2 a, Vec2 b) const;
  Vec2 nearest_free(Vec2 p) const;
  Plan plan(Vec2 from, Vec2 to) const;
  Plan plan_reference(Plan p, Vec2 to, double extra_m) const;
  Plan plan_sparse(Plan p, Vec2 to, double extra_m) const;
  void build_reference_tables(std::span<const Vec2> landmarks);
  void build_sparse_graph(std::span<const Vec2> landmarks);
  // True if the line from vertex v toward q keeps v's inflated shape on one side near v (or q
  // is v): only such lines can continue a shortest path that bends at v.
  bool tangent_at(std::size_t v, Vec2 q) const;
  void build_grid();
  // Calls f(shape index) once for each shape registered in a grid cell that the segment [a, b]
  // passes through, until f returns true; returns whether one did.
  template <class F>
  bool any_shape_along(Vec2 a, Vec2 b, F&& f) const;
  GoalTree search_from(Vec2 goal) const;
  std::shared_ptr<const GoalTree> goal_tree(Vec2 goal) const;
  double vertex_dist(std::size_t u, std::size_t v) const { return dist_[u * vertices_.size() + v]; }
  template <class F>
  void for_each_path_point(const Plan& p, Vec2 from, Vec2 to, F&& f) const;

  ArenaDef arena_;
  double clearance_m_;
  std::vector<Shape> shapes_;
  std::vector<Vec2> vertices_;
  std::vector<double> dist_;        // V x V graph distances (+inf if disconnected)
  std::vector<std::int32_t> next_;  // V x V first hop from u toward v (-1 if none)
  std::vector<Vec2> landmarks_;
  std::vector<double> to_landmark_;         // L x V: graph distance from vertex v to landmark
  std::vector<std::int32_t> landmark_via_;  // L x V: last vertex before the landmark

  Method method_;
  // Sparse method: each vertex's neighbours on its inflated shape, the graph (CSR), the
  // landmarks' trees, a grid of the shapes and the cache of other goals' trees.
  std::vector<Vec2> vertex_prev_;
  std::vector<Vec2> vertex_next_;
  std::vector<std::int32_t> adj_offsets_;
  std::vector<std::int32_t> adj_;
  std::vector<double> adj_len_m_;
  std::vector<GoalTree> landmark_trees_;
  Vec2 grid_lo_{};
  double cell_m_ = 1.0;
  std::int64_t grid_nx_ = 0;
  std::int64_t grid_ny_ = 0;
  std::vector<std::int32_t> cell_offsets_;
  std::vector<std::int32_t> cell_shapes_;
  std::shared_ptr<GoalCache> cache_;
};

}  // namespace endure
