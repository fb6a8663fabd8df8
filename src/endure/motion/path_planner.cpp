#include "endure/motion/path_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/core/geometry.hpp"

namespace endure {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A point counts as inside an inflated obstacle only if it is deeper than this (m), so points on
// the boundary (path vertices, edges the path slides along) stay free despite rounding.
constexpr double kInsideTolM = 1e-9;
// How far past the boundary (m) a blocked point is pushed when it is moved to free space.
constexpr double kEscapePushM = 1e-6;
// Largest arc (rad) one circumscribing segment replaces when rounding a convex corner.
constexpr double kMaxArcStepRad = kPi / 4.0;

struct Inflated {
  std::vector<Vec2> pts;
  std::vector<bool> corner;  // convex corner, usable as a graph vertex
};

Vec2 outward_normal(Vec2 edge) {
  // Counter-clockwise polygons have their interior on the left, so outward is the right side.
  const double len = norm(edge);
  return {edge.y / len, -edge.x / len};
}

Vec2 unit_at(double angle_rad) {
  return {std::cos(angle_rad), std::sin(angle_rad)};
}

std::vector<Vec2> counter_clockwise(std::span<const Vec2> in) {
  std::vector<Vec2> pts;
  for (const Vec2 p : in)
    if (pts.empty() || !(pts.back() == p)) pts.push_back(p);
  while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  if (polygon_signed_area(pts) < 0.0) std::reverse(pts.begin(), pts.end());
  return pts;
}

// Offsets a simple polygon outward by c: edges move out by c, convex corners are rounded by
// circumscribed arcs (so the result contains the disc of radius c around every corner) and
// reflex corners are mitred (the two moved edges meet exactly there).
Inflated inflate_polygon(std::span<const Vec2> polygon, double c) {
  const std::vector<Vec2> pts = counter_clockwise(polygon);
  Inflated out;
  const std::size_t n = pts.size();
  if (n < 3) return out;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 v = pts[i];
    const Vec2 e1 = v - pts[(i + n - 1) % n];
    const Vec2 e2 = pts[(i + 1) % n] - v;
    const Vec2 n1 = outward_normal(e1);
    const Vec2 n2 = outward_normal(e2);
    const double turn = cross(e1, e2);
    const bool convex = turn > 0.0 || (turn == 0.0 && dot(e1, e2) < 0.0);
    if (c <= 0.0) {
      out.pts.push_back(v);
      out.corner.push_back(convex);
    } else if (convex) {
      const double phi = std::atan2(cross(n1, n2), dot(n1, n2));
      const double turn_rad = phi > 0.0 ? phi : kPi;  // a spike turns by pi
      const double pieces = std::max(1.0, std::ceil(turn_rad / kMaxArcStepRad));
      const double step = turn_rad / pieces;
      const double radius = c / std::cos(step / 2.0);
      const double a1 = std::atan2(n1.y, n1.x);
      for (int j = 0; j < static_cast<int>(pieces); ++j) {
        out.pts.push_back(v + radius * unit_at(a1 + (j + 0.5) * step));
        out.corner.push_back(true);
      }
    } else if (turn < 0.0) {
      const double denom = 1.0 + dot(n1, n2);
      out.pts.push_back(denom > 1e-9 ? v + (c / denom) * (n1 + n2) : v + c * n1);
      out.corner.push_back(false);
    } else {
      out.pts.push_back(v + c * n1);  // straight-through vertex
      out.corner.push_back(false);
    }
  }
  return out;
}

Inflated inflate_disc(const DiscObstacleDef& d, double c) {
  Inflated out;
  const double radius = (d.radius_m + c) / std::cos(kPi / PathPlanner::kDiscSides);
  for (int j = 0; j < PathPlanner::kDiscSides; ++j) {
    out.pts.push_back(d.center_m + radius * unit_at(2.0 * kPi * j / PathPlanner::kDiscSides));
    out.corner.push_back(true);
  }
  return out;
}

bool boxes_overlap(Vec2 lo1, Vec2 hi1, Vec2 lo2, Vec2 hi2) {
  return lo1.x <= hi2.x && lo2.x <= hi1.x && lo1.y <= hi2.y && lo2.y <= hi1.y;
}

Vec2 clamp_to_arena(Vec2 p, const ArenaDef& a) {
  return {std::clamp(p.x, a.x_min_m, a.x_max_m), std::clamp(p.y, a.y_min_m, a.y_max_m)};
}

