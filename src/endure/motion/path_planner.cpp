#include "endure/motion/path_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <queue>
#include <utility>

#include "endure/core/geometry.hpp"
#include "endure/motion/shape_tests.hpp"

namespace endure {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// How far past the boundary (m) a blocked point is pushed when it is moved to free space.
constexpr double kEscapePushM = 1e-6;
// Shapes with more edges than this get an edge index (sparse method); smaller ones are walked.
constexpr std::size_t kIndexedShapeEdges = 32;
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

}  // namespace

// Other goals' trees kept by the sparse method (robots' own positions, escape points).
constexpr std::size_t kCachedGoalTrees = 16;

struct PathPlanner::GoalCache {
  std::mutex mutex;
  std::vector<std::shared_ptr<const GoalTree>> trees;  // oldest first
};

PathPlanner::PathPlanner(const ArenaDef& arena, const ObstaclesDef& obstacles,
                         std::span<const Vec2> landmarks, Method method)
    : arena_(arena),
      clearance_m_(std::max(0.0, obstacles.clearance_m)),
      method_(method),
      cache_(std::make_shared<GoalCache>()) {
  std::vector<Inflated> inflated;
  for (const DiscObstacleDef& d : obstacles.discs)
    inflated.push_back(inflate_disc(d, clearance_m_));
  for (const PolygonObstacleDef& p : obstacles.polygons)
    inflated.push_back(inflate_polygon(p.vertices_m, clearance_m_));
  for (Inflated& inf : inflated) {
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
  for (const Inflated& inf : inflated) {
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

void PathPlanner::build_reference_tables(std::span<const Vec2> landmarks) {
  // Visibility edges, then all-pairs shortest paths (Floyd-Warshall).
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
  const auto inside = [&](const Shape& s) {
    return !(p.x <= s.lo.x || p.x >= s.hi.x || p.y <= s.lo.y || p.y >= s.hi.y) &&
           shape_deep_inside(s, p);
  };
  if (method_ == Method::kSparse)
    return any_shape_along(p, p, [&](std::int32_t k) { return inside(shapes_[k]); });
  for (const Shape& s : shapes_)
    if (inside(s)) return true;
  return false;
}

void PathPlanner::build_grid() {
  if (shapes_.empty()) return;
  Vec2 lo = shapes_[0].lo, hi = shapes_[0].hi;
  for (const Shape& s : shapes_) {
    lo = {std::min(lo.x, s.lo.x), std::min(lo.y, s.lo.y)};
    hi = {std::max(hi.x, s.hi.x), std::max(hi.y, s.hi.y)};
  }
  // About four cells per shape over the shapes' bounding box.
  const double w = std::max(hi.x - lo.x, 1e-9), h = std::max(hi.y - lo.y, 1e-9);
  cell_m_ = std::sqrt(w * h / (4.0 * static_cast<double>(shapes_.size())));
  cell_m_ = std::max({cell_m_, w / 4096.0, h / 4096.0});
  grid_lo_ = lo;
  grid_nx_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(w / cell_m_)));
  grid_ny_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(h / cell_m_)));
  // Each shape goes into every cell its bounding box touches, widened a little so that
  // rounding at a cell border never loses it.
  const double pad = 1e-9 * cell_m_;
  std::vector<std::pair<std::int64_t, std::int32_t>> entries;
  for (std::size_t k = 0; k < shapes_.size(); ++k) {
    const Shape& s = shapes_[k];
    const auto cx = [&](double x) {
      return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x - lo.x) / cell_m_)),
                                      0, grid_nx_ - 1);
    };
    const auto cy = [&](double y) {
      return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((y - lo.y) / cell_m_)),
                                      0, grid_ny_ - 1);
    };
    for (std::int64_t y = cy(s.lo.y - pad); y <= cy(s.hi.y + pad); ++y)
      for (std::int64_t x = cx(s.lo.x - pad); x <= cx(s.hi.x + pad); ++x)
        entries.emplace_back(y * grid_nx_ + x, static_cast<std::int32_t>(k));
  }
  std::sort(entries.begin(), entries.end());
  cell_offsets_.assign(static_cast<std::size_t>(grid_nx_ * grid_ny_) + 1, 0);
  for (const auto& e : entries) ++cell_offsets_[static_cast<std::size_t>(e.first) + 1];
  for (std::size_t i = 1; i < cell_offsets_.size(); ++i) cell_offsets_[i] += cell_offsets_[i - 1];
  cell_shapes_.clear();
  for (const auto& e : entries) cell_shapes_.push_back(e.second);
}

