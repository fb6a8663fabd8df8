// The unicycle barrier certificate: preparing a step, and its dense, clustered and decentralised
// solvers with the fast paths that drop slack rows; the QP rows themselves are in barrier_rows.cpp.
#include "endure/safety/barrier.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "endure/core/assert.hpp"
#include "endure/core/geometry.hpp"
#include "endure/core/index_sort.hpp"
#include "endure/safety/barrier_internal.hpp"

namespace endure {

using namespace barrier_detail;

namespace {

// Rows dropped by the fast paths are slack only if the speed bound they were cut with holds;
// the bound is re-checked after the solve and widened by this factor when it did not hold.
constexpr double kSpeedBoundGrowth = 1.25;
// A relaxation that keeps finding faster answers is not converging; it cannot happen for a
// feasible QP (each widening keeps more rows), so this only bounds the work on failing ones.
constexpr int kMaxRelaxations = 16;

}  // namespace

double pair_row_cutoff_m(double gain, double safety_radius_m, double speed_bound_mps) {
  const double ds_sq = safety_radius_m * safety_radius_m;
  const double need = 4.0 * speed_bound_mps;
  const auto slack_ok = [&](double r) { return gain * cube(r * r - ds_sq) >= need * r; };
  if (!(speed_bound_mps > 0.0)) return safety_radius_m;
  double lo = safety_radius_m;
  double hi = safety_radius_m + 0.1;
  while (!slack_ok(hi)) {
    lo = hi;
    hi *= 2.0;
  }
  // Bisection to a micrometre; `hi` always satisfies the bound, so it is the cutoff.
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (slack_ok(mid) ? hi : lo) = mid;
  }
  return hi;
}

UnicycleBarrier::UnicycleBarrier(const RobotariumProfile& profile, const ObstaclesDef& obstacles,
                                 BarrierOptions options)
    : profile_(profile), obstacles_(obstacles), options_(options), grid_(0.5) {}

DenseQp UnicycleBarrier::last_qp() const {
  const auto n = static_cast<size_t>(vars_);
  const auto m = static_cast<size_t>(rows_);
  return DenseQp{vars_, rows_, {}, {g_.data(), n}, {a_.data(), m * n}, {b_.data(), m}};
}

bool UnicycleBarrier::filter(std::span<const Pose> poses, std::span<Twist> twists,
                             BarrierStats& stats, const PoseContext& context) {
  const std::span<const std::uint8_t> fixed = context.fixed;
  const std::span<const Heading> headings = context.headings;
  ENDURE_ASSERT(twists.size() == poses.size(), "one twist per pose");
  ENDURE_ASSERT(fixed.empty() || fixed.size() == poses.size(), "one fixed flag per pose");
  ENDURE_ASSERT(headings.empty() || headings.size() == poses.size(), "one heading per pose");
  vars_ = 0;
  rows_ = 0;
  if (poses.size() < 2) {
    // The reference skips the barrier for a lone robot; a fixed robot still does not move.
    for (size_t i = 0; i < fixed.size(); ++i)
      if (fixed[i]) twists[i] = Twist{};
    return true;
  }
  prepare(poses, twists, fixed, headings);
  near_ = context.near;
  grid_built_ = false;
  if (free_.empty()) {
    map_back(twists);
    return true;
  }
  bool ok = true;
  capped_failure_ = false;
  if (options_.decentralized) {
    ok = solve_decentralized(stats);
  } else if (options_.fast_paths && n_robots_ >= kFastPathMinRobots) {
    ok = solve_clustered(stats);
  } else {
    ok = solve_dense(stats);
  }
  ++stats.solves;
  if (!ok || capped_failure_) ++stats.failures;
  if (!ok) {
    if (profile_.zero_on_qp_failure && !options_.decentralized) {
      std::fill(twists.begin(), twists.end(), Twist{});
      return false;
    }
  }
  map_back(twists);
  return ok && !capped_failure_;
}

