#include "endure/core/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/core/assert.hpp"

namespace endure {

namespace {
// The actual cell is a hair wider than requested, so that a query radius equal to the
// requested size reaches exactly one ring of cells even after rounding.
constexpr double kCellWidening = 1.0 + 1e-6;
// Cells per point allowed before the grid widens its cells (keeps memory and sweeps O(N)).
constexpr std::size_t kMaxCellsPerPoint = 2;
constexpr std::size_t kMinCells = 16;

std::size_t max_cells(std::size_t point_count) {
  return std::max(kMinCells, kMaxCellsPerPoint * point_count);
}

// Converts a cell coordinate to an integer without overflow or NaN trouble.
std::int64_t to_cell(double u, std::int64_t n) {
  if (!(u >= 0.0)) return u < 0.0 ? -1 : 0;
  if (u >= static_cast<double>(n)) return n;
  return static_cast<std::int64_t>(u);
}
}  // namespace

SpatialGrid::SpatialGrid(double cell_size_m) : requested_cell_m_(cell_size_m) {
  ENDURE_ASSERT(cell_size_m > 0.0, "grid cell size must be positive");
}

void SpatialGrid::set_cell_size(double cell_size_m) {
  ENDURE_ASSERT(cell_size_m > 0.0, "grid cell size must be positive");
  requested_cell_m_ = cell_size_m;
}

void SpatialGrid::reserve(std::size_t point_count) {
  cell_of_.reserve(point_count);
  sorted_.reserve(point_count);
  cell_points_.reserve(point_count);
  cell_start_.reserve(max_cells(point_count) + 1);
}

void SpatialGrid::build(std::span<const Vec2> points) {
  fill_cells(points.size(), [&](std::size_t i) { return points[i]; });
}

void SpatialGrid::build(std::span<const Pose> poses) {
  fill_cells(poses.size(), [&](std::size_t i) { return poses[i].position(); });
}

std::int64_t SpatialGrid::cell_x(double x) const {
  return to_cell((x - x0_) * inv_cell_, nx_);
}
std::int64_t SpatialGrid::cell_y(double y) const {
  return to_cell((y - y0_) * inv_cell_, ny_);
}

std::int64_t SpatialGrid::reach_cells(double radius_m) const {
  // The small margin covers rounding in the cell coordinates of points exactly radius_m apart.
  const double cells = std::ceil(radius_m * inv_cell_ + 1e-9);
  const double cap = static_cast<double>(std::max(nx_, ny_));
  return static_cast<std::int64_t>(std::min(cells, cap));
}

template <class PointAt>
void SpatialGrid::fill_cells(std::size_t n, PointAt point_at) {
  ENDURE_ASSERT(n < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()),
                "too many points for 32-bit grid indices");
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  if (n > 0) {
    x_min = x_max = point_at(0).x;
    y_min = y_max = point_at(0).y;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = point_at(i);
    ENDURE_ASSERT(std::isfinite(p.x) && std::isfinite(p.y), "grid point is not finite");
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
    y_min = std::min(y_min, p.y);
    y_max = std::max(y_max, p.y);
  }
  x0_ = x_min;
  y0_ = y_min;
  cell_m_ = requested_cell_m_ * kCellWidening;
  const double cap = static_cast<double>(max_cells(n));
  for (;;) {
    const double cols = std::floor((x_max - x_min) / cell_m_) + 1.0;
    const double rows = std::floor((y_max - y_min) / cell_m_) + 1.0;
    if (cols * rows <= cap) {
      nx_ = static_cast<std::int64_t>(cols);
      ny_ = static_cast<std::int64_t>(rows);
      break;
    }
    // Too sparse for this cell size: widen cells so the cell count stays O(N).
    cell_m_ *= std::max(1.01, std::sqrt(cols * rows / cap));
  }
  inv_cell_ = 1.0 / cell_m_;

  // Counting sort of point indices by cell; a stable pass keeps indices ascending per cell.
  const std::size_t cells = static_cast<std::size_t>(nx_ * ny_);
  cell_start_.assign(cells + 1, 0);
  cell_of_.resize(n);
  sorted_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = point_at(i);
    const std::int64_t cx = std::min(cell_x(p.x), nx_ - 1);
    const std::int64_t cy = std::min(cell_y(p.y), ny_ - 1);
    const auto c = static_cast<std::int32_t>(std::max<std::int64_t>(0, cy * nx_ + cx));
    cell_of_[i] = c;
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  // Use sorted_ positions as a write cursor per cell: fill from each cell's start.
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<std::size_t>(cell_of_[i]);
    sorted_[static_cast<std::size_t>(cell_start_[c])] = static_cast<std::int32_t>(i);
    ++cell_start_[c];
  }
  // The cursors now hold each cell's end; shift back to starts.
  for (std::size_t c = cells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;
  cell_points_.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    cell_points_[k] = point_at(static_cast<std::size_t>(sorted_[k]));
}

std::size_t SpatialGrid::nearest(Vec2 p) const {
  ENDURE_ASSERT(size() > 0, "nearest() needs at least one point");
  std::size_t best = size();
  double best_sq = 0.0;
  const auto consider = [&](std::size_t i, double d_sq) {
    if (best == size() || d_sq < best_sq || (d_sq == best_sq && i < best)) {
      best = i;
      best_sq = d_sq;
    }
  };
  if (size() <= kScanAllPoints) {
    for (std::size_t k = 0; k < size(); ++k) {
      const Vec2 d = cell_points_[k] - p;
      consider(static_cast<std::size_t>(sorted_[k]), d.x * d.x + d.y * d.y);
    }
    return best;
  }
  // Every point within the radius is visited, so once one is found the nearest of them is the
  // nearest of all. The radius doubles from one cell; at the distance to the grid's farthest
  // corner it covers every point.
  const double far_x =
      std::max(std::abs(p.x - x0_), std::abs(p.x - (x0_ + cell_m_ * static_cast<double>(nx_))));
  const double far_y =
      std::max(std::abs(p.y - y0_), std::abs(p.y - (y0_ + cell_m_ * static_cast<double>(ny_))));
  const double cover_m = std::sqrt(far_x * far_x + far_y * far_y) + cell_m_;
  for (double radius_m = cell_m_; best == size(); radius_m *= 2.0)
    for_each_neighbor(p, std::min(radius_m, cover_m), consider);
  return best;
}

}  // namespace endure
