#include "endure/motion/path_planner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "endure/core/geometry.hpp"
#include "endure/motion/obstacle_inflation.hpp"
#include "endure/motion/path_planner_internal.hpp"
#include "endure/motion/shape_tests.hpp"

namespace endure {

using planner_detail::kInf;

namespace {

// How far past the boundary (m) a blocked point is pushed when it is moved to free space.
constexpr double kEscapePushM = 1e-6;
// Shapes with more edges than this get an edge index (sparse method); smaller ones are walked.
constexpr std::size_t kIndexedShapeEdges = 32;

Vec2 clamp_to_arena(Vec2 p, const ArenaDef& a) {
  return {std::clamp(p.x, a.x_min_m, a.x_max_m), std::clamp(p.y, a.y_min_m, a.y_max_m)};
}

}  // namespace

PathPlanner::PathPlanner(const ArenaDef& arena, const ObstaclesDef& obstacles,
                         std::span<const Vec2> landmarks, Method method)
    : arena_(arena),
      clearance_m_(std::max(0.0, obstacles.clearance_m)),
      method_(method),
      cache_(std::make_shared<GoalCache>()) {
  std::vector<InflatedObstacle> inflated;
  for (const DiscObstacleDef& d : obstacles.discs)
    inflated.push_back(inflate_disc(d, clearance_m_, kDiscSides));
  for (const PolygonObstacleDef& p : obstacles.polygons)
    inflated.push_back(inflate_polygon(p.vertices_m, clearance_m_));
  for (InflatedObstacle& inf : inflated) {
    if (inf.pts.size() < 3) continue;
    Shape s{inf.pts, inf.pts[0], inf.pts[0], nullptr};
    for (const Vec2 p : inf.pts) {
      s.lo = {std::min(s.lo.x, p.x), std::min(s.lo.y, p.y)};
      s.hi = {std::max(s.hi.x, p.x), std::max(s.hi.y, p.y)};
    }
    if (method_ == Method::kSparse && s.pts.size() > kIndexedShapeEdges)
      s.edges = std::make_shared<const PolygonEdgeIndex>(s.pts);
    shapes_.push_back(std::move(s));
  }
  if (method_ == Method::kSparse) build_grid();

  // Graph vertices: convex corners that are free, keep clearance from every true obstacle
  // (guards against self-overlapping offsets) and from the arena walls.
  const double c = clearance_m_;
  const double keep = c * (1.0 - 1e-9) - 1e-12;
  auto far_from_obstacles = [&](Vec2 p) {
    for (const DiscObstacleDef& d : obstacles.discs)
      if (distance(p, d.center_m) - d.radius_m < keep) return false;
    for (const PolygonObstacleDef& poly : obstacles.polygons)
      if (poly.vertices_m.size() >= 3 && distance_to_polygon(p, poly.vertices_m) < keep)
        return false;
    return true;
  };
  for (const InflatedObstacle& inf : inflated) {
    const std::size_t n = inf.pts.size();
    if (n < 3) continue;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 p = inf.pts[i];
      if (!inf.corner[i]) continue;
      if (p.x < arena.x_min_m + c || p.x > arena.x_max_m - c || p.y < arena.y_min_m + c ||
          p.y > arena.y_max_m - c)
        continue;
      if (blocked(p) || !far_from_obstacles(p)) continue;
      vertices_.push_back(p);
      vertex_prev_.push_back(inf.pts[(i + n - 1) % n]);
      vertex_next_.push_back(inf.pts[(i + 1) % n]);
    }
  }
  if (method_ == Method::kReference) {
    build_reference_tables(landmarks);
  } else {
    build_sparse_graph(landmarks);
  }
}

bool PathPlanner::is_free(Vec2 p) const {
  const bool in_arena = p.x >= arena_.x_min_m && p.x <= arena_.x_max_m && p.y >= arena_.y_min_m &&
                        p.y <= arena_.y_max_m;
  return in_arena && !blocked(p);
}

bool PathPlanner::shape_blocks_segment(const Shape& s, Vec2 a, Vec2 b) const {
  return s.edges ? s.edges->blocks_segment(a, b) : polygon_blocks_segment(s.pts, a, b);
}