void UnicycleBarrier::prepare(std::span<const Pose> poses, std::span<const Twist> twists,
                              std::span<const std::uint8_t> fixed,
                              std::span<const Heading> headings) {
  const auto n = poses.size();
  if (n_robots_ != static_cast<int>(n)) {
    n_robots_ = static_cast<int>(n);
    var_.assign(n, -1);
    fixed_.resize(n);
    point_.resize(n);
    prescaled_.resize(n);
    u_hat_.resize(2 * n);
    u_.resize(2 * n);
    cluster_.resize(n);
    all_pairs_.clear();
    grid_.reserve(n);
  }
  const double d = profile_.barrier_projection_m;
  const bool prescale = !(profile_.octagon_bound_mps > 0.0);
  const double limit = profile_.magnitude_limit_mps;
  if (headings.empty()) {
    compute_headings(poses, own_headings_);
    headings = own_headings_;
  }
  heading_ = headings;  // map_back() turns the SI answers back with the same headings
  free_.clear();
  for (size_t i = 0; i < n; ++i) {
    const double c = heading_[i].cos;
    const double s = heading_[i].sin;
    point_[i] = Vec2{poses[i].x + d * c, poses[i].y + d * s};
    prescaled_[i] = 0;
    fixed_[i] = !fixed.empty() && fixed[i] ? 1 : 0;
    if (fixed_[i]) {
      u_hat_[2 * i] = u_hat_[2 * i + 1] = 0.0;
      u_[2 * i] = u_[2 * i + 1] = 0.0;
      continue;
    }
    free_.push_back(static_cast<std::int32_t>(i));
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
    u_hat_[2 * i] = u_[2 * i] = ux;
    u_hat_[2 * i + 1] = u_[2 * i + 1] = uy;
  }
}

bool UnicycleBarrier::solve_dense(BarrierStats& stats) {
  const auto n = static_cast<size_t>(n_robots_);
  if (all_pairs_.size() != n * (n - 1) / 2) {
    all_pairs_.clear();
    for (std::int32_t i = 0; i < n_robots_; ++i)
      for (std::int32_t j = i + 1; j < n_robots_; ++j) all_pairs_.push_back({i, j});
  }
  return solve_qp(free_, all_pairs_, stats);
}

const SpatialGrid& UnicycleBarrier::points_grid() {
  if (!grid_built_) grid_.build(point_);
  grid_built_ = true;
  return grid_;
}

void UnicycleBarrier::collect_pairs(double cutoff_m) {
  pairs_.clear();
  const auto keep = [&](std::size_t i, std::size_t j) {
    if (fixed_[i] && fixed_[j]) return;  // nothing either can do
    pairs_.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
  };
  // Look-ahead points are barrier_projection_m from the robot centres, so two of them within the
  // cutoff belong to robots within cutoff + 2 d.
  if (near_ != nullptr && near_->covers(cutoff_m, profile_.barrier_projection_m)) {
    append_pairs_within(
        *near_, [&](std::size_t i) { return point_[i]; }, cutoff_m,
        [&](const RobotPair& p) { return (fixed_[p.i] & fixed_[p.j]) == 0; }, pairs_);
    return;  // near pairs come ascending by (i, j), and so do these
  }
  points_grid().for_each_pair_within(cutoff_m, keep);
  // Grid order is cell-major; the reference's row order is by (i, j).
  sort_pairs_by_robots(pairs_, static_cast<std::size_t>(n_robots_), counts_, pair_buffer_);
}

double UnicycleBarrier::largest_speed() const {
  double speed_sq = 0.0;
  for (const std::int32_t i : free_) {
    const double ux = u_[2 * i];
    const double uy = u_[2 * i + 1];
    speed_sq = std::max(speed_sq, ux * ux + uy * uy);
  }
  return std::sqrt(speed_sq);
}

