// The Robotarium unicycle barrier certificate with boundary (robotarium-model.md §5, §11), in both
// API profiles, solved exactly with the Goldfarb-Idnani QP, plus static obstacle rows (extension).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "endure/core/near_pairs.hpp"
#include "endure/core/spatial_grid.hpp"
#include "endure/core/vec2.hpp"
#include "endure/motion/robotarium.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/safety/qp_solver.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// Barrier counters, accumulated over filter() calls.
struct BarrierStats {
  std::int64_t solves = 0;       ///< filter() calls that solved a QP (however it was split)
  std::int64_t subproblems = 0;  ///< QPs actually solved: 1 dense, one per cluster or per robot
  std::int64_t failures = 0;     ///< filter() calls where some QP was infeasible or hit its limit
  std::int64_t active_rows = 0;  ///< active constraints at the optimum, summed
  std::int64_t pair_rows = 0;    ///< pair rows built into the QPs, summed
  std::int64_t iterations = 0;   ///< solver iterations, summed
  std::int64_t rebuilds = 0;     ///< fast path: a pair-row cutoff proved too short and was widened
  std::int64_t rows_rechecked =
      0;  ///< fast path: the speed bound broke, but every dropped row held
  std::int64_t capped_clusters = 0;  ///< fast path: clusters above max_cluster_robots
};

/// Robots of the largest cluster the exact fast path solves as one QP. A cluster that crowding
/// makes larger is solved robot by robot instead, as the decentralised barrier does, each robot
/// against its kCappedClusterNeighbours nearest (docs/architecture.md, "Barrier at scale").
inline constexpr int kMaxClusterRobots = 64;
/// Pair rows each robot of an oversized cluster keeps: those of its nearest neighbours.
inline constexpr int kCappedClusterNeighbours = 16;

/// How the barrier is solved (docs/architecture.md, "Barrier at scale").
struct BarrierOptions {
  /// Exact fast path: pair rows only within a cutoff distance that provably cannot bind, then
  /// one small QP per cluster of interacting robots. Same optimum as the single dense QP.
  bool fast_paths = false;
  /// Decentralised barrier: each robot solves its own 2-variable QP against its neighbours and
  /// takes half of each pair row (the whole row against a robot that cannot move). A different
  /// filter, not the reference's: see docs/architecture.md for what it keeps and loses.
  bool decentralized = false;
  /// Fast path: clusters of more robots than this are solved robot by robot against their
  /// nearest neighbours (0: never; every cluster is one exact QP, whatever it costs).
  int max_cluster_robots = kMaxClusterRobots;
};

/// The pair-row cutoff (m) for a speed bound: with every SI speed at most `speed_bound_mps`, a pair
/// row -2 d'(u_i - u_j) <= gain (|d|^2 - Ds^2)^3 cannot bind when |d| exceeds the returned
/// distance, because its left side is at most 4 |d| speed_bound_mps and gain (r^2 - Ds^2)^3 / r
/// grows with r.
double pair_row_cutoff_m(double gain, double safety_radius_m, double speed_bound_mps);

/// Minimally modifies unicycle commands so that SI look-ahead points stay Ds apart and inside the
/// arena (Robotarium uni_barrier_cert_with_boundary, §5.2/§5.3), and clear of static obstacles.
/// QP over the SI velocities u of the free robots: minimise |u - u_hat|^2 s.t. A u <= b, rows in
/// the reference's order: pairs i<j, 4 boundary rows per robot, v2's 8 octagon rows per robot,
/// then obstacle rows. Obstacle rows are an endure extension (not in the Robotarium): for robot
/// SI point p and obstacle region closest point q, d = p - q, h = |d|^2 - clearance^2 (a disc uses
/// its centre and radius + clearance), row -2 d'u_i <= gamma h^3; only built when
/// gamma h^3 <= 2 |d| kObstacleSpeedBoundMps, i.e. when the row could bind.
///
/// With BarrierOptions::fast_paths the same QP is solved by relaxation: pair rows are built only
/// for pairs closer than pair_row_cutoff_m() of a guessed speed bound, the robots linked by those
/// rows form clusters whose QPs are independent, and after solving, the largest speed found is
/// checked against the guess. If it exceeds it, the cutoff is widened and the step solved again.
/// Every dropped row is therefore slack at the answer, which makes the answer the full QP's.
class UnicycleBarrier {
 public:
  /// SI speed (m/s) assumed as an upper bound when deciding whether an obstacle row can bind.
  static constexpr double kObstacleSpeedBoundMps = 1.0;
  /// Fast path: below this many robots the single dense QP is cheaper than building clusters.
  static constexpr int kFastPathMinRobots = 8;

  explicit UnicycleBarrier(const RobotariumProfile& profile, const ObstaclesDef& obstacles = {},
                           BarrierOptions options = {});

  /// Filters unicycle commands in place, as Robotarium's uni_barrier_cert_with_boundary(dxu, x).
  /// A fixed robot of `context` (e.g. dead) has its velocity pinned to 0, so its pair rows
  /// constrain only the other robot. Returns false if a QP failed (v1: the last
  /// iterate is used; v2: every robot is commanded zero, or with the decentralised barrier the
  /// robot whose QP failed). With fewer than 2 robots the commands are returned unchanged (fixed
  /// robots are still zeroed). The context's near pairs, when given, are where the fast paths take
  /// their candidate pairs from instead of sweeping a grid, whenever their radius covers the
  /// cutoff.
  bool filter(std::span<const Pose> poses, std::span<Twist> twists, BarrierStats& stats,
              const PoseContext& context = {});