// Parameters t along [a, a + r] where the segment meets edge [c, d]; collinear overlaps add
// both ends of the overlap.
template <class Out>
void edge_hits(Vec2 a, Vec2 r, double rr, Vec2 c, Vec2 d, Out& ts) {
  constexpr double kEps = 1e-9;
  const Vec2 e = d - c;
  const Vec2 qp = c - a;
  const double den = cross(r, e);
  if (den * den > 1e-28 * rr * norm_sq(e)) {
    const double t = cross(qp, e) / den;
    const double u = cross(qp, r) / den;
    if (t >= -kEps && t <= 1.0 + kEps && u >= -kEps && u <= 1.0 + kEps)
      ts.push_back(std::clamp(t, 0.0, 1.0));
    return;
  }
  if (std::abs(cross(qp, r)) > 1e-12 * std::sqrt(rr) * (1.0 + norm(qp))) return;  // parallel
  const double t0 = dot(qp, r) / rr;
  const double t1 = dot(d - a, r) / rr;
  if (std::max(t0, t1) < 0.0 || std::min(t0, t1) > 1.0) return;
  ts.push_back(std::clamp(t0, 0.0, 1.0));
  ts.push_back(std::clamp(t1, 0.0, 1.0));
}

// True if p is inside the polygon deeper than kInsideTolM. Crossing number first (cheap); the
// boundary distance only for points found inside.
bool deep_inside(Vec2 p, const std::vector<Vec2>& pts) {
  bool inside = false;
  const std::size_t n = pts.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = pts[i];
    const Vec2 b = pts[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y))
      inside = !inside;
  }
  return inside && distance(p, closest_point_on_polygon(p, pts)) > kInsideTolM;
}

}  // namespace

PathPlanner::PathPlanner(const ArenaDef& arena, const ObstaclesDef& obstacles,
                         std::span<const Vec2> landmarks)
    : arena_(arena), clearance_m_(std::max(0.0, obstacles.clearance_m)) {
  std::vector<Inflated> inflated;
  for (const DiscObstacleDef& d : obstacles.discs)
    inflated.push_back(inflate_disc(d, clearance_m_));
  for (const PolygonObstacleDef& p : obstacles.polygons)
    inflated.push_back(inflate_polygon(p.vertices_m, clearance_m_));
  for (Inflated& inf : inflated) {
    if (inf.pts.size() < 3) continue;
    Shape s{inf.pts, inf.pts[0], inf.pts[0]};
    for (const Vec2 p : inf.pts) {
      s.lo = {std::min(s.lo.x, p.x), std::min(s.lo.y, p.y)};
      s.hi = {std::max(s.hi.x, p.x), std::max(s.hi.y, p.y)};
    }
    shapes_.push_back(std::move(s));
  }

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
  for (const Inflated& inf : inflated) {
    for (std::size_t i = 0; i < inf.pts.size(); ++i) {
      const Vec2 p = inf.pts[i];
      if (!inf.corner[i]) continue;
      if (p.x < arena.x_min_m + c || p.x > arena.x_max_m - c || p.y < arena.y_min_m + c ||
          p.y > arena.y_max_m - c)
        continue;
      if (blocked(p) || !far_from_obstacles(p)) continue;
      vertices_.push_back(p);
    }
  }

  // Visibility edges, then all-pairs shortest paths (Floyd-Warshall; V is a few hundred).
  const std::size_t v_count = vertices_.size();
  dist_.assign(v_count * v_count, kInf);
  next_.assign(v_count * v_count, -1);
  for (std::size_t u = 0; u < v_count; ++u) {
    dist_[u * v_count + u] = 0.0;
    next_[u * v_count + u] = static_cast<std::int32_t>(u);
    for (std::size_t v = u + 1; v < v_count; ++v) {
      if (!segment_is_free(vertices_[u], vertices_[v])) continue;
      const double d = distance(vertices_[u], vertices_[v]);
      dist_[u * v_count + v] = dist_[v * v_count + u] = d;
      next_[u * v_count + v] = static_cast<std::int32_t>(v);
      next_[v * v_count + u] = static_cast<std::int32_t>(u);
    }
  }
  for (std::size_t k = 0; k < v_count; ++k) {
    for (std::size_t u = 0; u < v_count; ++u) {
      const double duk = dist_[u * v_count + k];
      if (duk == kInf) continue;
      for (std::size_t v = 0; v < v_count; ++v) {
        const double through = duk + dist_[k * v_count + v];
        if (through < dist_[u * v_count + v]) {
          dist_[u * v_count + v] = through;
          next_[u * v_count + v] = next_[u * v_count + k];
        }
      }
    }
  }

  // Goal-side tables for landmarks that are free points.
  for (const Vec2 g : landmarks) {
    if (!has_obstacles() || !is_free(g)) continue;
    landmarks_.push_back(g);
    std::vector<bool> sees(v_count);
    for (std::size_t w = 0; w < v_count; ++w) sees[w] = segment_is_free(vertices_[w], g);
    for (std::size_t v = 0; v < v_count; ++v) {
      double best = kInf;
      std::int32_t via = -1;
      for (std::size_t w = 0; w < v_count; ++w) {
        if (!sees[w]) continue;
        const double d = vertex_dist(v, w) + distance(vertices_[w], g);
        if (d < best) {
          best = d;
          via = static_cast<std::int32_t>(w);
        }
      }
      to_landmark_.push_back(best);
      landmark_via_.push_back(via);
    }
  }
}

