// The Robotarium's constants, per API version (robotarium-model.md §1, §5-§8, §11).
// `v1` is the classic API of the paper's era (the default); `v2` is current upstream.
#pragma once

#include <string_view>

#include "endure/core/vec2.hpp"

namespace endure {

enum class RobotariumVersion { kV1, kV2 };

/// Every constant that differs between, or is shared by, the two Robotarium API versions.
struct RobotariumProfile {
  RobotariumVersion version = RobotariumVersion::kV1;
  double dt_s = 0.033;
  // Robot body and actuators (§1, §2).
  double wheel_radius_m = 0.016;
  double base_length_m = 0.105;  ///< wheel separation used by the thresholding round trip
  double max_wheel_radps = 12.5;
  double max_linear_mps = 0.2;
  // Collision check (§4): circle of this diameter, centred this far ahead of the axle.
  double collision_diameter_m = 0.135;
  double collision_offset_m = 0.025;
  // SI position controller (§7).
  double si_gain_x = 1.0;
  double si_gain_y = 1.0;
  double si_velocity_limit_mps = 0.15;
  // si_to_uni dynamics (§6).
  double si_to_uni_linear_gain = 1.0;
  double si_to_uni_angular_limit_radps = kPi;
  // v1 CLF unicycle position controller (§7).
  double clf_linear_gain = 0.8;
  double clf_angular_gain = 3.0;
  // v2 unicycle position controller (§7): SI controller on the look-ahead point.
  double uni_position_projection_m = 0.03;
  // Unicycle barrier certificate with boundary (§5.2, §5.3).
  double barrier_gain = 100.0;            ///< gamma of the cubic class-K function
  double barrier_safety_radius_m = 0.17;  ///< Ds, after the wrapper adds the projection
  double barrier_projection_m = 0.05;     ///< look-ahead distance d of the SI point
  double boundary_gain = 40.0;            ///< 0.4 * gamma
  double boundary_margin_m = 0.085;       ///< Ds / 2
  double boundary_x_min_m = -1.6, boundary_x_max_m = 1.6;
  double boundary_y_min_m = -1.0, boundary_y_max_m = 1.0;
  /// v1: SI velocities above this norm are scaled down before the QP (no octagon rows).
  /// v2: the bound of each of the 8 octagon rows is octagon_bound_mps (0.2 cos(pi/8)).
  double magnitude_limit_mps = 0.2;
  double octagon_bound_mps = 0.0;
  /// v1 clamps the mapped-back omega to +-pi; v2 has no cap (0 means no cap).
  double barrier_omega_limit_radps = kPi;
  double at_position_tolerance_m = 0.02;
  /// Infeasible QP: v1 returns the last iterate, v2 commands zero velocity to every robot.
  bool zero_on_qp_failure = false;
};

/// The classic API (commit 5ec16db), the paper's era.
RobotariumProfile robotarium_v1();
/// Upstream V2 (commit b23069e).
RobotariumProfile robotarium_v2();
/// "v1" or "v2"; anything else is a programming error (validate() rejects it first).
RobotariumProfile robotarium_profile(std::string_view name);

}  // namespace endure
