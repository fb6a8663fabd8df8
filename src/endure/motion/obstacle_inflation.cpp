#include "endure/motion/obstacle_inflation.hpp"

#include <algorithm>
#include <cmath>

#include "endure/core/geometry.hpp"

namespace endure {

namespace {

// Largest arc (rad) one circumscribing segment replaces when rounding a convex corner.
constexpr double kMaxArcStepRad = kPi / 4.0;

Vec2 outward_normal(Vec2 edge) {
  // Counter-clockwise polygons have their interior on the left, so outward is the right side.
  const double len = norm(edge);
  return {edge.y / len, -edge.x / len};
}

Vec2 unit_at(double angle_rad) {
  return {std::cos(angle_rad), std::sin(angle_rad)};
}

std::vector<Vec2> counter_clockwise(std::span<const Vec2> in) {
  std::vector<Vec2> pts;
  for (const Vec2 p : in)
    if (pts.empty() || !(pts.back() == p)) pts.push_back(p);
  while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  if (polygon_signed_area(pts) < 0.0) std::reverse(pts.begin(), pts.end());
  return pts;
}

// Offsets a simple polygon outward by c: edges move out by c, convex corners are rounded by
// circumscribed arcs (so the result contains the disc of radius c around every corner) and
// reflex corners are mitred (the two moved edges meet exactly there).
}  // namespace

InflatedObstacle inflate_polygon(std::span<const Vec2> polygon, double c) {
  const std::vector<Vec2> pts = counter_clockwise(polygon);
  InflatedObstacle out;
  const std::size_t n = pts.size();
  if (n < 3) return out;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 v = pts[i];
    const Vec2 e1 = v - pts[(i + n - 1) % n];
    const Vec2 e2 = pts[(i + 1) % n] - v;
    const Vec2 n1 = outward_normal(e1);
    const Vec2 n2 = outward_normal(e2);
    const double turn = cross(e1, e2);
    const bool convex = turn > 0.0 || (turn == 0.0 && dot(e1, e2) < 0.0);
    if (c <= 0.0) {
      out.pts.push_back(v);
      out.corner.push_back(convex);
    } else if (convex) {
      const double phi = std::atan2(cross(n1, n2), dot(n1, n2));
      const double turn_rad = phi > 0.0 ? phi : kPi;  // a spike turns by pi
      const double pieces = std::max(1.0, std::ceil(turn_rad / kMaxArcStepRad));
      const double step = turn_rad / pieces;
      const double radius = c / std::cos(step / 2.0);
      const double a1 = std::atan2(n1.y, n1.x);
      for (int j = 0; j < static_cast<int>(pieces); ++j) {
        out.pts.push_back(v + radius * unit_at(a1 + (j + 0.5) * step));
        out.corner.push_back(true);
      }
    } else if (turn < 0.0) {
      const double denom = 1.0 + dot(n1, n2);
      out.pts.push_back(denom > 1e-9 ? v + (c / denom) * (n1 + n2) : v + c * n1);
      out.corner.push_back(false);
    } else {
      out.pts.push_back(v + c * n1);  // straight-through vertex
      out.corner.push_back(false);
    }
  }
  return out;
}

InflatedObstacle inflate_disc(const DiscObstacleDef& d, double c, int sides) {
  InflatedObstacle out;
  const double radius = (d.radius_m + c) / std::cos(kPi / sides);
  for (int j = 0; j < sides; ++j) {
    out.pts.push_back(d.center_m + radius * unit_at(2.0 * kPi * j / sides));
    out.corner.push_back(true);
  }
  return out;
}

}  // namespace endure
