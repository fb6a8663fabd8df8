#include "endure/core/near_pairs.hpp"

#include <algorithm>

#include "endure/core/assert.hpp"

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
}

}  // namespace endure
