// Shared by the barrier's solvers (barrier.cpp) and its QP rows (barrier_rows.cpp); not part of
// the library's interface.
#pragma once

#include <array>

#include "endure/core/vec2.hpp"
#include "endure/motion/robotarium_profile.hpp"

namespace endure::barrier_detail {

inline constexpr double kInvSqrt2 = 0.70710678118654752440;
// Octagon row normals at 0, 45, ..., 315 degrees (V2, §5.2), diagonals as (+-1/sqrt2, +-1/sqrt2).
inline constexpr Vec2 kOctagonNormals[8] = {
    {1.0, 0.0},  {kInvSqrt2, kInvSqrt2},   {0.0, 1.0},  {-kInvSqrt2, kInvSqrt2},
    {-1.0, 0.0}, {-kInvSqrt2, -kInvSqrt2}, {0.0, -1.0}, {kInvSqrt2, -kInvSqrt2}};

inline double cube(double h) {
  return h * h * h;
}

// A row a . u <= b on one robot's SI velocity u.
struct OwnRow {
  Vec2 a;
  double b;
};

// The four boundary rows of the look-ahead point p (y max, y min, x max, x min), shared by the
// QP and by the check that a robot's nominal velocity needs no QP.
inline std::array<OwnRow, 4> boundary_rows(const RobotariumProfile& profile, Vec2 p) {
  const double k = profile.boundary_gain;
  const double m = profile.boundary_margin_m;
  return {{{{0.0, 1.0}, k * cube(profile.boundary_y_max_m - m - p.y)},
           {{0.0, -1.0}, k * cube(p.y - profile.boundary_y_min_m - m)},
           {{1.0, 0.0}, k * cube(profile.boundary_x_max_m - m - p.x)},
           {{-1.0, 0.0}, k * cube(p.x - profile.boundary_x_min_m - m)}}};
}

}  // namespace endure::barrier_detail
