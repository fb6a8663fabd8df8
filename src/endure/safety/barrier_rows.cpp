// The unicycle barrier's QP: its pair, boundary, octagon and obstacle rows, the solve, and the map
// from look-ahead velocities back to unicycle commands (robotarium-model.md §5).
#include <algorithm>
#include <cmath>

#include "endure/core/assert.hpp"
#include "endure/core/geometry.hpp"
#include "endure/safety/barrier.hpp"
#include "endure/safety/barrier_internal.hpp"

namespace endure {

using namespace barrier_detail;

bool UnicycleBarrier::solve_qp(std::span<const std::int32_t> robots,
                               std::span<const RobotPair> pairs, BarrierStats& stats) {
  vars_ = 2 * static_cast<int>(robots.size());
  rows_ = 0;
  const size_t obstacle_count = obstacles_.discs.size() + obstacles_.polygons.size();
  const size_t per_robot = 4 + (profile_.octagon_bound_mps > 0.0 ? 8 : 0) + obstacle_count;
  const size_t max_rows = pairs.size() + per_robot * robots.size();
  const auto vars = static_cast<size_t>(vars_);
  if (a_.size() < max_rows * vars) a_.resize(max_rows * vars);
  if (b_.size() < max_rows) b_.resize(max_rows);
  if (g_.size() < vars) {
    g_.resize(vars);
    x_.resize(vars);
  }
  solver_.reserve(vars_, static_cast<int>(max_rows));
  for (size_t k = 0; k < robots.size(); ++k) {
    const std::int32_t i = robots[k];
    var_[i] = 2 * static_cast<int>(k);
    g_[2 * k] = -u_hat_[2 * i];
    g_[2 * k + 1] = -u_hat_[2 * i + 1];
  }
  add_pair_rows(pairs);
  stats.pair_rows += rows_;
  add_boundary_rows(robots);
  add_octagon_rows(robots);
  add_obstacle_rows(robots);

  const QpResult res = solver_.solve_scaled_identity(1.0, last_qp(), x_);
  ++stats.subproblems;
  stats.iterations += res.iterations;
  if (res.optimal()) stats.active_rows += static_cast<std::int64_t>(solver_.active_set().size());
  for (size_t k = 0; k < robots.size(); ++k) {
    const std::int32_t i = robots[k];
    u_[2 * i] = x_[2 * k];
    u_[2 * i + 1] = x_[2 * k + 1];
    var_[i] = -1;
  }
  return res.optimal();
}

double* UnicycleBarrier::append_row(double bound) {
  double* row = &a_[static_cast<size_t>(rows_) * static_cast<size_t>(vars_)];
  std::fill(row, row + vars_, 0.0);
  b_[rows_] = bound;
  ++rows_;
  return row;
}

void UnicycleBarrier::add_pair_rows(std::span<const RobotPair> pairs) {
  const double ds_sq = profile_.barrier_safety_radius_m * profile_.barrier_safety_radius_m;
  const double gamma = profile_.barrier_gain;
  for (const RobotPair& pair : pairs) {
    const int vi = var_[pair.i];
    const int vj = var_[pair.j];
    // Two pinned robots: nothing either can do, and a row 0 <= b could only make the QP fail.
    if (vi < 0 && vj < 0) continue;
    const Vec2 d = point_[pair.i] - point_[pair.j];
    double bound = gamma * cube(norm_sq(d) - ds_sq);
    // A free robot outside this QP (decentralised barrier) solves its own half of the row.
    if ((vi < 0 && !fixed_[pair.i]) || (vj < 0 && !fixed_[pair.j])) bound *= 0.5;
    double* row = append_row(bound);
    if (vi >= 0) {
      row[vi] = -2.0 * d.x;
      row[vi + 1] = -2.0 * d.y;
    }
    if (vj >= 0) {
      row[vj] = 2.0 * d.x;
      row[vj + 1] = 2.0 * d.y;
    }
  }
}

void UnicycleBarrier::add_boundary_rows(std::span<const std::int32_t> robots) {
  for (const std::int32_t i : robots) {
    const int v = var_[i];
    for (const OwnRow& own : boundary_rows(profile_, point_[i])) {
      double* row = append_row(own.b);
      row[v] = own.a.x;
      row[v + 1] = own.a.y;
    }
  }
}

void UnicycleBarrier::add_octagon_rows(std::span<const std::int32_t> robots) {
  const double bound = profile_.octagon_bound_mps;
  if (!(bound > 0.0)) return;
  for (const std::int32_t i : robots) {
    const int v = var_[i];
    for (const Vec2 normal : kOctagonNormals) {
      double* row = append_row(bound);
      row[v] = normal.x;
      row[v + 1] = normal.y;
    }
  }
}

void UnicycleBarrier::add_obstacle_rows(std::span<const std::int32_t> robots) {
  const double clearance = obstacles_.clearance_m;
  for (const std::int32_t i : robots) {
    const int v = var_[i];
    const Vec2 p = point_[i];
    for (const DiscObstacleDef& disc : obstacles_.discs) {
      const Vec2 d = p - disc.center_m;
      const double r = disc.radius_m + clearance;
      add_obstacle_row(v, d, norm_sq(d) - r * r);
    }
    for (const PolygonObstacleDef& poly : obstacles_.polygons) {
      const Vec2 q = closest_point_on_polygon(p, poly.vertices_m);
      if (point_in_polygon(p, poly.vertices_m)) {
        // Inside: h = -dist^2 - c^2, and its gradient points from p to the boundary.
        const Vec2 d = q - p;
        add_obstacle_row(v, d, -norm_sq(d) - clearance * clearance);
      } else {
        const Vec2 d = p - q;
        add_obstacle_row(v, d, norm_sq(d) - clearance * clearance);
      }
    }
  }
}

void UnicycleBarrier::add_obstacle_row(int var, Vec2 d, double h) {
  const double bound = profile_.barrier_gain * cube(h);
  const double dist = norm(d);
  // Far rows cannot bind at any plausible speed; d = 0 gives no direction to push.
  if (dist == 0.0 || bound > 2.0 * dist * kObstacleSpeedBoundMps) return;
  double* row = append_row(bound);
  row[var] = -2.0 * d.x;
  row[var + 1] = -2.0 * d.y;
}

void UnicycleBarrier::map_back(std::span<Twist> twists) const {
  const double inv_d = 1.0 / profile_.barrier_projection_m;
  const double omega_limit = profile_.barrier_omega_limit_radps;
  for (int i = 0; i < n_robots_; ++i) {
    if (fixed_[i]) {
      twists[i] = Twist{};
      continue;
    }
    const double ux = u_[2 * i];
    const double uy = u_[2 * i + 1];
    Twist out = twists[i];
    // An untouched robot keeps its command bit for bit (the round trip would round it).
    if (prescaled_[i] || ux != u_hat_[2 * i] || uy != u_hat_[2 * i + 1]) {
      const Heading h = heading_[i];
      out.v = h.cos * ux + h.sin * uy;
      out.omega = inv_d * (-h.sin * ux + h.cos * uy);
    }
    if (omega_limit > 0.0) out.omega = std::clamp(out.omega, -omega_limit, omega_limit);
    twists[i] = out;
  }
}

}  // namespace endure
