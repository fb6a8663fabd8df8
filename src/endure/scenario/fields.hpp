// fields.hpp: the ONE list of every scenario key. The TOML reader, `--set`, the TOML writer, the
// scenario hash and validate()'s NaN check all walk a ScenarioDef through visit_fields(), so a new
// field is added here once (plus its struct member in scenario_def.hpp) and every tool knows it.
//
// A visitor provides two member templates:
//   v.field(std::string_view key, T& value)          // T: bool, std::int64_t, std::uint64_t,
//                                                    //    double, std::string, Vec2, Pose,
//                                                    //    std::vector<Vec2>, std::vector<Pose>,
//                                                    //    std::optional<double>, and
//                                                    //    NamedEnum choices (scenario_def.hpp)
//   v.table_array(std::string_view key, std::vector<E>& elements)  // E: an element type below;
//                                                    // the visitor recurses with visit_fields(e,
//                                                    v)
// Keys are dotted TOML paths relative to the table being visited: "robots.count" for a
// ScenarioDef, "value" inside a sites.treasures element. Both templates receive `const` members
// when the def is const, so one description serves readers and writers alike.
#pragma once

#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// Stable 64-bit FNV-1a hash of every field (key paths and exact value bits), valid or not;
/// Scenario::hash() is this of its def. Defined in scenario.cpp.
std::uint64_t scenario_def_hash(const ScenarioDef& def);

/// D is T or const T: lets one visit_fields() overload serve both mutable and const defs.
template <class D, class T>
concept DefOf = std::same_as<std::remove_const_t<D>, T>;

/// The per-robot energy and speed keys (paper eqs. 3-4), shared by [robots] (double fields) and
/// each [[robots.overrides]] element (optional fields); `prefix` is "robots." or "".
template <class P, class V>
void visit_robot_params(P& p, V& v, std::string_view prefix) {
  const auto key = [prefix](std::string_view name) { return std::string(prefix) += name; };
  v.field(key("battery_capacity_pct"), p.battery_capacity_pct);
  v.field(key("initial_energy_pct"), p.initial_energy_pct);
  v.field(key("max_speed_mps"), p.max_speed_mps);
  v.field(key("static_drain_pct"), p.static_drain_pct);
  v.field(key("move_drain_pct_per_m"), p.move_drain_pct_per_m);
  v.field(key("carry_drain_pct"), p.carry_drain_pct);
  v.field(key("charge_pct"), p.charge_pct);
}

/// `base` with every parameter that `o` sets replaced: the parameters robot o.robot runs with.
inline RobotParamsDef merge_robot_params(RobotParamsDef base, const RobotOverrideDef& o) {
  // Pair the two structs' members through the one key list, so a new parameter merges too.
  struct Collect {
    std::vector<double*> targets;
    std::vector<const std::optional<double>*> sources;
    void field(std::string_view, double& x) { targets.push_back(&x); }
    void field(std::string_view, const std::optional<double>& x) { sources.push_back(&x); }
  } collect;
  visit_robot_params(base, collect, "");
  visit_robot_params(o, collect, "");
  for (std::size_t k = 0; k < collect.targets.size(); ++k)
    if (*collect.sources[k]) *collect.targets[k] = **collect.sources[k];
  return base;
}

/// Keys of one [[robots.overrides]] element.
template <DefOf<RobotOverrideDef> D, class V>
void visit_fields(D& o, V& v) {
  v.field("robot", o.robot);
  visit_robot_params(o, v, "");
}

/// Keys of one [[sites.treasures]] element.
template <DefOf<TreasureDef> D, class V>
void visit_fields(D& t, V& v) {
  v.field("position_m", t.position_m);
  v.field("value", t.value);
  v.field("respawn_s", t.respawn_s);
}

/// Keys of one [[sites.bins]] element.
template <DefOf<BinDef> D, class V>
void visit_fields(D& b, V& v) {
  v.field("position_m", b.position_m);
}

/// Keys of one [[sites.stations]] element.
template <DefOf<StationDef> D, class V>
void visit_fields(D& s, V& v) {
  v.field("position_m", s.position_m);
}

/// Keys of one [[obstacles.discs]] element.
template <DefOf<DiscObstacleDef> D, class V>
void visit_fields(D& d, V& v) {
  v.field("center_m", d.center_m);
  v.field("radius_m", d.radius_m);
}

