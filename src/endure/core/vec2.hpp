// Plain 2-D vectors and unicycle poses. Units are metres and radians unless a name says otherwise.
#pragma once

#include <cmath>

namespace endure {

/// A point or displacement in the arena plane (metres), or an SI velocity (m/s).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.y}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) = default;
  Vec2& operator+=(Vec2 b) {
    x += b.x;
    y += b.y;
    return *this;
  }
};

inline constexpr double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline constexpr double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline constexpr double norm_sq(Vec2 a) {
  return dot(a, a);
}
inline double norm(Vec2 a) {
  return std::sqrt(norm_sq(a));
}
inline double distance(Vec2 a, Vec2 b) {
  return norm(a - b);
}

/// A unicycle pose: position (m) and heading (rad, wrapped to [-pi, pi]).
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  constexpr Vec2 position() const { return {x, y}; }
  friend constexpr bool operator==(const Pose&, const Pose&) = default;
};

/// A unicycle command: linear velocity v (m/s) and angular velocity omega (rad/s).
struct Twist {
  double v = 0.0;
  double omega = 0.0;
  friend constexpr bool operator==(const Twist&, const Twist&) = default;
};

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to [-pi, pi] exactly as the Robotarium does: atan2(sin a, cos a).
inline double wrap_angle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

}  // namespace endure