bool PathPlanner::blocked(Vec2 p) const {
  for (const Shape& s : shapes_) {
    if (p.x <= s.lo.x || p.x >= s.hi.x || p.y <= s.lo.y || p.y >= s.hi.y) continue;
    if (deep_inside(p, s.pts)) return true;
  }
  return false;
}

bool PathPlanner::is_free(Vec2 p) const {
  const bool in_arena = p.x >= arena_.x_min_m && p.x <= arena_.x_max_m && p.y >= arena_.y_min_m &&
                        p.y <= arena_.y_max_m;
  return in_arena && !blocked(p);
}

bool PathPlanner::shape_blocks_segment(const Shape& s, Vec2 a, Vec2 b) const {
  // Split the segment wherever it meets the shape's boundary; each piece is then wholly inside
  // or outside, and its midpoint tells which. Handles grazing corners and sliding along edges.
  thread_local std::vector<double> ts;
  ts.clear();
  ts.push_back(0.0);
  ts.push_back(1.0);
  const Vec2 r = b - a;
  const double rr = norm_sq(r);
  const std::size_t n = s.pts.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) edge_hits(a, r, rr, s.pts[j], s.pts[i], ts);
  std::sort(ts.begin(), ts.end());
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    if (ts[k + 1] - ts[k] <= 1e-9) continue;
    const Vec2 m = a + (0.5 * (ts[k] + ts[k + 1])) * r;
    if (deep_inside(m, s.pts)) return true;
  }
  return false;
}

bool PathPlanner::segment_is_free(Vec2 a, Vec2 b) const {
  if (a == b) return !blocked(a);
  const Vec2 lo{std::min(a.x, b.x), std::min(a.y, b.y)};
  const Vec2 hi{std::max(a.x, b.x), std::max(a.y, b.y)};
  for (const Shape& s : shapes_) {
    if (!boxes_overlap(lo, hi, s.lo, s.hi)) continue;
    if (shape_blocks_segment(s, a, b)) return false;
  }
  return true;
}

Vec2 PathPlanner::nearest_free(Vec2 p) const {
  Vec2 q = clamp_to_arena(p, arena_);
  // Overlapping shapes can push a point from one into another; a few rounds settle it.
  for (int round = 0; round < 8; ++round) {
    const Shape* inside = nullptr;
    for (const Shape& s : shapes_) {
      if (q.x <= s.lo.x || q.x >= s.hi.x || q.y <= s.lo.y || q.y >= s.hi.y) continue;
      if (deep_inside(q, s.pts)) {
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
  Plan p{kInf, nearest_free(from), nearest_free(to), -1, -1, false};
  const double extra = distance(from, p.start) + distance(p.goal, to);
  if (segment_is_free(p.start, p.goal)) {
    p.length_m = extra + distance(p.start, p.goal);
    p.reachable = true;
    return p;
  }
  const std::size_t v_count = vertices_.size();
  if (v_count == 0) return p;

  // Goal side: the landmark table, or the same computed now from the goal's visible vertices.
  const double* to_goal = nullptr;
  const std::int32_t* via = nullptr;
  std::vector<double> h;
  std::vector<std::int32_t> h_via;
  if (p.goal == to) {
    for (std::size_t k = 0; k < landmarks_.size(); ++k) {
      if (landmarks_[k] == to) {
        to_goal = to_landmark_.data() + k * v_count;
        via = landmark_via_.data() + k * v_count;
        break;
      }
    }
  }
  if (to_goal == nullptr) {
    h.assign(v_count, kInf);
    h_via.assign(v_count, -1);
    for (std::size_t w = 0; w < v_count; ++w) {
      if (!segment_is_free(vertices_[w], p.goal)) continue;
      const double dw = distance(vertices_[w], p.goal);
      for (std::size_t v = 0; v < v_count; ++v) {
        const double d = vertex_dist(v, w) + dw;
        if (d < h[v]) {
          h[v] = d;
          h_via[v] = static_cast<std::int32_t>(w);
        }
      }
    }
    to_goal = h.data();
    via = h_via.data();
  }

  // Start side: visibility is the expensive test, so candidates are tried cheapest first
  // (|start u| + h(u) is exact once u is visible): the first visible one is the answer.
  thread_local std::vector<std::pair<double, std::int32_t>> order;
  order.clear();
  for (std::size_t u = 0; u < v_count; ++u) {
    const double c = distance(p.start, vertices_[u]) + to_goal[u];
    if (c < kInf) order.emplace_back(c, static_cast<std::int32_t>(u));
  }
  std::sort(order.begin(), order.end());
  double best = kInf;
  for (const auto& [c, u] : order) {
    if (!segment_is_free(p.start, vertices_[static_cast<std::size_t>(u)])) continue;
    best = c;
    p.first = u;
    break;
  }
  if (p.first < 0) return p;
  p.last = via[p.first];
  p.length_m = extra + best;
  p.reachable = true;
  return p;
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
  if (p.first >= 0) {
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
