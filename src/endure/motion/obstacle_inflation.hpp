// Obstacles inflated by the clearance (PathPlanner's design note): a disc becomes the regular
// polygon circumscribing the inflated disc, a polygon is offset outward, mitred at reflex corners
// and rounded by circumscribed arcs at convex ones, so the result contains the clearance region.
#pragma once

#include <span>
#include <vector>

#include "endure/core/vec2.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// An inflated obstacle: a counter-clockwise polygon and which of its vertices are convex
/// corners (usable as visibility-graph vertices).
struct InflatedObstacle {
  std::vector<Vec2> pts;
  std::vector<bool> corner;
};

/// Offsets a simple polygon (either orientation) outward by clearance_m. Fewer than 3 distinct
/// vertices give an empty result.
InflatedObstacle inflate_polygon(std::span<const Vec2> polygon, double clearance_m);

/// The regular `sides`-gon circumscribing the disc inflated by clearance_m.
InflatedObstacle inflate_disc(const DiscObstacleDef& disc, double clearance_m, int sides);

}  // namespace endure
