// SpatialGrid: a uniform bucket grid over a set of points, for O(N) fixed-radius neighbour
// queries (communication graph, barrier neighbour pruning). Rebuilt from scratch every
// iteration by a counting sort into cells; once its buffers have grown to the largest point
// set seen, a rebuild allocates nothing.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "endure/core/vec2.hpp"

namespace endure {

/// A uniform grid of square cells (side `cell_size_m`) over the bounding box of the points.
/// Queries visit the cells within reach of a radius, so any radius works; a radius close to
/// the cell size is fastest. Callbacks see points in a deterministic order (cell by cell,
/// ascending index within a cell), independent of any hashing or threading.
class SpatialGrid {
 public:
  /// A grid with square cells of `cell_size_m` (> 0). The grid widens its cells by itself when
  /// the points are so spread out that more than about 2 cells per point would be needed.
  explicit SpatialGrid(double cell_size_m = 1.0);

  /// Sets the requested cell side (m) for the next build().
  void set_cell_size(double cell_size_m);
  /// The requested cell side (m).
  double cell_size_m() const { return requested_cell_m_; }

  /// Reserves buffers for up to `point_count` points so that later builds do not allocate.
  void reserve(std::size_t point_count);

  /// Rebuilds the grid over `points` (copied in cell order). No allocation once reserve()d or
  /// grown.
  void build(std::span<const Vec2> points);
  /// Rebuilds the grid over the positions of `poses`.
  void build(std::span<const Pose> poses);

  /// Number of points in the last build.
  std::size_t size() const { return sorted_.size(); }

  /// Calls f(i, j) or f(i, j, dist_sq_m2) once for every unordered pair i < j whose distance is
  /// <= radius_m (squared distance compared against radius_m * radius_m).
  template <class F>
  void for_each_pair_within(double radius_m, F&& f) const;

  /// Calls f(i) or f(i, dist_sq_m2) for every point i of the last build within radius_m of p.
  template <class F>
  void for_each_neighbor(Vec2 p, double radius_m, F&& f) const;

  /// The point nearest to p, ties to the lowest index: exactly what a linear scan keeping the
  /// first strict minimum of the squared distance to p returns, in about O(1) at uniform density.
  /// size() must be > 0.
  std::size_t nearest(Vec2 p) const;

  /// Up to this many points, queries test every point instead of walking cells.
  static constexpr std::size_t kScanAllPoints = 8;

 private:
  template <class PointAt>
  void fill_cells(std::size_t n, PointAt point_at);
  std::int64_t cell_x(double x) const;
  std::int64_t cell_y(double y) const;
  std::int64_t reach_cells(double radius_m) const;
  template <class F>
  static void emit_pair(F& f, std::size_t a, std::size_t b, double d2);

