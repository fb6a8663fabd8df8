#include "endure/motion/robotarium_profile.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace endure {

RobotariumProfile robotarium_v1() {
  return RobotariumProfile{};
}

RobotariumProfile robotarium_v2() {
  RobotariumProfile p;
  p.version = RobotariumVersion::kV2;
  p.base_length_m = 0.11;
  p.si_gain_x = 0.8;
  p.si_gain_y = 0.8;
  p.barrier_gain = 150.0;
  p.barrier_projection_m = 0.03;
  p.barrier_safety_radius_m = 0.12 + 2.0 * 0.03;
  p.boundary_gain = 0.4 * 150.0;
  p.boundary_margin_m = p.barrier_safety_radius_m / 2.0;
  p.magnitude_limit_mps = 0.2;
  p.octagon_bound_mps = 0.2 * std::cos(kPi / 8.0);
  p.barrier_omega_limit_radps = 0.0;
  p.at_position_tolerance_m = 0.05;
  p.zero_on_qp_failure = true;
  return p;
}

RobotariumProfile robotarium_profile(std::string_view name) {
  if (name == "v1") return robotarium_v1();
  if (name == "v2") return robotarium_v2();
  throw std::invalid_argument("unknown Robotarium profile: " + std::string(name));
}

}  // namespace endure
