// The pairs of robots close to each other in one iteration, found once by a grid sweep and shared
// by everything that needs pairs within some distance: the communication graph (pairs within the
// range), the barrier's pair rows and the collision count (pairs much closer than that). A
// consumer whose distance, widened by what its points can be off the robot centres, fits inside
// the radius takes its pairs from this list; otherwise it sweeps a grid of its own. Either way it
// sees the same pairs, so results do not depend on which path it took.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "endure/core/spatial_grid.hpp"
#include "endure/core/vec2.hpp"

namespace endure {

/// Two robots (indices into the pose array, i < j).
struct RobotPair {
  std::int32_t i = 0;
  std::int32_t j = 0;
};

/// Every pair i < j of robot centres at most radius_m apart (squared distance compared against
/// radius_m * radius_m), dead robots included, ascending by (i, j), so what a consumer keeps of
/// them in order is sorted too.
struct NearPairs {
  double radius_m = 0.0;
  std::vector<RobotPair> pairs;

  /// True if every pair of points, each at most `offset_m` from its robot's centre, that are at
  /// most `distance_m` apart is a pair of this list. The small margin covers rounding.
  bool covers(double distance_m, double offset_m) const {
    return (distance_m + 2.0 * offset_m) * (1.0 + 1e-9) + 1e-12 <= radius_m;
  }
};

/// Calls f(pair) for every pair of `near` whose points point_at(i) and point_at(j) (Vec2, m) are
/// at most radius_m apart, by the grid's squared test: the pairs a SpatialGrid sweep over those
/// points would give, when near.covers() that radius.
template <class PointAt, class F>
void for_each_pair_within(const NearPairs& near, PointAt point_at, double radius_m, F&& f) {
  const double r2 = radius_m * radius_m;
  for (const RobotPair& p : near.pairs) {
    const Vec2 d =
        point_at(static_cast<std::size_t>(p.j)) - point_at(static_cast<std::size_t>(p.i));
    if (d.x * d.x + d.y * d.y <= r2) f(p);
  }
}

/// Appends to `out` the pairs p of `near` whose points are at most radius_m apart (the test of
/// for_each_pair_within()) and for which keep(p) holds, in order. Branch-free: every pair is
/// written and the end advances for those kept, since which pairs are kept is random in index
/// order and a branch on it mispredicts at swarm sizes. keep(p) must be cheap and always safe.
template <class PointAt, class Keep>
void append_pairs_within(const NearPairs& near, PointAt point_at, double radius_m, Keep keep,
                         std::vector<RobotPair>& out) {
  const double r2 = radius_m * radius_m;
  std::size_t end = out.size();
  out.resize(end + near.pairs.size());
  for (const RobotPair& p : near.pairs) {
    const Vec2 d =
        point_at(static_cast<std::size_t>(p.j)) - point_at(static_cast<std::size_t>(p.i));
    out[end] = p;
    end += static_cast<std::size_t>((d.x * d.x + d.y * d.y <= r2) & keep(p));
  }
  out.resize(end);
}

/// Below this many robots the pairs are found by checking all of them; at or above it, with a
/// SpatialGrid. Both find the same pairs.
inline constexpr std::size_t kNearPairsGridThreshold = 48;

/// Fills `out` with the pairs of `poses` within `radius_m` (>= 0), reusing its buffers and `grid`.
void find_near_pairs(std::span<const Pose> poses, double radius_m, SpatialGrid& grid,
                     NearPairs& out);

/// find_near_pairs() for poses that move a little each call (a Verlet list): it keeps the pairs
/// within radius + skin found at some earlier call, and while no robot has moved more than half
/// the skin since then, every pair now within the radius is among them, so a call only filters
/// them. Robots move at most about 7 mm per iteration, so with the default 0.1 m skin the grid is
/// built about once in 7 iterations. The pairs found are exactly find_near_pairs()'s, in the same
/// order.
class NearPairFinder {
 public:
  explicit NearPairFinder(double skin_m = 0.1) : skin_m_(skin_m) {}
  void find(std::span<const Pose> poses, double radius_m, NearPairs& out);
  /// Grid sweeps so far (for tests and benchmarks).
  std::int64_t sweeps() const { return sweeps_; }

 private:
  bool candidates_valid(std::span<const Pose> poses, double radius_m) const;

  double skin_m_;
  SpatialGrid grid_;
  NearPairs candidates_;      // pairs within radius + skin at the last sweep
  std::vector<Vec2> anchor_;  // robot positions at the last sweep
  double radius_m_ = -1.0;    // the radius the candidates were found for
  std::int64_t sweeps_ = 0;
};

}  // namespace endure
