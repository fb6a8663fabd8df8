// Small planar geometry used by validation, path planning and obstacle barrier rows.
#pragma once

#include <span>

#include "endure/core/vec2.hpp"

namespace endure {

/// Closest point to p on segment [a, b].
Vec2 closest_point_on_segment(Vec2 p, Vec2 a, Vec2 b);

/// True if p is strictly inside the simple polygon (either orientation); boundary counts as out.
bool point_in_polygon(Vec2 p, std::span<const Vec2> polygon);

/// Closest point to p on the boundary of the polygon (closed: last vertex joins the first).
Vec2 closest_point_on_polygon(Vec2 p, std::span<const Vec2> polygon);

/// Distance from p to the polygon's region: 0 inside, else the distance to its boundary.
double distance_to_polygon(Vec2 p, std::span<const Vec2> polygon);

/// True if segments [a, b] and [c, d] intersect (touching counts).
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Distance between segments [a, b] and [c, d] (0 if they intersect).
double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Signed area (positive when counter-clockwise).
double polygon_signed_area(std::span<const Vec2> polygon);

}  // namespace endure
