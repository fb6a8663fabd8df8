#include "endure/safety/barrier.hpp"

#include <algorithm>
#include <cmath>

#include "endure/core/assert.hpp"
#include "endure/core/geometry.hpp"

namespace endure {

namespace {

constexpr double kInvSqrt2 = 0.70710678118654752440;
// Octagon row normals at 0, 45, ..., 315 degrees (V2, §5.2), diagonals as (+-1/sqrt2, +-1/sqrt2).
constexpr Vec2 kOctagonNormals[8] = {
    {1.0, 0.0},  {kInvSqrt2, kInvSqrt2},   {0.0, 1.0},  {-kInvSqrt2, kInvSqrt2},
    {-1.0, 0.0}, {-kInvSqrt2, -kInvSqrt2}, {0.0, -1.0}, {kInvSqrt2, -kInvSqrt2}};

double cube(double h) {
  return h * h * h;
}

}  // namespace

UnicycleBarrier::UnicycleBarrier(const RobotariumProfile& profile, const ObstaclesDef& obstacles)
    : profile_(profile), obstacles_(obstacles) {}

DenseQp UnicycleBarrier::last_qp() const {
  const auto n = static_cast<size_t>(vars_);
  const auto m = static_cast<size_t>(rows_);
  return DenseQp{vars_, rows_, {}, {g_.data(), n}, {a_.data(), m * n}, {b_.data(), m}};
}

bool UnicycleBarrier::filter(std::span<const Pose> poses, std::span<Twist> twists,
                             BarrierStats& stats, std::span<const std::uint8_t> fixed) {
  ENDURE_ASSERT(twists.size() == poses.size(), "one twist per pose");
  ENDURE_ASSERT(fixed.empty() || fixed.size() == poses.size(), "one fixed flag per pose");
  vars_ = 0;
  rows_ = 0;
  if (poses.size() < 2) {
    // The reference skips the barrier for a lone robot; a fixed robot still does not move.
    for (size_t i = 0; i < fixed.size(); ++i)
      if (fixed[i]) twists[i] = Twist{};
    return true;
  }
  prepare(poses, twists, fixed);
  if (vars_ == 0) {
    map_back(twists);
    return true;
  }
  reserve_rows(n_robots_);
  add_pair_rows(all_pairs_);
  add_boundary_rows();
  add_octagon_rows();
  add_obstacle_rows();

  const QpResult res = solver_.solve_scaled_identity(1.0, last_qp(), x_);
  ++stats.solves;
  stats.iterations += res.iterations;
  if (!res.optimal()) {
    ++stats.failures;
    if (profile_.zero_on_qp_failure) {
      std::fill(twists.begin(), twists.end(), Twist{});
      return false;
    }
  } else {
    stats.active_rows += static_cast<std::int64_t>(solver_.active_set().size());
  }
  map_back(twists);
  return res.optimal();
}

void UnicycleBarrier::prepare(std::span<const Pose> poses, std::span<const Twist> twists,
                              std::span<const std::uint8_t> fixed) {
  const auto n = poses.size();
  if (n_robots_ != static_cast<int>(n)) {
    n_robots_ = static_cast<int>(n);
    var_.resize(n);
    cos_.resize(n);
    sin_.resize(n);
    point_.resize(n);
    prescaled_.resize(n);
    g_.resize(2 * n);
    x_.resize(2 * n);
    all_pairs_.clear();
    for (std::int32_t i = 0; i < n_robots_; ++i)
      for (std::int32_t j = i + 1; j < n_robots_; ++j) all_pairs_.push_back({i, j});
  }
  const double d = profile_.barrier_projection_m;
  const bool prescale = !(profile_.octagon_bound_mps > 0.0);
  const double limit = profile_.magnitude_limit_mps;
  for (size_t i = 0; i < n; ++i) {
    const double c = std::cos(poses[i].theta);
    const double s = std::sin(poses[i].theta);
    cos_[i] = c;
    sin_[i] = s;
    point_[i] = Vec2{poses[i].x + d * c, poses[i].y + d * s};
    prescaled_[i] = 0;
    if (!fixed.empty() && fixed[i]) {
      var_[i] = -1;
      continue;
    }
    var_[i] = vars_;
    // u = R(theta) diag(1, d) (v, omega): the look-ahead point's velocity (§5.2).
    double ux = twists[i].v * c - d * twists[i].omega * s;
    double uy = twists[i].v * s + d * twists[i].omega * c;
    if (prescale) {
      // v1 scales SI velocities above the limit down before the QP (§5.3).
      const double speed = std::sqrt(ux * ux + uy * uy);
      if (speed > limit) {
        ux *= limit / speed;
        uy *= limit / speed;
        prescaled_[i] = 1;
      }
    }
    g_[vars_] = -ux;
    g_[vars_ + 1] = -uy;
    vars_ += 2;
  }
}

void UnicycleBarrier::reserve_rows(int n_robots) {
  const auto n = static_cast<size_t>(n_robots);
  const size_t obstacle_count = obstacles_.discs.size() + obstacles_.polygons.size();
  const size_t per_robot = 4 + (profile_.octagon_bound_mps > 0.0 ? 8 : 0) + obstacle_count;
  const size_t max_rows = n * (n - 1) / 2 + per_robot * n;
  const size_t need = max_rows * static_cast<size_t>(vars_);
  if (a_.size() < need) a_.resize(need);
  if (b_.size() < max_rows) b_.resize(max_rows);
  solver_.reserve(vars_, static_cast<int>(max_rows));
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
    double* row = append_row(gamma * cube(norm_sq(d) - ds_sq));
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

void UnicycleBarrier::add_boundary_rows() {
  const double k = profile_.boundary_gain;
  const double m = profile_.boundary_margin_m;
  for (int i = 0; i < n_robots_; ++i) {
    const int v = var_[i];
    if (v < 0) continue;
    const Vec2 p = point_[i];
    append_row(k * cube(profile_.boundary_y_max_m - m - p.y))[v + 1] = 1.0;
    append_row(k * cube(p.y - profile_.boundary_y_min_m - m))[v + 1] = -1.0;
    append_row(k * cube(profile_.boundary_x_max_m - m - p.x))[v] = 1.0;
    append_row(k * cube(p.x - profile_.boundary_x_min_m - m))[v] = -1.0;
  }
}

void UnicycleBarrier::add_octagon_rows() {
  const double bound = profile_.octagon_bound_mps;
  if (!(bound > 0.0)) return;
  for (int i = 0; i < n_robots_; ++i) {
    const int v = var_[i];
    if (v < 0) continue;
    for (const Vec2 normal : kOctagonNormals) {
      double* row = append_row(bound);
      row[v] = normal.x;
      row[v + 1] = normal.y;
    }
  }
}

void UnicycleBarrier::add_obstacle_rows() {
  const double clearance = obstacles_.clearance_m;
  for (int i = 0; i < n_robots_; ++i) {
    const int v = var_[i];
    if (v < 0) continue;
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
    const int v = var_[i];
    if (v < 0) {
      twists[i] = Twist{};
      continue;
    }
    const double ux = x_[v];
    const double uy = x_[v + 1];
    Twist out = twists[i];
    // An untouched robot keeps its command bit for bit (the round trip would round it).
    if (prescaled_[i] || ux != -g_[v] || uy != -g_[v + 1]) {
      out.v = cos_[i] * ux + sin_[i] * uy;
      out.omega = inv_d * (-sin_[i] * ux + cos_[i] * uy);
    }
    if (omega_limit > 0.0) out.omega = std::clamp(out.omega, -omega_limit, omega_limit);
    twists[i] = out;
  }
}

}  // namespace endure
