#include "endure/core/near_pairs.hpp"

#include <algorithm>

#include "endure/core/assert.hpp"
#include "endure/core/index_sort.hpp"

namespace endure {

void find_near_pairs(std::span<const Pose> poses, double radius_m, SpatialGrid& grid,
                     NearPairs& out) {
  ENDURE_ASSERT(radius_m >= 0.0, "near-pair radius must be non-negative");
  out.radius_m = radius_m;
  out.pairs.clear();
  const auto push = [&](std::size_t i, std::size_t j) {
    out.pairs.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
  };
  if (poses.size() < kNearPairsGridThreshold) {
    const double r2 = radius_m * radius_m;
    for (std::size_t i = 0; i < poses.size(); ++i)
      for (std::size_t j = i + 1; j < poses.size(); ++j) {
        // The grid's expression, so both paths agree bit for bit at the boundary.
        const Vec2 d = poses[j].position() - poses[i].position();
        if (d.x * d.x + d.y * d.y <= r2) push(i, j);
      }
    return;
  }
  // A zero radius still pairs robots on the same spot; the grid needs a positive cell.
  grid.set_cell_size(std::max(radius_m, 1e-6));
  grid.build(poses);
  grid.for_each_pair_within(radius_m, push);
  // Cell-major to (i, j) order, which the consumers' rows and QPs use.
  thread_local std::vector<std::int32_t> counts;
  thread_local std::vector<RobotPair> buffer;
  sort_pairs_by_robots(out.pairs, poses.size(), counts, buffer);
}

bool NearPairFinder::candidates_valid(std::span<const Pose> poses, double radius_m) const {
  if (radius_m != radius_m_ || anchor_.size() != poses.size()) return false;
  // Two robots now within the radius were within radius + their two displacements at the sweep;
  // both displacements below half the skin (with room for rounding) keep them in the list.
  const double limit_m = 0.5 * skin_m_ * (1.0 - 1e-6);
  const double limit_sq = limit_m * limit_m;
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (norm_sq(poses[i].position() - anchor_[i]) > limit_sq) return false;
  return true;
}

void NearPairFinder::find(std::span<const Pose> poses, double radius_m, NearPairs& out) {
  if (!candidates_valid(poses, radius_m)) {
    find_near_pairs(poses, radius_m + skin_m_, grid_, candidates_);
    anchor_.resize(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) anchor_[i] = poses[i].position();
    radius_m_ = radius_m;
    ++sweeps_;
  }
  out.radius_m = radius_m;
  out.pairs.clear();
  // The grid's squared test, so the pairs kept are exactly find_near_pairs()'s.
  append_pairs_within(
      candidates_, [&](std::size_t i) { return poses[i].position(); }, radius_m,
      [](const RobotPair&) { return true; }, out.pairs);
}

}  // namespace endure
