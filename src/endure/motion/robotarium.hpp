// Robotarium-faithful kinematics, controllers and safety accounting (robotarium-model.md §2-§8).
// Every function reproduces the Python reference's floating-point operation order so that a
// trace matches it bit for bit (§11); the project builds with -ffp-contract=off for this reason.
// Do not "simplify" an expression here: reordering a product changes the last bit.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "endure/core/near_pairs.hpp"
#include "endure/core/spatial_grid.hpp"
#include "endure/core/vec2.hpp"
#include "endure/motion/robotarium_profile.hpp"

namespace endure {

/// Left and right wheel speeds (rad/s) of a unicycle command, `(1/(2r))(2v -+ L w)` (§2).
struct WheelSpeeds {
  double left_radps = 0.0;
  double right_radps = 0.0;
};

/// Unicycle command to wheel speeds with the profile's r and L, reference op order (§2).
WheelSpeeds unicycle_to_wheels(Twist u, const RobotariumProfile& profile);

/// Wheel speeds back to a unicycle command, `v = (r/2)(L+R)`, `w = (r/L)(R-L)` (§2).
Twist wheels_to_unicycle(WheelSpeeds wheels, const RobotariumProfile& profile);

/// The simulator's `_threshold` (§2): wheel round trip, each wheel clipped to +-12.5 rad/s on
/// its own (so clipping changes the curvature). Always a round trip, even when nothing clips.
Twist threshold_twist(Twist u, const RobotariumProfile& profile);

/// True if either wheel of the unthresholded command exceeds the wheel limit (§4 actuator check).
bool exceeds_wheel_limits(Twist u, const RobotariumProfile& profile);

/// cos and sin of a robot's heading. One iteration needs them in the controller, the barrier,
/// the violation check and the integrator, all on the same pre-step poses; libm's sincos was
/// the largest single cost of an iteration, so the simulation computes them once.
struct Heading {
  double cos = 1.0;
  double sin = 0.0;
};
Heading heading_of(double theta_rad);

/// What a step already knows of its pre-step poses, for the stages that can use it: which robots
/// cannot move (1 = fixed, e.g. dead), each pose's heading_of(), and the pairs within some radius
/// (the communication range). Each part is optional: empty, the stage works it out itself.
struct PoseContext {
  std::span<const std::uint8_t> fixed{};
  std::span<const Heading> headings{};
  const NearPairs* near = nullptr;
};
/// heading_of() of every pose, into `headings` (resized).
void compute_headings(std::span<const Pose> poses, std::vector<Heading>& headings);

/// One simulator `step()` for every robot (§3): threshold, forward Euler with the old heading
/// (v1 `x += (dt cos th) v`, v2 `t = dt v; x += t cos th`), then `th = atan2(sin th, cos th)`.
/// `commands` are the unthresholded velocities; sizes must match. `headings`, if given, are
/// heading_of() the poses (else they are computed here) and are updated to the new poses', so a
/// simulation computes each heading once, in the same pass that moves the robot.
void step_unicycles(std::span<Pose> poses, std::span<const Twist> commands,
                    const RobotariumProfile& profile, std::span<Heading> headings = {});

/// SI position controller (§7): `diag(kx, ky)(goal - p)`, norm capped at 0.15 m/s.
/// v1 gains 1 and scales by `limit/norm`; v2 gains 0.8 and computes `limit*dx/norm`.
/// Defined here so that the per-robot loop inlines it: called across translation units, its two
/// Vec2 arguments were packed through the stack and the reload stalled on every call.
inline Vec2 si_position_controller(Vec2 position, Vec2 goal, const RobotariumProfile& profile) {
  Vec2 dx{profile.si_gain_x * (goal.x - position.x), profile.si_gain_y * (goal.y - position.y)};
  // np.linalg.norm(axis=0) is sqrt(x*x + y*y), not hypot.
  const double n = std::sqrt(dx.x * dx.x + dx.y * dx.y);
  const double limit = profile.si_velocity_limit_mps;
  if (n > limit) {
    if (profile.version == RobotariumVersion::kV1) {
      // v1: dxi *= limit/norm
      const double k = limit / n;
      dx = {dx.x * k, dx.y * k};
    } else {
      // V2: limit*dx/norm
      dx = {(limit * dx.x) / n, (limit * dx.y) / n};
    }
  }
  return dx;
}

/// `create_si_to_uni_dynamics` with the library defaults (§6): `v = k_v f`,
/// `w = w_lim atan2(q, .)/(pi/2)` with v1 `atan2(q, k_v f)` and v2 `atan2(q, f)`.
Twist si_to_uni_dynamics(Vec2 si_velocity, double theta, const RobotariumProfile& profile);
/// The same with the heading's cos and sin already known (inline, as si_position_controller).
inline Twist si_to_uni_dynamics(Vec2 si_velocity, Heading heading,
                                const RobotariumProfile& profile) {
  const double c = heading.cos;
  const double s = heading.sin;
  const double kv = profile.si_to_uni_linear_gain;
  const double w_lim = profile.si_to_uni_angular_limit_radps;
  const double f = c * si_velocity.x + s * si_velocity.y;
  const double q = (-s) * si_velocity.x + c * si_velocity.y;
  const double v = kv * f;
  // v1 passes the scaled v to atan2, V2 the bare projection f.
  const double along = profile.version == RobotariumVersion::kV1 ? v : f;
  return {v, w_lim * std::atan2(q, along) / (kPi / 2.0)};
}

/// v1 `create_clf_unicycle_position_controller` (§7): `v = 0.8 rho cos(phi - th)`,
/// `w = 3 rho sin(phi - th)`, unsaturated.
Twist clf_unicycle_position_controller(const Pose& pose, Vec2 goal,
                                       const RobotariumProfile& profile);

/// v2 `create_uni_position_controller` (§7): the SI controller on the look-ahead point
/// (d = 0.03 m), then `si_to_uni_mapping` with that d and no omega cap.
Twist uni_position_controller(const Pose& pose, Vec2 goal, const RobotariumProfile& profile);

/// The SI look-ahead point `(x, y) + d (cos th, sin th)` (§5.2, §6); d in metres.
Vec2 uni_to_si_state(const Pose& pose, double d);

/// Unicycle command to the look-ahead point's velocity, `R(th) diag(1, d) u` (§6).
Vec2 uni_to_si_velocity(Twist u, double theta, double d);

/// Look-ahead point velocity to a unicycle command, `diag(1, 1/d) R(-th) xdot` (§6). omega is
/// clamped to +-omega_limit (rad/s) when omega_limit > 0 (v1 barrier wrapper: pi; 0 = none).
/// `version` picks the reference's rounding order (v1 scales q by 1/d, v2 folds 1/d into R).
Twist si_to_uni_mapping(Vec2 si_velocity, double theta, double d, double omega_limit,
                        RobotariumVersion version = RobotariumVersion::kV1);

/// Convergence test (§8): `|p - goal| <= tolerance_m` (v1 default 0.02 m, v2 0.05 m).
bool at_position(Vec2 p, Vec2 goal, double tolerance_m);

/// Safety violations as the Robotarium's `_validate` counts them (§4), accumulated over steps.
struct ViolationCounts {
  std::int64_t collision_pairs = 0;  ///< V2 `robots_too_close`: pairs i<j within 0.135 m
  std::int64_t collision_steps = 0;  ///< steps with at least one such pair
  std::int64_t boundary_steps = 0;   ///< V2 `robots_outside_boundaries`: steps with any robot out
  std::int64_t boundary_robot_steps = 0;  ///< v1: per-robot out-of-arena counts, summed
  std::int64_t actuator_steps = 0;  ///< steps where any unthresholded wheel exceeds 12.5 rad/s
  /// Smallest distance seen between collision-circle centres (0.025 m ahead of the axle), m.
  double min_distance_m = std::numeric_limits<double>::infinity();
};

/// Buffers count_violations() reuses, so that a step allocates nothing and costs O(N).
struct ViolationScratch {
  std::vector<Vec2> centres;
  SpatialGrid grid{0.5};
};

/// Adds one step's violations to `counts`, on PRE-step poses and UNTHRESHOLDED commands, as the
/// simulator does before it thresholds and integrates (§3 step 2, §4). Fixed robots (e.g. dead)
/// skip the actuator check but still count as bodies; the context's near pairs, when given, are
/// used instead of a grid sweep whenever their radius is wide enough.
void count_violations(std::span<const Pose> poses, std::span<const Twist> commands,
                      const RobotariumProfile& profile, ViolationCounts& counts,
                      ViolationScratch& scratch, const PoseContext& context = {});
/// The same with fresh buffers, for one-off checks.
void count_violations(std::span<const Pose> poses, std::span<const Twist> commands,
                      const RobotariumProfile& profile, ViolationCounts& counts,
                      const PoseContext& context = {});

}  // namespace endure
