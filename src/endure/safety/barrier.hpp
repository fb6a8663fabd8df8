// The Robotarium unicycle barrier certificate with boundary (robotarium-model.md §5, §11), in both
// API profiles, solved exactly with the Goldfarb-Idnani QP, plus static obstacle rows (extension).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "endure/core/vec2.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/safety/qp_solver.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// Barrier counters, accumulated over filter() calls.
struct BarrierStats {
  std::int64_t solves = 0;       ///< QP solves
  std::int64_t failures = 0;     ///< infeasible or iteration-limit solves
  std::int64_t active_rows = 0;  ///< active constraints at the optimum, summed
  std::int64_t iterations = 0;   ///< solver iterations, summed
};

/// Two robots (indices into the pose array, i < j) that get a pair row.
struct RobotPair {
  std::int32_t i = 0;
  std::int32_t j = 0;
};

/// Minimally modifies unicycle commands so that SI look-ahead points stay Ds apart and inside the
/// arena (Robotarium uni_barrier_cert_with_boundary, §5.2/§5.3), and clear of static obstacles.
/// QP over the SI velocities u of the free robots: minimise |u - u_hat|^2 s.t. A u <= b, rows in
/// the reference's order: pairs i<j, 4 boundary rows per robot, v2's 8 octagon rows per robot,
/// then obstacle rows. Obstacle rows are an endure extension (not in the Robotarium): for robot
/// SI point p and obstacle region closest point q, d = p - q, h = |d|^2 - clearance^2 (a disc uses
/// its centre and radius + clearance), row -2 d'u_i <= gamma h^3; only built when
/// gamma h^3 <= 2 |d| kObstacleSpeedBoundMps, i.e. when the row could bind.
class UnicycleBarrier {
 public:
  /// SI speed (m/s) assumed as an upper bound when deciding whether an obstacle row can bind.
  static constexpr double kObstacleSpeedBoundMps = 1.0;

  explicit UnicycleBarrier(const RobotariumProfile& profile, const ObstaclesDef& obstacles = {});

  /// Filters unicycle commands in place, as Robotarium's uni_barrier_cert_with_boundary(dxu, x).
  /// `fixed` (optional, same size, 1 = robot cannot move, e.g. dead): its velocity is pinned to 0,
  /// so its pair rows constrain only the other robot. Returns false if the QP failed (v1: the last
  /// iterate is used; v2: every robot is commanded zero). With fewer than 2 robots the commands
  /// are returned unchanged (fixed robots are still zeroed).
  bool filter(std::span<const Pose> poses, std::span<Twist> twists, BarrierStats& stats,
              std::span<const std::uint8_t> fixed = {});

  /// The QP of the last filter() that solved one (H = I, g = -u_hat); empty otherwise.
  /// Variables are the SI velocities (x, y) of the free robots, in robot order.
  DenseQp last_qp() const;
  /// The SI velocities the last QP returned (2 per free robot).
  std::span<const double> last_solution() const { return {x_.data(), static_cast<size_t>(vars_)}; }
  /// The solver, for its active set and multipliers after the last solve.
  const QpSolver& solver() const { return solver_; }
  const RobotariumProfile& profile() const { return profile_; }

 private:
  void prepare(std::span<const Pose> poses, std::span<const Twist> twists,
               std::span<const std::uint8_t> fixed);
  void reserve_rows(int n_robots);
  double* append_row(double bound);
  // The one place pair rows are made: a neighbour grid can feed it candidate pairs later.
  void add_pair_rows(std::span<const RobotPair> pairs);
  void add_boundary_rows();
  void add_octagon_rows();
  void add_obstacle_rows();
  void add_obstacle_row(int var, Vec2 d, double h);
  void map_back(std::span<Twist> twists) const;

  RobotariumProfile profile_;
  ObstaclesDef obstacles_;
  QpSolver solver_;
  int n_robots_ = 0;
  int vars_ = 0;  // 2 per free robot
  int rows_ = 0;
  std::vector<RobotPair> all_pairs_;
  std::vector<int> var_;  // first QP variable of each robot, -1 if fixed
  std::vector<double> cos_, sin_;
  std::vector<Vec2> point_;              // SI look-ahead points (m)
  std::vector<std::uint8_t> prescaled_;  // v1: nominal SI velocity was scaled down to the limit
  std::vector<double> g_;                // -u_hat
  std::vector<double> a_;                // rows, row-major, vars_ wide
  std::vector<double> b_;
  std::vector<double> x_;  // QP solution
};

}  // namespace endure
