// The sparse method (path_planner.hpp): the grid of shapes, the tangent-pair graph, the
// goal trees; and the grid-based freedom and visibility tests both methods' queries use.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <queue>
#include <utility>

#include "endure/core/geometry.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/motion/path_planner_internal.hpp"

namespace endure {

using planner_detail::boxes_overlap;
using planner_detail::kInf;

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

}  // namespace endure