bool UnicycleBarrier::solve_clustered(BarrierStats& stats) {
  const double gain = profile_.barrier_gain;
  const double ds = profile_.barrier_safety_radius_m;
  double speed_bound = largest_speed();  // u_ holds u_hat before any solve
  bool ok = true;
  for (int relaxation = 0;; ++relaxation) {
    capped_failure_ = false;
    collect_pairs(pair_row_cutoff_m(gain, ds, speed_bound));
    // Clusters: robots linked by a pair row. A fixed robot links nobody (its velocity is 0).
    for (const std::int32_t i : free_) cluster_[i] = i;
    for (const RobotPair& p : pairs_)
      if (!fixed_[p.i] && !fixed_[p.j]) join_sets(cluster_, p.i, p.j);  // root: lowest robot
    for (const std::int32_t i : free_) cluster_[i] = find_root(cluster_, i);
    // Each pair belongs to the cluster of its free robot(s). A stable sort by cluster root
    // keeps robots in ascending order inside a cluster, and each cluster's pairs in the
    // reference's (i, j) row order that collect_pairs() gives.
    const auto n = static_cast<std::size_t>(n_robots_);
    order_ = free_;
    counting_sort(
        order_, n, [&](std::int32_t i) { return cluster_[i]; }, counts_, index_buffer_);
    const auto pair_root = [&](const RobotPair& p) { return cluster_[fixed_[p.i] ? p.j : p.i]; };
    counting_sort(pairs_, n, pair_root, counts_, pair_buffer_);
    ok = true;
    std::size_t next_pair = 0;
    for (std::size_t begin = 0; begin < order_.size();) {
      const std::int32_t root = cluster_[order_[begin]];
      std::size_t end = begin + 1;
      while (end < order_.size() && cluster_[order_[end]] == root) ++end;
      const std::size_t first_pair = next_pair;
      while (next_pair < pairs_.size() && pair_root(pairs_[next_pair]) == root) ++next_pair;
      const std::span<const std::int32_t> members(order_.data() + begin, end - begin);
      const std::span<const RobotPair> pairs(pairs_.data() + first_pair, next_pair - first_pair);
      // Most robots interact with nobody and break none of their own rows: their QP's answer is
      // u_hat (as the solver would return it), so it is not built.
      if (members.size() == 1 && pairs.empty() && nominal_is_feasible(members[0])) {
        u_[2 * members[0]] = u_hat_[2 * members[0]];
        u_[2 * members[0] + 1] = u_hat_[2 * members[0] + 1];
        ++stats.subproblems;
      } else if (options_.max_cluster_robots > 0 &&
                 members.size() > static_cast<std::size_t>(options_.max_cluster_robots)) {
        ++stats.capped_clusters;
        ok = solve_capped_cluster(members, pairs, stats) && ok;
      } else {
        ok = solve_qp(members, pairs, stats) && ok;
      }
      begin = end;
    }
    const double speed = largest_speed();
    if (!ok || speed <= speed_bound || relaxation + 1 == kMaxRelaxations) break;
    if (dropped_rows_hold(pair_row_cutoff_m(gain, ds, speed_bound), speed_bound, speed)) {
      ++stats.rows_rechecked;
      break;
    }
    speed_bound = kSpeedBoundGrowth * speed;
    ++stats.rebuilds;
  }
  return ok;
}

