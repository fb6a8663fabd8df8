// Visibility and containment tests against one inflated obstacle, a counter-clockwise polygon
// (used by PathPlanner).
//
// Two forms give bit-identical answers:
// - the plain tests walk every edge of the polygon;
// - PolygonEdgeIndex buckets the edges in a uniform grid over the polygon and tests only the
//   edges in the cells a query touches, widened by more than any rounding of the plain test can
//   reach, so each query costs about the edges near it instead of all of them. Edges almost
//   parallel to a segment (whose intersection the plain test computes least precisely) are found
//   through a second index sorted by direction.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "endure/core/vec2.hpp"

namespace endure {

/// True if p is inside the polygon deeper than 1e-9 m (points on the boundary are outside).
bool polygon_deep_inside(Vec2 p, std::span<const Vec2> pts);

/// True if the segment [a, b] (a != b) enters the polygon's interior: the segment is split where
/// it meets the boundary and a piece whose midpoint is deep inside blocks it. Grazing a corner or
/// sliding along an edge does not block.
bool polygon_blocks_segment(std::span<const Vec2> pts, Vec2 a, Vec2 b);

/// Edges examined by the shape tests (plain and indexed) on the calling thread so far: a
/// machine-independent measure of their work.
std::uint64_t shape_edge_tests_on_this_thread();

/// The polygon's edges in a grid, for the same tests in time about the edges near the query.
class PolygonEdgeIndex {
 public:
  /// Indexes `pts` (copied), a polygon of at least 3 vertices.
  explicit PolygonEdgeIndex(std::span<const Vec2> pts);

  /// polygon_deep_inside(p, pts).
  bool deep_inside(Vec2 p) const;
  /// polygon_blocks_segment(pts, a, b).
  bool blocks_segment(Vec2 a, Vec2 b) const;

 private:
  std::int64_t column(double x) const;
  std::int64_t row(double y) const;
  // Calls f(cell) for every cell within `pad` (m, in x and y) of the segment [a, b].
  template <class F>
  void for_each_cell_near(Vec2 a, Vec2 b, double pad, F&& f) const;
  // Calls f(edge) once for each edge registered in the cells within `pad` of [a, b].
  template <class F>
  void for_each_edge_near(Vec2 a, Vec2 b, double pad, F&& f) const;

  std::vector<Vec2> pts_;  // edge i runs from pts_[i - 1] (cyclic) to pts_[i]
  Vec2 lo_{};
  Vec2 hi_{};
  double cell_m_ = 1.0;
  std::int64_t nx_ = 1;
  std::int64_t ny_ = 1;
  double slack_m_ = 0.0;  // covers rounding of cell arithmetic at the polygon's scale
  double longest_edge_m_ = 0.0;
  std::vector<std::int32_t> cell_offsets_;  // CSR: edges of each cell
  std::vector<std::int32_t> cell_edges_;
  std::vector<std::pair<double, std::int32_t>> by_direction_;  // (angle mod pi, edge), sorted
};

}  // namespace endure