bool PathPlanner::shape_deep_inside(const Shape& s, Vec2 p) {
  return s.edges ? s.edges->deep_inside(p) : polygon_deep_inside(p, s.pts);
}

Vec2 PathPlanner::nearest_free(Vec2 p) const {
  Vec2 q = clamp_to_arena(p, arena_);
  // Overlapping shapes can push a point from one into another; a few rounds settle it.
  for (int round = 0; round < 8; ++round) {
    const Shape* inside = nullptr;
    for (const Shape& s : shapes_) {
      if (q.x <= s.lo.x || q.x >= s.hi.x || q.y <= s.lo.y || q.y >= s.hi.y) continue;
      if (shape_deep_inside(s, q)) {
        inside = &s;
        break;
      }
    }
    if (inside == nullptr) return q;
    const Vec2 c = closest_point_on_polygon(q, inside->pts);
    const Vec2 out = c - q;
    q = clamp_to_arena(c + (kEscapePushM / norm(out)) * out, arena_);
  }
  // Still stuck (e.g. a pocket closed by several shapes): fall back to the nearest vertex.
  const Vec2 start = q;
  double best = kInf;
  for (const Vec2 v : vertices_) {
    if (distance(start, v) < best) {
      best = distance(start, v);
      q = v;
    }
  }
  return q;
}

PathPlanner::Plan PathPlanner::plan(Vec2 from, Vec2 to) const {
  Plan p{kInf, nearest_free(from), nearest_free(to), -1, -1, false, nullptr, nullptr};
  const double extra = distance(from, p.start) + distance(p.goal, to);
  if (segment_is_free(p.start, p.goal)) {
    p.length_m = extra + distance(p.start, p.goal);
    p.reachable = true;
    return p;
  }
  if (vertices_.empty()) return p;
  return method_ == Method::kReference ? plan_reference(std::move(p), to, extra)
                                       : plan_sparse(std::move(p), to, extra);
}

template <class F>
void PathPlanner::for_each_path_point(const Plan& p, Vec2 from, Vec2 to, F&& f) const {
  // f returns false to stop.
  if (!f(from)) return;
  if (!p.reachable) {
    f(to);
    return;
  }
  if (!(p.start == from) && !f(p.start)) return;
  if (p.first >= 0 && p.toward != nullptr) {
    for (std::int32_t u = p.first; u >= 0; u = p.toward[static_cast<std::size_t>(u)])
      if (!f(vertices_[static_cast<std::size_t>(u)])) return;
  } else if (p.first >= 0) {
    const std::size_t v_count = vertices_.size();
    auto u = static_cast<std::size_t>(p.first);
    const auto last = static_cast<std::size_t>(p.last);
    while (u != last) {
      if (!f(vertices_[u])) return;
      u = static_cast<std::size_t>(next_[u * v_count + last]);
    }
    if (!f(vertices_[last])) return;
  }
  if (!(p.goal == to) && !f(p.goal)) return;
  f(to);
}

double PathPlanner::path_length_m(Vec2 from, Vec2 to) const {
  if (shapes_.empty()) return distance(from, to);
  return plan(from, to).length_m;
}

Vec2 PathPlanner::next_waypoint(Vec2 from, Vec2 to) const {
  if (shapes_.empty()) return to;
  const Plan p = plan(from, to);
  Vec2 target = to;
  bool first = true;
  for_each_path_point(p, from, to, [&](Vec2 q) {
    if (first) {
      first = false;
      return true;
    }
    if (distance(from, q) > kWaypointReachedM) {
      target = q;
      return false;
    }
    return true;
  });
  return target;
}

std::vector<Vec2> PathPlanner::shortest_path(Vec2 from, Vec2 to) const {
  if (shapes_.empty()) return {from, to};
  std::vector<Vec2> path;
  for_each_path_point(plan(from, to), from, to, [&](Vec2 q) {
    path.push_back(q);
    return true;
  });
  return path;
}

std::vector<std::vector<Vec2>> PathPlanner::inflated_obstacles() const {
  std::vector<std::vector<Vec2>> out;
  for (const Shape& s : shapes_) out.push_back(s.pts);
  return out;
}

}  // namespace endure