template <class F>
bool PathPlanner::any_shape_along(Vec2 a, Vec2 b, F&& f) const {
  if (cell_offsets_.empty()) return false;
  // Column by column: the cells of each column between the segment's lowest and highest y in
  // it, widened by a little for rounding. Each shape is offered once (stamps per thread).
  thread_local std::vector<std::uint64_t> stamp;
  thread_local std::uint64_t current = 0;
  if (stamp.size() < shapes_.size()) stamp.resize(shapes_.size(), 0);
  ++current;
  const double pad = 1e-9 * cell_m_;
  const double x_min = std::min(a.x, b.x), x_max = std::max(a.x, b.x);
  const auto column = [&](double x) {
    return static_cast<std::int64_t>(std::floor((x - grid_lo_.x) / cell_m_));
  };
  const std::int64_t c0 = std::max<std::int64_t>(0, column(x_min - pad));
  const std::int64_t c1 = std::min<std::int64_t>(grid_nx_ - 1, column(x_max + pad));
  for (std::int64_t cx = c0; cx <= c1; ++cx) {
    const double xa = std::max(x_min, grid_lo_.x + static_cast<double>(cx) * cell_m_);
    const double xb = std::min(x_max, grid_lo_.x + static_cast<double>(cx + 1) * cell_m_);
    double ya = std::min(a.y, b.y), yb = std::max(a.y, b.y);
    if (a.x != b.x) {
      const double t0 = std::clamp((xa - a.x) / (b.x - a.x), 0.0, 1.0);
      const double t1 = std::clamp((xb - a.x) / (b.x - a.x), 0.0, 1.0);
      const double y0 = a.y + t0 * (b.y - a.y), y1 = a.y + t1 * (b.y - a.y);
      ya = std::min(y0, y1);
      yb = std::max(y0, y1);
    }
    const std::int64_t r0 = std::max<std::int64_t>(
        0, static_cast<std::int64_t>(std::floor((ya - pad - grid_lo_.y) / cell_m_)));
    const std::int64_t r1 = std::min<std::int64_t>(
        grid_ny_ - 1, static_cast<std::int64_t>(std::floor((yb + pad - grid_lo_.y) / cell_m_)));
    for (std::int64_t cy = r0; cy <= r1; ++cy) {
      const auto cell = static_cast<std::size_t>(cy * grid_nx_ + cx);
      for (std::int32_t i = cell_offsets_[cell]; i < cell_offsets_[cell + 1]; ++i) {
        const std::int32_t k = cell_shapes_[static_cast<std::size_t>(i)];
        if (stamp[static_cast<std::size_t>(k)] == current) continue;
        stamp[static_cast<std::size_t>(k)] = current;
        if (f(k)) return true;
      }
    }
  }
  return false;
}

bool PathPlanner::tangent_at(std::size_t v, Vec2 q) const {
  const Vec2 p = vertices_[v];
  const Vec2 d = q - p;
  const Vec2 e1 = vertex_prev_[v] - p, e2 = vertex_next_[v] - p;
  // Within rounding of the line counts as on it: keeping a pair too many is only slower.
  const double a = cross(d, e1), b = cross(d, e2);
  const double tol = 1e-12 * norm(d);
  const double ta = tol * norm(e1), tb = tol * norm(e2);
  return !((a > ta && b < -tb) || (a < -ta && b > tb));
}

void PathPlanner::build_sparse_graph(std::span<const Vec2> landmarks) {
  const std::size_t v_count = vertices_.size();
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  for (std::size_t u = 0; u < v_count; ++u)
    for (std::size_t v = u + 1; v < v_count; ++v)
      if (tangent_at(u, vertices_[v]) && tangent_at(v, vertices_[u]) &&
          segment_is_free(vertices_[u], vertices_[v]))
        edges.emplace_back(static_cast<std::int32_t>(u), static_cast<std::int32_t>(v));
  adj_offsets_.assign(v_count + 1, 0);
  for (const auto& [u, v] : edges) {
    ++adj_offsets_[static_cast<std::size_t>(u) + 1];
    ++adj_offsets_[static_cast<std::size_t>(v) + 1];
  }
  for (std::size_t i = 0; i < v_count; ++i) adj_offsets_[i + 1] += adj_offsets_[i];
  adj_.resize(2 * edges.size());
  adj_len_m_.resize(2 * edges.size());
  std::vector<std::int32_t> cursor(adj_offsets_.begin(), adj_offsets_.end() - 1);
  for (const auto& [u, v] : edges) {
    const double d =
        distance(vertices_[static_cast<std::size_t>(u)], vertices_[static_cast<std::size_t>(v)]);
    const auto cu = static_cast<std::size_t>(cursor[static_cast<std::size_t>(u)]++);
    const auto cv = static_cast<std::size_t>(cursor[static_cast<std::size_t>(v)]++);
    adj_[cu] = v;
    adj_len_m_[cu] = d;
    adj_[cv] = u;
    adj_len_m_[cv] = d;
  }
  for (const Vec2 g : landmarks) {
    if (!has_obstacles() || !is_free(g)) continue;
    landmarks_.push_back(g);
    landmark_trees_.push_back(search_from(g));
  }
}