bool UnicycleBarrier::dropped_rows_hold(double cutoff_m, double speed_bound_mps, double speed_mps) {
  const double gain = profile_.barrier_gain;
  const double ds_sq = profile_.barrier_safety_radius_m * profile_.barrier_safety_radius_m;
  // Beyond this reach no row can bind even at the fastest answer (pair_row_cutoff_m()).
  const double reach_m = pair_row_cutoff_m(gain, profile_.barrier_safety_radius_m, speed_mps);
  const double cutoff_sq = cutoff_m * cutoff_m;
  const auto fast = [&](std::size_t i) {
    // A dropped row of two robots within the bound is slack by the cutoff's construction.
    return std::sqrt(u_[2 * i] * u_[2 * i] + u_[2 * i + 1] * u_[2 * i + 1]) > speed_bound_mps;
  };
  // Robot k's view of its row with j, at the answer.
  const auto row_holds = [&](std::size_t k, std::size_t j) {
    const Vec2 d = point_[k] - point_[j];
    double lhs = -2.0 * (d.x * u_[2 * k] + d.y * u_[2 * k + 1]);
    double bound = gain * cube(norm_sq(d) - ds_sq);
    if (!options_.decentralized) {
      lhs += 2.0 * (d.x * u_[2 * j] + d.y * u_[2 * j + 1]);
    } else if (!fixed_[j]) {
      bound *= 0.5;  // robot k's own half of the row (add_pair_rows())
    }
    return lhs <= bound;
  };
  // Rows within the cutoff were in the solved QPs (same squared test as collect_pairs()).
  if (near_ != nullptr && near_->covers(reach_m, profile_.barrier_projection_m)) {
    // The pairs within reach come from the step's list: no grid to build for a few fast robots.
    const double reach_sq = reach_m * reach_m;
    fast_.assign(static_cast<std::size_t>(n_robots_), 0);
    for (const std::int32_t k : free_) fast_[k] = fast(static_cast<std::size_t>(k)) ? 1 : 0;
    for (const RobotPair& p : near_->pairs) {
      const auto i = static_cast<std::size_t>(p.i);
      const auto j = static_cast<std::size_t>(p.j);
      if (!fast_[i] && !fast_[j]) continue;
      const Vec2 d = point_[j] - point_[i];
      const double d2 = d.x * d.x + d.y * d.y;
      if (d2 <= cutoff_sq || d2 > reach_sq) continue;
      if ((fast_[i] && !row_holds(i, j)) || (fast_[j] && !row_holds(j, i))) return false;
    }
    return true;
  }
  for (const std::int32_t k : free_) {
    if (!fast(static_cast<std::size_t>(k))) continue;
    bool holds = true;
    points_grid().for_each_neighbor(point_[k], reach_m, [&](std::size_t j, double d2) {
      if (static_cast<std::int32_t>(j) == k || d2 <= cutoff_sq || !holds) return;
      holds = row_holds(static_cast<std::size_t>(k), j);
    });
    if (!holds) return false;
  }
  return true;
}

bool UnicycleBarrier::nominal_is_feasible(std::int32_t i) const {
  if (!obstacles_.discs.empty() || !obstacles_.polygons.empty()) return false;
  const double ux = u_hat_[2 * i];
  const double uy = u_hat_[2 * i + 1];
  for (const OwnRow& row : boundary_rows(profile_, point_[i]))
    if (row.a.x * ux + row.a.y * uy > row.b) return false;
  const double bound = profile_.octagon_bound_mps;
  if (bound > 0.0)
    for (const Vec2 normal : kOctagonNormals)
      if (normal.x * ux + normal.y * uy > bound) return false;
  return true;
}

bool UnicycleBarrier::solve_decentralized(BarrierStats& stats) {
  const double gain = profile_.barrier_gain;
  const double ds = profile_.barrier_safety_radius_m;
  double speed_bound = largest_speed();
  bool ok = true;
  for (int relaxation = 0;; ++relaxation) {
    collect_pairs(pair_row_cutoff_m(gain, ds, speed_bound));
    // Each robot's own pairs, ascending in the other robot (pairs_ is sorted by (i, j)).
    pair_offsets_.assign(static_cast<size_t>(n_robots_) + 1, 0);
    for (const RobotPair& p : pairs_) {
      ++pair_offsets_[p.i + 1];
      ++pair_offsets_[p.j + 1];
    }
    for (int i = 0; i < n_robots_; ++i) pair_offsets_[i + 1] += pair_offsets_[i];
    member_pairs_.resize(2 * pairs_.size());
    cursor_.assign(pair_offsets_.begin(), pair_offsets_.end() - 1);
    for (const RobotPair& p : pairs_) {
      member_pairs_[cursor_[p.i]++] = p;
      member_pairs_[cursor_[p.j]++] = p;
    }
    ok = true;
    for (const std::int32_t i : free_) {
      const std::int32_t self[1] = {i};
      const std::span<const RobotPair> mine(member_pairs_.data() + pair_offsets_[i],
                                            pair_offsets_[i + 1] - pair_offsets_[i]);
      if (mine.empty() && nominal_is_feasible(i)) {  // alone and inside its own rows
        u_[2 * i] = u_hat_[2 * i];
        u_[2 * i + 1] = u_hat_[2 * i + 1];
        ++stats.subproblems;
      } else if (!solve_qp(self, mine, stats)) {
        ok = false;
        if (profile_.zero_on_qp_failure) u_[2 * i] = u_[2 * i + 1] = 0.0;  // v2: this robot stops
      }
    }
    const double speed = largest_speed();
    if (speed <= speed_bound || relaxation + 1 == kMaxRelaxations) break;
    if (dropped_rows_hold(pair_row_cutoff_m(gain, ds, speed_bound), speed_bound, speed)) {
      ++stats.rows_rechecked;
      break;
    }
    speed_bound = kSpeedBoundGrowth * speed;
    ++stats.rebuilds;
  }
  return ok;
}

