// The reference method (path_planner.hpp): every pair of vertices tested against every shape,
// all-pairs distances by Floyd-Warshall.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "endure/core/geometry.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/motion/path_planner_internal.hpp"

namespace endure {

using planner_detail::boxes_overlap;
using planner_detail::kInf;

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

}  // namespace endure
