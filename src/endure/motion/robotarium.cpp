#include "endure/motion/robotarium.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "endure/core/assert.hpp"

namespace endure {

namespace {

// np.sign of a value already known to be nonzero.
double sign_of(double a) {
  return a > 0.0 ? 1.0 : -1.0;
}

// Per-wheel clip of `_threshold`: a wheel above the limit is set to +-limit.
double clip_wheel(double w, double limit) {
  return std::abs(w) > limit ? limit * sign_of(w) : w;
}

// Below this many robots the plain pair loop is cheaper than building a grid.
constexpr std::size_t kGridMinRobots = 32;
// First-step reach of the grid search for the closest pair (m).
constexpr double kFirstReachM = 1.0;

// Every pair i<j whose collision-circle centres are within `diameter`, and the running minimum
// distance. Only pairs closer than max(diameter, min_distance) can change either, so only those
// are visited: from `near` when its radius covers that reach (centres are `offset_m` from the
// robots'), else from a grid. On the first step (minimum still infinite) the grid tries a reach of
// kFirstReachM: if any pair is that close, the closest pair is among those visited. Small teams,
// and teams with no pair that close, take the plain loop. Every path computes d the same way, so
// the results are identical.
std::int64_t count_close_pairs(std::span<const Vec2> centres, double diameter, double offset_m,
                               double& min_distance, SpatialGrid& grid, const NearPairs* near) {
  std::int64_t pairs = 0;
  const auto visit = [&](std::size_t i, std::size_t j) {
    const double dx = centres[i].x - centres[j].x;
    const double dy = centres[i].y - centres[j].y;
    const double d = std::sqrt(dx * dx + dy * dy);
    if (d < min_distance) min_distance = d;
    if (d <= diameter) ++pairs;
  };
  const std::size_t n = centres.size();
  const auto plain_loop = [&] {
    for (std::size_t i = 0; i + 1 < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) visit(i, j);
  };
  const double reach_m =
      std::max(diameter, std::isfinite(min_distance) ? min_distance : kFirstReachM);
  // A hair wider than the reach, so rounding cannot drop a pair that counts.
  const double wide_reach_m = reach_m * (1.0 + 1e-9) + 1e-12;
  if (near != nullptr && std::isfinite(min_distance) && near->covers(reach_m, offset_m)) {
    for_each_pair_within(
        *near, [&](std::size_t i) { return centres[i]; }, wide_reach_m,
        [&](const RobotPair& p) {
          visit(static_cast<std::size_t>(p.i), static_cast<std::size_t>(p.j));
        });
    return pairs;
  }
  if (n < kGridMinRobots) {
    plain_loop();
    return pairs;
  }
  grid.build(centres);
  grid.for_each_pair_within(wide_reach_m, visit);
  if (!std::isfinite(min_distance)) plain_loop();  // no pair within the first reach
  return pairs;
}

bool outside_arena(const Pose& p, const RobotariumProfile& profile) {
  // Strict inequalities on the robot centre, as `_validate` does.
  return p.x < profile.boundary_x_min_m || p.x > profile.boundary_x_max_m ||
         p.y < profile.boundary_y_min_m || p.y > profile.boundary_y_max_m;
}

}  // namespace

WheelSpeeds unicycle_to_wheels(Twist u, const RobotariumProfile& profile) {
  const double r = profile.wheel_radius_m;
  const double l = profile.base_length_m;
  // Reference: 1/(2*r)*(2*v - l*w), the factor evaluated first.
  const double k = 1.0 / (2.0 * r);
  return {k * (2.0 * u.v - l * u.omega), k * (2.0 * u.v + l * u.omega)};
}

Twist wheels_to_unicycle(WheelSpeeds wheels, const RobotariumProfile& profile) {
  const double r = profile.wheel_radius_m;
  const double l = profile.base_length_m;
  return {(r / 2.0) * (wheels.left_radps + wheels.right_radps),
          (r / l) * (wheels.right_radps - wheels.left_radps)};
}

Twist threshold_twist(Twist u, const RobotariumProfile& profile) {
  WheelSpeeds w = unicycle_to_wheels(u, profile);
  w.left_radps = clip_wheel(w.left_radps, profile.max_wheel_radps);
  w.right_radps = clip_wheel(w.right_radps, profile.max_wheel_radps);
  return wheels_to_unicycle(w, profile);
}

bool exceeds_wheel_limits(Twist u, const RobotariumProfile& profile) {
  const WheelSpeeds w = unicycle_to_wheels(u, profile);
  return std::abs(w.left_radps) > profile.max_wheel_radps ||
         std::abs(w.right_radps) > profile.max_wheel_radps;
}

Heading heading_of(double theta_rad) {
  return {std::cos(theta_rad), std::sin(theta_rad)};
}

void compute_headings(std::span<const Pose> poses, std::vector<Heading>& headings) {
  headings.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) headings[i] = heading_of(poses[i].theta);
}