bool UnicycleBarrier::solve_capped_cluster(std::span<const std::int32_t> members,
                                           std::span<const RobotPair> pairs, BarrierStats& stats) {
  // Each member's pairs (CSR over the members), ascending in the other robot: pairs come in
  // (i, j) order.
  if (local_.size() != static_cast<std::size_t>(n_robots_)) local_.assign(n_robots_, -1);
  for (std::size_t k = 0; k < members.size(); ++k)
    local_[members[k]] = static_cast<std::int32_t>(k);
  pair_offsets_.assign(members.size() + 1, 0);
  const auto member_of = [&](std::int32_t robot) { return fixed_[robot] ? -1 : local_[robot]; };
  for (const RobotPair& p : pairs)
    for (const std::int32_t r : {p.i, p.j})
      if (member_of(r) >= 0) ++pair_offsets_[member_of(r) + 1];
  for (std::size_t k = 0; k < members.size(); ++k) pair_offsets_[k + 1] += pair_offsets_[k];
  member_pairs_.resize(static_cast<std::size_t>(pair_offsets_.back()));
  cursor_.assign(pair_offsets_.begin(), pair_offsets_.end() - 1);
  for (const RobotPair& p : pairs)
    for (const std::int32_t r : {p.i, p.j})
      if (member_of(r) >= 0) member_pairs_[cursor_[member_of(r)]++] = p;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const std::int32_t i = members[k];
    nearest_.assign(member_pairs_.begin() + pair_offsets_[k],
                    member_pairs_.begin() + pair_offsets_[k + 1]);
    if (nearest_.size() > static_cast<std::size_t>(kCappedClusterNeighbours)) {
      const auto other = [i](const RobotPair& p) { return p.i == i ? p.j : p.i; };
      const auto closer = [&](const RobotPair& a, const RobotPair& b) {
        const double da = norm_sq(point_[other(a)] - point_[i]);
        const double db = norm_sq(point_[other(b)] - point_[i]);
        return da < db || (da == db && other(a) < other(b));
      };
      std::nth_element(nearest_.begin(), nearest_.begin() + kCappedClusterNeighbours - 1,
                       nearest_.end(), closer);
      nearest_.resize(kCappedClusterNeighbours);
      std::sort(nearest_.begin(), nearest_.end(),
                [&](const RobotPair& a, const RobotPair& b) { return other(a) < other(b); });
    }
    const std::int32_t self[1] = {i};
    if (nearest_.empty() && nominal_is_feasible(i)) {
      u_[2 * i] = u_hat_[2 * i];
      u_[2 * i + 1] = u_hat_[2 * i + 1];
      ++stats.subproblems;
    } else if (!solve_qp(self, nearest_, stats)) {
      // As in the decentralised barrier, a failure stops (v2) or keeps the last iterate of
      // (v1) this robot only; the team is not stopped for one robot of a crowd.
      capped_failure_ = true;
      if (profile_.zero_on_qp_failure) u_[2 * i] = u_[2 * i + 1] = 0.0;
    }
  }
  for (const std::int32_t i : members) local_[i] = -1;
  return true;
}

}  // namespace endure