  /// The last QP solved (the whole one, or the last cluster's / robot's): H = I, g = -u_hat.
  /// Variables are the SI velocities (x, y) of its robots, in robot order. Empty if none.
  DenseQp last_qp() const;
  /// The SI velocities the last QP returned (2 per robot in it).
  std::span<const double> last_solution() const { return {x_.data(), static_cast<size_t>(vars_)}; }
  /// The solver, for its active set and multipliers after the last solve.
  const QpSolver& solver() const { return solver_; }
  const RobotariumProfile& profile() const { return profile_; }
  const BarrierOptions& options() const { return options_; }

 private:
  void prepare(std::span<const Pose> poses, std::span<const Twist> twists,
               std::span<const std::uint8_t> fixed, std::span<const Heading> headings);
  bool solve_dense(BarrierStats& stats);
  bool solve_clustered(BarrierStats& stats);
  bool solve_decentralized(BarrierStats& stats);
  // One oversized cluster, robot by robot: each robot's QP holds its own rows and its half of
  // the pair rows with its kCappedClusterNeighbours nearest members (ties: lower index).
  bool solve_capped_cluster(std::span<const std::int32_t> members, std::span<const RobotPair> pairs,
                            BarrierStats& stats);
  // Candidate pairs within `cutoff_m` into pairs_, ascending by (i, j) (the reference's row
  // order): from near_ when it covers the cutoff, else from the grid, with the same result.
  void collect_pairs(double cutoff_m);
  // The grid over the look-ahead points, built on first use in a filter() call.
  const SpatialGrid& points_grid();
  double largest_speed() const;
  // After a solve whose fastest robot broke `speed_bound_mps`: true if every row dropped beyond
  // `cutoff_m` still holds at the answer, which then is the full QP's optimum (the full QP's
  // feasible set lies inside the reduced one's), so no rebuild is needed. Only rows of robots
  // faster than the bound can be violated, so only those are checked: their pairs come from near_
  // when it covers the reach, else from the grid.
  bool dropped_rows_hold(double cutoff_m, double speed_bound_mps, double speed_mps);
  // True if robot i's nominal velocity satisfies its own (boundary, octagon) rows exactly.
  bool nominal_is_feasible(std::int32_t i) const;
  // Builds and solves the QP over `robots` (all free) with the pair rows `pairs`; writes u_.
  bool solve_qp(std::span<const std::int32_t> robots, std::span<const RobotPair> pairs,
                BarrierStats& stats);
  double* append_row(double bound);
  void add_pair_rows(std::span<const RobotPair> pairs);
  void add_boundary_rows(std::span<const std::int32_t> robots);
  void add_octagon_rows(std::span<const std::int32_t> robots);
  void add_obstacle_rows(std::span<const std::int32_t> robots);
  void add_obstacle_row(int var, Vec2 d, double h);
  void map_back(std::span<Twist> twists) const;

  RobotariumProfile profile_;
  ObstaclesDef obstacles_;
  BarrierOptions options_;
  QpSolver solver_;
  SpatialGrid grid_;
  bool grid_built_ = false;          // grid_ holds this filter() call's points
  bool capped_failure_ = false;      // a robot's QP of an oversized cluster failed this call
  const NearPairs* near_ = nullptr;  // the candidate pairs of this filter() call, if any
  int n_robots_ = 0;
  int vars_ = 0;  // variables of the QP being built: 2 per robot in it
  int rows_ = 0;
  std::vector<RobotPair> all_pairs_;        // dense: every pair i < j
  std::vector<RobotPair> pairs_;            // fast paths: candidate pairs within the cutoff
  std::vector<std::int32_t> free_;          // robots that can move, ascending
  std::vector<std::int32_t> members_;       // robots of one QP, ascending
  std::vector<RobotPair> member_pairs_;     // decentralised: each robot's pairs, by pair_offsets_
  std::vector<std::int32_t> cluster_;       // union-find parent, then cluster root of each robot
  std::vector<std::int32_t> order_;         // free robots sorted by (cluster, index)
  std::vector<std::int32_t> pair_offsets_;  // decentralised: CSR of each robot's pairs
  std::vector<std::int32_t> cursor_;
  std::vector<std::int32_t> counts_;  // counting-sort scratch
  std::vector<std::int32_t> local_;   // capped cluster: index of each robot among the members
  std::vector<RobotPair> nearest_;    // capped cluster: one robot's kept pairs
  std::vector<std::int32_t> index_buffer_;
  std::vector<RobotPair> pair_buffer_;
  std::vector<int> var_;  // first QP variable of each robot in the QP being built, -1 otherwise
  std::vector<std::uint8_t> fixed_;
  std::vector<std::uint8_t> fast_;       // dropped_rows_hold(): robot faster than the speed bound
  std::vector<Heading> own_headings_;    // computed here when filter() is given no headings
  std::span<const Heading> heading_;     // the headings of this filter() call
  std::vector<Vec2> point_;              // SI look-ahead points (m)
  std::vector<std::uint8_t> prescaled_;  // v1: nominal SI velocity was scaled down to the limit
  std::vector<double> u_hat_;            // nominal SI velocity of each robot (2 per robot)
  std::vector<double> u_;                // filtered SI velocity of each robot (2 per robot)
  std::vector<double> g_;                // -u_hat of the QP being built
  std::vector<double> a_;                // rows, row-major, vars_ wide
  std::vector<double> b_;
  std::vector<double> x_;  // QP solution
};

}  // namespace endure