/// Keys of one [[obstacles.polygons]] element.
template <DefOf<PolygonObstacleDef> D, class V>
void visit_fields(D& p, V& v) {
  v.field("vertices_m", p.vertices_m);
}

/// Keys of one [[faults.robot_failures]] element.
template <DefOf<RobotFailureDef> D, class V>
void visit_fields(D& f, V& v) {
  v.field("robot", f.robot);
  v.field("at_s", f.at_s);
}

/// Keys of one [[faults.station_outages]] element.
template <DefOf<StationOutageDef> D, class V>
void visit_fields(D& o, V& v) {
  v.field("station", o.station);
  v.field("from_s", o.from_s);
  v.field("until_s", o.until_s);
}

/// Every key of a scenario, in the order the canonical TOML writes them.
template <DefOf<ScenarioDef> D, class V>
void visit_fields(D& d, V& v) {
  v.field("name", d.name);
  v.field("seed", d.seed);
  v.field("iterations", d.iterations);
  v.field("dt_s", d.dt_s);
  v.field("robotarium_profile", d.robotarium_profile);

  v.field("arena.x_min_m", d.arena.x_min_m);
  v.field("arena.x_max_m", d.arena.x_max_m);
  v.field("arena.y_min_m", d.arena.y_min_m);
  v.field("arena.y_max_m", d.arena.y_max_m);

  v.field("robots.count", d.robots.count);
  v.field("robots.min_spacing_m", d.robots.min_spacing_m);
  v.field("robots.initial_poses", d.robots.initial_poses);
  v.field("robots.placement_tiles_x", d.robots.placement_tiles_x);
  v.field("robots.placement_tiles_y", d.robots.placement_tiles_y);
  visit_robot_params(d.robots.params, v, "robots.");
  v.table_array("robots.overrides", d.robots.overrides);

  v.field("sites.arrival_radius_m", d.sites.arrival_radius_m);
  v.table_array("sites.treasures", d.sites.treasures);
  v.table_array("sites.bins", d.sites.bins);
  v.table_array("sites.stations", d.sites.stations);

  v.field("obstacles.clearance_m", d.obstacles.clearance_m);
  v.table_array("obstacles.discs", d.obstacles.discs);
  v.table_array("obstacles.polygons", d.obstacles.polygons);

  v.field("comms.comm_range_m", d.comms.comm_range_m);
  v.field("comms.rounds_per_iteration", d.comms.rounds_per_iteration);
  v.field("comms.drop_probability", d.comms.drop_probability);
  v.field("comms.delay_rounds", d.comms.delay_rounds);
  v.field("comms.record_horizon_hops", d.comms.record_horizon_hops);

  v.field("motion.controller", d.motion.controller);

  v.field("safety.barrier", d.safety.barrier);
  v.field("safety.barrier_solver", d.safety.barrier_solver);
  v.field("safety.energy_sufficiency", d.safety.energy_sufficiency);

  v.field("policy.name", d.policy.name);
  v.field("policy.value_weight", d.policy.value_weight);
  v.field("policy.min_energy_pct", d.policy.min_energy_pct);
  v.field("policy.arrival_reserve_pct", d.policy.arrival_reserve_pct);
  v.field("policy.recharge_planner", d.policy.recharge_planner);
  v.field("policy.deadlock_avoidance", d.policy.deadlock_avoidance);
  v.field("policy.connectivity_maintenance", d.policy.connectivity_maintenance);
  v.field("policy.deadlock_distance_m", d.policy.deadlock_distance_m);
  v.field("policy.deadlock_time_s", d.policy.deadlock_time_s);
  v.field("policy.deadlock_noise_rad", d.policy.deadlock_noise_rad);
  v.field("policy.escape_time_s", d.policy.escape_time_s);
  v.field("policy.greedy_low_battery_pct", d.policy.greedy_low_battery_pct);
  v.field("policy.greedy_charge_target_pct", d.policy.greedy_charge_target_pct);
  v.field("policy.cbaa_low_battery_pct", d.policy.cbaa_low_battery_pct);
  v.field("policy.cbaa_charge_target_pct", d.policy.cbaa_charge_target_pct);

  v.table_array("faults.robot_failures", d.faults.robot_failures);
  v.field("faults.robot_failure_rate_per_s", d.faults.robot_failure_rate_per_s);
  v.table_array("faults.station_outages", d.faults.station_outages);
}

}  // namespace endure
