#include "endure/policy/deadlock_rules.hpp"

#include <algorithm>
#include <cmath>

namespace endure {

namespace {

// Escape goals keep this far (m) from the arena walls.
constexpr double kEscapeWallMarginM = 0.15;

// The point `reach_m` from p at heading `heading_rad`, kept inside the arena.
Vec2 escape_goal(Vec2 p, double heading_rad, double reach_m, const ArenaDef& arena) {
  const Vec2 q = p + reach_m * Vec2{std::cos(heading_rad), std::sin(heading_rad)};
  return {std::clamp(q.x, arena.x_min_m + kEscapeWallMarginM, arena.x_max_m - kEscapeWallMarginM),
          std::clamp(q.y, arena.y_min_m + kEscapeWallMarginM, arena.y_max_m - kEscapeWallMarginM)};
}

}  // namespace

bool is_moving(RobotState s) {
  return s == RobotState::kGoToTreasure || s == RobotState::kGoToBin ||
         s == RobotState::kGoToCharger || s == RobotState::kReconnecting ||
         s == RobotState::kWaitForCharger;
}

bool right_of_way(RobotState state_a, double energy_a, std::size_t id_a, RobotState state_b,
                  double energy_b, std::size_t id_b) {
  const auto rank = [](RobotState s) {
    return s == RobotState::kGoToCharger ? 0 : s == RobotState::kWaitForCharger ? 2 : 1;
  };
  if (rank(state_a) != rank(state_b)) return rank(state_a) < rank(state_b);
  return energy_a < energy_b || (energy_a == energy_b && id_a < id_b);
}

Vec2 sidestep_goal(Vec2 p, double away_rad, double noise_rad, double reach_m,
                   const ArenaDef& arena) {
  const Vec2 left = escape_goal(p, away_rad + 0.5 * kPi + noise_rad, reach_m, arena);
  const Vec2 right = escape_goal(p, away_rad - 0.5 * kPi + noise_rad, reach_m, arena);
  return norm_sq(right - p) > norm_sq(left - p) ? right : left;
}

}  // namespace endure
