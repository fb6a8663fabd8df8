// validate() (scenario.hpp), the robots section: per-robot parameters and overrides, placement,
// spacing, density and the communication pairs a team makes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "endure/core/geometry.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/scenario/fields.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/scenario/validate_internal.hpp"

namespace endure {
namespace validate_detail {
namespace {

/// Pairs of robots within the communication range (validate_comm_pairs()).
constexpr double kMaxCommPairs = 1e7;

}  // namespace

void validate_params(const RobotParamsDef& r, Problems& p, const std::string& prefix) {
  require_positive(p, prefix + "battery_capacity_pct", r.battery_capacity_pct);
  require_non_negative(p, prefix + "initial_energy_pct", r.initial_energy_pct);
  require_positive(p, prefix + "max_speed_mps", r.max_speed_mps);
  require_non_negative(p, prefix + "static_drain_pct", r.static_drain_pct);
  require_non_negative(p, prefix + "move_drain_pct_per_m", r.move_drain_pct_per_m);
  require_non_negative(p, prefix + "carry_drain_pct", r.carry_drain_pct);
  require_positive(p, prefix + "charge_pct", r.charge_pct);
  if (r.initial_energy_pct > r.battery_capacity_pct)
    p.add(prefix + "initial_energy_pct", "initial energy " + fmt_num(r.initial_energy_pct) +
                                             " is above battery_capacity_pct " +
                                             fmt_num(r.battery_capacity_pct));
}

/// True if the override sets the parameter called `name` (a key under [robots]).
bool overrides_param(const RobotOverrideDef& o, std::string_view name) {
  struct Find {
    std::string_view name;
    bool set = false;
    void field(std::string_view key, const std::optional<double>& x) {
      if (key == name) set = x.has_value();
    }
  } find{name};
  visit_robot_params(o, find, "");
  return find.set;
}

/// Each override names an existing robot once; its values are checked as the robot ends up.
void validate_overrides(const RobotsDef& robots, Problems& p) {
  std::set<std::int64_t> seen;
  for (std::size_t i = 0; i < robots.overrides.size(); ++i) {
    const RobotOverrideDef& o = robots.overrides[i];
    const std::string key = indexed("robots.overrides", i);
    if (o.robot < 0 || o.robot >= robots.count) {
      p.add(key + ".robot", "robot " + std::to_string(o.robot) +
                                " does not exist (robots.count is " + std::to_string(robots.count) +
                                ")");
    } else if (!seen.insert(o.robot).second) {
      p.add(key + ".robot", "robot " + std::to_string(o.robot) + " is overridden twice");
    }
    // Range-check only what the override sets (defaults are checked once, under robots.), but
    // the energy bound on the merged parameters: E_0 must fit this robot's own E_max.
    Problems local(p.file());
    validate_params(merge_robot_params(robots.params, o), local, key + ".");
    for (InputProblem& problem : local.take()) {
      const std::string name = problem.key.substr(key.size() + 1);
      // "E_0 above E_max" is keyed on initial_energy_pct but also arises from a lower capacity.
      const bool sets_it = overrides_param(o, name) ||
                           (name == "initial_energy_pct" && o.battery_capacity_pct.has_value());
      if (sets_it) p.add(std::move(problem.key), std::move(problem.message));
    }
  }
}

void validate_placement(const RobotsDef& r, Problems& p) {
  require_count_in_range(p, "robots.placement_tiles_x", r.placement_tiles_x, 0, kMaxRobots);
  require_count_in_range(p, "robots.placement_tiles_y", r.placement_tiles_y, 0, kMaxRobots);
  if ((r.placement_tiles_x == 0) != (r.placement_tiles_y == 0))
    p.add("robots.placement_tiles_y",
          "must be 0 exactly when robots.placement_tiles_x is (both 0: the whole arena)");
  else if (r.placement_tiles_x > 0 && r.placement_tiles_x <= kMaxRobots &&
           r.placement_tiles_y <= kMaxRobots && r.placement_tiles_x * r.placement_tiles_y > r.count)
    p.add("robots.placement_tiles_x",
          "gives " + std::to_string(r.placement_tiles_x * r.placement_tiles_y) + " tiles for " +
              std::to_string(r.count) + " robots; use at most one tile per robot");
}

void validate_spacing(const ScenarioDef& d, Problems& p) {
  const RobotsDef& r = d.robots;
  require_non_negative(p, "robots.min_spacing_m", r.min_spacing_m);
  if (!r.initial_poses.empty() || !std::isfinite(r.min_spacing_m) || r.min_spacing_m <= 0.0) return;
  // With a bad arena (reported on its own keys) the areas below would be meaningless.
  if (!arena_is_usable(d.arena) || r.count < 1 || r.count > kMaxRobots) return;
  // Random sequential placement jams near 55% disc coverage; refuse well before it, so that the
  // pose drawer always terminates. With tiles, the fullest tile is the one that counts.
  const bool tiled = r.placement_tiles_x > 0 && r.placement_tiles_y > 0 &&
                     r.placement_tiles_x * r.placement_tiles_y <= r.count;
  const std::int64_t cols = tiled ? r.placement_tiles_x : 1;
  const std::int64_t rows = tiled ? r.placement_tiles_y : 1;
  const std::int64_t per_tile = (r.count + cols * rows - 1) / (cols * rows);
  const double w =
      (d.arena.x_max_m - d.arena.x_min_m) / static_cast<double>(cols) - 2.0 * r.min_spacing_m;
  const double h =
      (d.arena.y_max_m - d.arena.y_min_m) / static_cast<double>(rows) - 2.0 * r.min_spacing_m;
  const double disc_area = kPi * 0.25 * r.min_spacing_m * r.min_spacing_m;
  const double needed = static_cast<double>(per_tile) * disc_area;
  if (w <= 0.0 || h <= 0.0 || needed > 0.3 * w * h)
    p.add("robots.min_spacing_m", "cannot place " + std::to_string(r.count) + " robots " +
                                      fmt_num(r.min_spacing_m) + " m apart in the arena" +
                                      (tiled ? "'s placement tiles" : "") +
                                      "; lower it or give initial_poses");
}

/// Robots the arena holds at the barrier's safety distance Ds: one per square of side Ds (221
/// in the paper arena). The barrier's cost is bounded by the team size whatever the crowding
/// (oversized clusters are solved robot by robot), but the pairs within the communication
/// range, and the policies' messages over them, grow with the density, so a denser team is
/// refused before any work.
void validate_density(const ScenarioDef& d, Problems& p) {
  const RobotsDef& r = d.robots;
  if (!arena_is_usable(d.arena) || r.count < 1 || r.count > kMaxRobots) return;
  if (std::find(kProfileNames.begin(), kProfileNames.end(), d.robotarium_profile) ==
      kProfileNames.end())
    return;
  const double ds = robotarium_profile(d.robotarium_profile).barrier_safety_radius_m;
  const double width = d.arena.x_max_m - d.arena.x_min_m;
  const double height = d.arena.y_max_m - d.arena.y_min_m;
  const auto most = static_cast<std::int64_t>(width * height / (ds * ds));
  if (r.count > most)
    p.add("robots.count", fmt::format("{} robots do not fit the {} m x {} m arena: at one robot "
                                      "per square of the safety distance ({} m) it holds at most "
                                      "{}; enlarge the arena",
                                      r.count, width, height, ds, most));
}

/// Pairs of robots within the communication range for a team spread evenly over the arena
/// (every pair once the range spans it): each iteration finds them, and the communication
/// graph, the collision count and the barrier start from them. A range that makes too many
/// neighbours is refused before any work.
void validate_comm_pairs(const ScenarioDef& d, Problems& p) {
  const double range = d.comms.comm_range_m;
  if (!arena_is_usable(d.arena) || d.robots.count < 2 || d.robots.count > kMaxRobots ||
      !(range > 0.0) || !std::isfinite(range))
    return;
  const double area = (d.arena.x_max_m - d.arena.x_min_m) * (d.arena.y_max_m - d.arena.y_min_m);
  const auto n = static_cast<double>(d.robots.count);
  const double pairs = 0.5 * n * (n - 1.0) * std::min(1.0, kPi * range * range / area);
  if (pairs > kMaxCommPairs)
    p.add("comms.comm_range_m",
          fmt::format("a range of {} m makes about {:.2g} pairs of the {} robots neighbours in "
                      "this arena; the limit is {:.0g}: lower the range",
                      range, pairs, d.robots.count, kMaxCommPairs));
}

void validate_robots(const ScenarioDef& d, Problems& p) {
  const RobotsDef& r = d.robots;
  require_count_in_range(p, "robots.count", r.count, 1, kMaxRobots);
  validate_placement(r, p);
  validate_spacing(d, p);
  validate_density(d, p);
  if (!r.initial_poses.empty() && static_cast<std::int64_t>(r.initial_poses.size()) != r.count)
    p.add("robots.initial_poses", "has " + std::to_string(r.initial_poses.size()) +
                                      " poses but robots.count is " + std::to_string(r.count));
  for (std::size_t i = 0; i < r.initial_poses.size(); ++i)
    validate_point(d, p, indexed("robots.initial_poses", i), r.initial_poses[i].position());
  validate_params(r.params, p, "robots.");
  validate_overrides(r, p);
}

}  // namespace validate_detail
}  // namespace endure