void step_unicycles(std::span<Pose> poses, std::span<const Twist> commands,
                    const RobotariumProfile& profile, std::span<Heading> headings) {
  ENDURE_ASSERT(poses.size() == commands.size(), "one command per robot");
  ENDURE_ASSERT(headings.empty() || headings.size() == poses.size(), "one heading per robot");
  const double dt = profile.dt_s;
  const bool v1 = profile.version == RobotariumVersion::kV1;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Twist u = threshold_twist(commands[i], profile);
    Pose& p = poses[i];
    const Heading h = headings.empty() ? heading_of(p.theta) : headings[i];
    const double c = h.cos;
    const double s = h.sin;
    if (v1) {
      // v1: x + (dt*cos th)*v
      p.x = p.x + (dt * c) * u.v;
      p.y = p.y + (dt * s) * u.v;
    } else {
      // V2: t = dt*v; x += t*cos th
      const double t = dt * u.v;
      p.x = p.x + t * c;
      p.y = p.y + t * s;
    }
    p.theta = wrap_angle(p.theta + dt * u.omega);
    if (!headings.empty()) headings[i] = heading_of(p.theta);
  }
}

Twist si_to_uni_dynamics(Vec2 si_velocity, double theta, const RobotariumProfile& profile) {
  return si_to_uni_dynamics(si_velocity, heading_of(theta), profile);
}

Twist clf_unicycle_position_controller(const Pose& pose, Vec2 goal,
                                       const RobotariumProfile& profile) {
  const double ex = goal.x - pose.x;
  const double ey = goal.y - pose.y;
  const double phi = std::atan2(ey, ex);
  const double rho = std::sqrt(ex * ex + ey * ey);
  return {profile.clf_linear_gain * rho * std::cos(phi - pose.theta),
          profile.clf_angular_gain * rho * std::sin(phi - pose.theta)};
}

Twist uni_position_controller(const Pose& pose, Vec2 goal, const RobotariumProfile& profile) {
  const double d = profile.uni_position_projection_m;
  const Vec2 xi = uni_to_si_state(pose, d);
  const Vec2 dxi = si_position_controller(xi, goal, profile);
  return si_to_uni_mapping(dxi, pose.theta, d, 0.0, profile.version);
}

Vec2 uni_to_si_state(const Pose& pose, double d) {
  return {pose.x + d * std::cos(pose.theta), pose.y + d * std::sin(pose.theta)};
}

Vec2 uni_to_si_velocity(Twist u, double theta, double d) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {c * u.v - (d * s) * u.omega, s * u.v + (d * c) * u.omega};
}

Twist si_to_uni_mapping(Vec2 si_velocity, double theta, double d, double omega_limit,
                        RobotariumVersion version) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double v = c * si_velocity.x + s * si_velocity.y;
  double w = 0.0;
  if (version == RobotariumVersion::kV1) {
    // v1: (1/d)*(-sin*dx + cos*dy)
    w = (1.0 / d) * ((-s) * si_velocity.x + c * si_velocity.y);
  } else {
    // V2: (T @ R) @ dxi, so 1/d multiplies each rotation entry first.
    const double k = 1.0 / d;
    w = (k * (-s)) * si_velocity.x + (k * c) * si_velocity.y;
  }
  if (omega_limit > 0.0) {
    if (w > omega_limit) w = omega_limit;
    if (w < -omega_limit) w = -omega_limit;
  }
  return {v, w};
}

bool at_position(Vec2 p, Vec2 goal, double tolerance_m) {
  const double dx = p.x - goal.x;
  const double dy = p.y - goal.y;
  return std::sqrt(dx * dx + dy * dy) <= tolerance_m;
}

void count_violations(std::span<const Pose> poses, std::span<const Twist> commands,
                      const RobotariumProfile& profile, ViolationCounts& counts,
                      ViolationScratch& scratch, const PoseContext& context) {
  const std::span<const std::uint8_t> ignore = context.fixed;
  const std::span<const Heading> headings = context.headings;
  ENDURE_ASSERT(poses.size() == commands.size(), "one command per robot");
  ENDURE_ASSERT(ignore.empty() || ignore.size() == poses.size(), "one ignore flag per robot");
  ENDURE_ASSERT(headings.empty() || headings.size() == poses.size(), "one heading per robot");

  // One pass over the poses for the boundary count and the collision circles' centres.
  std::int64_t outside = 0;
  std::vector<Vec2>& centres = scratch.centres;
  centres.clear();
  const double off = profile.collision_offset_m;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Pose& p = poses[i];
    outside += outside_arena(p, profile) ? 1 : 0;
    const Heading h = headings.empty() ? heading_of(p.theta) : headings[i];
    centres.push_back({p.x + off * h.cos, p.y + off * h.sin});
  }
  counts.boundary_robot_steps += outside;
  if (outside > 0) ++counts.boundary_steps;
  const std::int64_t pairs = count_close_pairs(centres, profile.collision_diameter_m, off,
                                               counts.min_distance_m, scratch.grid, context.near);
  counts.collision_pairs += pairs;
  if (pairs > 0) ++counts.collision_steps;

  for (std::size_t i = 0; i < commands.size(); ++i) {
    if (!ignore.empty() && ignore[i] != 0) continue;
    if (exceeds_wheel_limits(commands[i], profile)) {
      ++counts.actuator_steps;
      break;
    }
  }
}

void count_violations(std::span<const Pose> poses, std::span<const Twist> commands,
                      const RobotariumProfile& profile, ViolationCounts& counts,
                      const PoseContext& context) {
  ViolationScratch scratch;
  count_violations(poses, commands, profile, counts, scratch, context);
}

}  // namespace endure