  double requested_cell_m_;
  double cell_m_ = 1.0;    // actual cell side used by the last build
  double inv_cell_ = 1.0;  // 1 / cell_m_
  double x0_ = 0.0;        // lower-left corner of cell (0, 0)
  double y0_ = 0.0;
  std::int64_t nx_ = 0;                // cells along x
  std::int64_t ny_ = 0;                // cells along y
  std::vector<std::int32_t> cell_of_;  // cell index of each point
  std::vector<std::int32_t>
      cell_start_;  // CSR over cells: points of c are sorted_[start[c]..start[c+1])
  std::vector<std::int32_t> sorted_;  // point indices ordered by cell, ascending within a cell
  std::vector<Vec2> cell_points_;     // point sorted_[k], contiguous for the sweeps
};

template <class F>
void SpatialGrid::emit_pair(F& f, std::size_t a, std::size_t b, double d2) {
  const std::size_t i = std::min(a, b);
  const std::size_t j = std::max(a, b);
  if constexpr (std::is_invocable_v<F&, std::size_t, std::size_t, double>) {
    f(i, j, d2);
  } else {
    f(i, j);
  }
}

template <class F>
void SpatialGrid::for_each_pair_within(double radius_m, F&& f) const {
  if (size() < 2 || !(radius_m >= 0.0)) return;
  const double r2 = radius_m * radius_m;
  const std::int64_t reach = reach_cells(radius_m);
  for (std::int64_t cy = 0; cy < ny_; ++cy) {
    for (std::int64_t cx = 0; cx < nx_; ++cx) {
      const std::int64_t c = cy * nx_ + cx;
      const std::int32_t begin = cell_start_[c];
      const std::int32_t end = cell_start_[c + 1];
      if (begin == end) continue;
      // Half stencil: same cell (pairs a < b), then only cells "after" this one, so each
      // unordered pair of cells is visited once.
      for (std::int32_t a = begin; a < end; ++a) {
        const Vec2 pa = cell_points_[a];
        for (std::int32_t b = a + 1; b < end; ++b) {
          const Vec2 d = cell_points_[b] - pa;
          const double d2 = d.x * d.x + d.y * d.y;
          if (d2 <= r2) emit_pair(f, sorted_[a], sorted_[b], d2);
        }
      }
      for (std::int64_t dy = 0; dy <= reach; ++dy) {
        const std::int64_t oy = cy + dy;
        if (oy >= ny_) break;
        const std::int64_t dx_lo = dy == 0 ? 1 : -reach;
        for (std::int64_t dx = dx_lo; dx <= reach; ++dx) {
          const std::int64_t ox = cx + dx;
          if (ox < 0 || ox >= nx_) continue;
          const std::int64_t o = oy * nx_ + ox;
          const std::int32_t obegin = cell_start_[o];
          const std::int32_t oend = cell_start_[o + 1];
          for (std::int32_t a = begin; a < end; ++a) {
            const Vec2 pa = cell_points_[a];
            for (std::int32_t b = obegin; b < oend; ++b) {
              const Vec2 d = cell_points_[b] - pa;
              const double d2 = d.x * d.x + d.y * d.y;
              if (d2 <= r2) emit_pair(f, sorted_[a], sorted_[b], d2);
            }
          }
        }
      }
    }
  }
}

template <class F>
void SpatialGrid::for_each_neighbor(Vec2 p, double radius_m, F&& f) const {
  if (size() == 0 || !(radius_m >= 0.0)) return;
  const double r2 = radius_m * radius_m;
  const auto visit = [&](std::int32_t k) {
    const std::size_t i = static_cast<std::size_t>(sorted_[k]);
    const Vec2 d = cell_points_[k] - p;
    const double d2 = d.x * d.x + d.y * d.y;
    if (d2 > r2) return;
    if constexpr (std::is_invocable_v<F&, std::size_t, double>) {
      f(i, d2);
    } else {
      f(i);
    }
  };
  // A few points: every one is tested, in cell order, which calls f as the cell walk below
  // does (a point outside the walk's box is farther than radius_m), for less than the walk.
  if (size() <= kScanAllPoints) {
    for (std::int32_t k = 0; k < static_cast<std::int32_t>(size()); ++k) visit(k);
    return;
  }
  // The box is a hair wider than the radius so rounding cannot drop a point exactly radius_m
  // away; it is clamped to the grid because no point lies outside it.
  const double box_m = radius_m * (1.0 + 1e-9) + 1e-12;
  const std::int64_t x_lo = std::max<std::int64_t>(0, cell_x(p.x - box_m));
  const std::int64_t x_hi = std::min<std::int64_t>(nx_ - 1, cell_x(p.x + box_m));
  const std::int64_t y_lo = std::max<std::int64_t>(0, cell_y(p.y - box_m));
  const std::int64_t y_hi = std::min<std::int64_t>(ny_ - 1, cell_y(p.y + box_m));
  for (std::int64_t cy = y_lo; cy <= y_hi; ++cy) {
    for (std::int64_t cx = x_lo; cx <= x_hi; ++cx) {
      const std::int64_t c = cy * nx_ + cx;
      for (std::int32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) visit(k);
    }
  }
}

}  // namespace endure