PathPlanner::GoalTree PathPlanner::search_from(Vec2 goal) const {
  const std::size_t v_count = vertices_.size();
  GoalTree t{goal, std::vector<double>(v_count, kInf), std::vector<std::int32_t>(v_count, -1)};
  using Entry = std::pair<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  for (std::size_t w = 0; w < v_count; ++w) {
    if (!tangent_at(w, goal) || !segment_is_free(vertices_[w], goal)) continue;
    t.dist_m[w] = distance(vertices_[w], goal);
    open.emplace(t.dist_m[w], static_cast<std::int32_t>(w));
  }
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    const auto ui = static_cast<std::size_t>(u);
    if (d > t.dist_m[ui]) continue;
    for (std::int32_t e = adj_offsets_[ui]; e < adj_offsets_[ui + 1]; ++e) {
      const auto v = static_cast<std::size_t>(adj_[static_cast<std::size_t>(e)]);
      const double through = d + adj_len_m_[static_cast<std::size_t>(e)];
      if (through < t.dist_m[v]) {
        t.dist_m[v] = through;
        t.toward[v] = u;
        open.emplace(through, static_cast<std::int32_t>(v));
      }
    }
  }
  return t;
}

std::shared_ptr<const PathPlanner::GoalTree> PathPlanner::goal_tree(Vec2 goal) const {
  {
    const std::lock_guard<std::mutex> lock(cache_->mutex);
    for (const auto& t : cache_->trees)
      if (t->goal == goal) return t;
  }
  auto tree = std::make_shared<const GoalTree>(search_from(goal));
  const std::lock_guard<std::mutex> lock(cache_->mutex);
  if (cache_->trees.size() >= kCachedGoalTrees) cache_->trees.erase(cache_->trees.begin());
  cache_->trees.push_back(tree);
  return tree;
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

bool PathPlanner::segment_is_free(Vec2 a, Vec2 b) const {
  if (method_ == Method::kReference) return segment_is_free_plain(a, b);
  if (a == b) return !blocked(a);
  const Vec2 lo{std::min(a.x, b.x), std::min(a.y, b.y)};
  const Vec2 hi{std::max(a.x, b.x), std::max(a.y, b.y)};
  return !any_shape_along(a, b, [&](std::int32_t k) {
    const Shape& s = shapes_[static_cast<std::size_t>(k)];
    return boxes_overlap(lo, hi, s.lo, s.hi) && shape_blocks_segment(s, a, b);
  });
}

bool PathPlanner::segment_is_free_plain(Vec2 a, Vec2 b) const {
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

PathPlanner::Plan PathPlanner::plan_sparse(Plan p, Vec2 to, double extra_m) const {
  const GoalTree* tree = nullptr;
  if (p.goal == to)
    for (std::size_t k = 0; k < landmarks_.size(); ++k)
      if (landmarks_[k] == to) tree = &landmark_trees_[k];
  if (tree == nullptr) {
    p.owner = goal_tree(p.goal);
    tree = p.owner.get();
  }
  // Cheapest first, as in the reference: the first visible candidate is the answer.
  thread_local std::vector<std::pair<double, std::int32_t>> order;
  order.clear();
  for (std::size_t u = 0; u < vertices_.size(); ++u) {
    if (tree->dist_m[u] == kInf || !tangent_at(u, p.start)) continue;
    order.emplace_back(distance(p.start, vertices_[u]) + tree->dist_m[u],
                       static_cast<std::int32_t>(u));
  }
  std::sort(order.begin(), order.end());
  for (const auto& [c, u] : order) {
    if (!segment_is_free(p.start, vertices_[static_cast<std::size_t>(u)])) continue;
    p.first = u;
    p.length_m = extra_m + c;
    p.reachable = true;
    p.toward = tree->toward.data();
    break;
  }
  return p;
}

PathPlanner::Plan PathPlanner::plan_reference(Plan p, Vec2 to, double extra) const {
  const std::size_t v_count = vertices_.size();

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
