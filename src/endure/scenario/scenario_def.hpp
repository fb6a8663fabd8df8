// ScenarioDef: the plain, fully defaulted description of a scenario, exactly as a TOML file or
// `--set key=value` gives it. Field names are the TOML keys (design.md: one name end to end).
// Defaults are the paper scenario (paper-spec.md, "The default scenario"); validate() checks a
// def and Scenario (scenario.hpp) is the immutable, checked result the simulation runs on.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "endure/core/vec2.hpp"

namespace endure {

/// Arena rectangle (m). Robotarium testbed by default (robotarium-model.md §1).
struct ArenaDef {
  double x_min_m = -1.6;
  double x_max_m = 1.6;
  double y_min_m = -1.0;
  double y_max_m = 1.0;
};

/// Per-robot physical and energy parameters (paper eqs. 3-4; units: percent of battery).
/// `robots` gives the defaults for every robot, `robots.overrides` changes single robots.
/// The drain and charge defaults are the paper's coefficients applied once per 10 iterations
/// (paper-spec.md, "Which time step the coefficients belong to"): alpha, beta, gamma, delta / 10.
struct RobotParamsDef {
  double battery_capacity_pct = 100.0;  ///< E_max
  double initial_energy_pct = 100.0;    ///< E_0
  double max_speed_mps = 0.2;           ///< linear speed cap, on top of the wheel limits
  double static_drain_pct = 0.01;       ///< alpha: drain every iteration while alive
  double move_drain_pct_per_m = 0.2;    ///< beta: drain per metre travelled
  double carry_drain_pct = 0.01;        ///< gamma: drain every iteration while carrying
  double charge_pct = 0.05;             ///< delta: gain every iteration while charging
  bool operator==(const RobotParamsDef&) const = default;
};

/// One robot whose parameters differ from the defaults (heterogeneous teams). Unset fields
/// keep the default.
struct RobotOverrideDef {
  std::int64_t robot = 0;  ///< robot index, 0-based
  std::optional<double> battery_capacity_pct;
  std::optional<double> initial_energy_pct;
  std::optional<double> max_speed_mps;
  std::optional<double> static_drain_pct;
  std::optional<double> move_drain_pct_per_m;
  std::optional<double> carry_drain_pct;
  std::optional<double> charge_pct;
};

struct RobotsDef {
  std::int64_t count = 5;
  /// Random initial poses are at least this far apart (m), inside the arena shrunk by it.
  double min_spacing_m = 0.2;
  /// Explicit initial poses [x, y, theta]; when empty, poses are drawn from the seed.
  std::vector<Pose> initial_poses;
  /// Drawn poses: 0 x 0 draws them over the whole arena. X x Y > 0 cuts the arena into X by Y
  /// equal tiles and deals the robots out in index order (tile t, row-major from the lower left,
  /// gets robots t * count / (X Y) onwards), each drawn inside its tile as it would be inside a
  /// one-tile arena: a tiled copy of a scene keeps each copy's team, and neighbouring robots get
  /// neighbouring indices.
  std::int64_t placement_tiles_x = 0;
  std::int64_t placement_tiles_y = 0;
  RobotParamsDef params;  ///< TOML: the keys directly under [robots]
  std::vector<RobotOverrideDef> overrides;
};

struct TreasureDef {
  Vec2 position_m;
  double value = 1.0;
  double respawn_s = 0.0;  ///< delay before the site offers a treasure again after a pick-up
};

struct BinDef {
  Vec2 position_m;
};

struct StationDef {
  Vec2 position_m;
};

struct SitesDef {
  double arrival_radius_m = 0.1;
  std::vector<TreasureDef> treasures;
  std::vector<BinDef> bins;
  std::vector<StationDef> stations;
};

struct DiscObstacleDef {
  Vec2 center_m;
  double radius_m = 0.1;
};

struct PolygonObstacleDef {
  std::vector<Vec2> vertices_m;  ///< simple polygon, either orientation
};

struct ObstaclesDef {
  std::vector<DiscObstacleDef> discs;
  std::vector<PolygonObstacleDef> polygons;
  /// Robots keep at least this clearance (m) from obstacle boundaries, in planning and barrier.
  double clearance_m = 0.1;
};

/// Communication: a disc graph (paper Sec. 2.2 and 2.4).
struct CommsDef {
  double comm_range_m = 1.0;
  std::int64_t rounds_per_iteration = 4;  ///< message exchange rounds (one hop each)
  double drop_probability = 0.0;          ///< each message lost independently
  std::int64_t delay_rounds = 0;          ///< extra rounds a message spends in transit
  /// Energy-aware gossip: a record is relayed only until it has crossed this many edges, agents
  /// forget old records and plan with the stations within energy reach (docs/architecture.md,
  /// "Allocation at scale"). 0: unlimited, the paper's consensus over the connected component.
  std::int64_t record_horizon_hops = 0;
};

/// The nominal controller that drives each robot to its goal (robotarium-model.md §7).
enum class Controller : std::uint8_t {
  kSiPosition,        ///< "si_position": SI position controller, then si_to_uni dynamics
  kUnicyclePosition,  ///< "unicycle_position": v1 CLF controller, v2 uni position controller
};

/// How the barrier certificate is solved (docs/architecture.md, "Barrier at scale").
enum class BarrierSolver : std::uint8_t {
  kDense,      ///< "dense": the reference's one QP over all robots
  kClustered,  ///< "clustered": the same optimum; rows that cannot bind dropped, clusters apart
  /// "decentralized": each robot filters its own command against its neighbours (a different
  /// filter from the reference's)
  kDecentralized,
};

/// The TOML names of a choice: EnumNames<E>::values pairs each enumerator with its name. The
/// field list (fields.hpp) reads, writes and hashes such fields by name.
template <class E>
struct EnumNames;
template <>
struct EnumNames<Controller> {
  static constexpr std::array<std::pair<Controller, std::string_view>, 2> values{
      {{Controller::kSiPosition, "si_position"},
       {Controller::kUnicyclePosition, "unicycle_position"}}};
};
template <>
struct EnumNames<BarrierSolver> {
  static constexpr std::array<std::pair<BarrierSolver, std::string_view>, 3> values{
      {{BarrierSolver::kDense, "dense"},
       {BarrierSolver::kClustered, "clustered"},
       {BarrierSolver::kDecentralized, "decentralized"}}};
};

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires {
  EnumNames<E>::values;
};

/// The TOML name of `e`.
template <NamedEnum E>
constexpr std::string_view enum_name(E e) {
  for (const auto& [value, name] : EnumNames<E>::values)
    if (value == e) return name;
  return "?";
}

/// The enumerator named `name`, if any.
template <NamedEnum E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  for (const auto& [value, n] : EnumNames<E>::values)
    if (n == name) return value;
  return std::nullopt;
}

/// The allowed names, quoted and comma-separated: "dense", "clustered", "decentralized".
template <NamedEnum E>
std::string enum_choices() {
  std::string out;
  for (const auto& [value, name] : EnumNames<E>::values)
    out += (out.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  return out;
}

/// Motion and safety: Robotarium controllers and barrier certificate.
struct MotionDef {
  Controller controller = Controller::kSiPosition;
};

struct SafetyDef {
  bool barrier = true;  ///< unicycle barrier certificate with boundary on/off
  BarrierSolver barrier_solver = BarrierSolver::kClustered;
  /// Energy-sufficiency layer beneath the policy: overrides a task only when the robot could
  /// otherwise no longer reach a station with E_min (docs/energy-sufficiency.md).
  bool energy_sufficiency = false;
};

/// Policy parameters. One table shared by all policies; each reads the keys it needs.
struct PolicyDef {
  std::string name = "energy-aware";
  /// Dimensionless weight of value in U_ij (eq. 2): a treasure of the mean value weighs this
  /// share of the cheapest delivery cycle's energy (Scenario::value_weight_pct).
  double value_weight = 0.12;
  double min_energy_pct = 20.0;  ///< E_min: at or below it a robot heads to a station
  /// Energy a task must leave on arrival at a station, on top of the expected wait there
  /// (docs/paper-map.md explains why this is not E_min).
  double arrival_reserve_pct = 5.0;
  bool recharge_planner = true;  ///< Algorithm 1 on/off (off: fixed-threshold recharging)
  bool deadlock_avoidance = true;
  bool connectivity_maintenance = true;
  double deadlock_distance_m = 0.35;  ///< above Ds + look-ahead: a pair stalled at one goal
  double deadlock_time_s = 3.0;
  double deadlock_noise_rad = 0.7;
  double escape_time_s = 1.5;
  // Greedy baseline (paper Section 3).
  double greedy_low_battery_pct = 30.0;
  double greedy_charge_target_pct = 60.0;
  // CBAA reference: fixed recharge threshold and target.
  double cbaa_low_battery_pct = 30.0;
  double cbaa_charge_target_pct = 100.0;
};

/// A robot that fails for good at a given time (a motor, a controller): it stops where it is,
/// as a robot that runs dry does, and loses any load it carries.
struct RobotFailureDef {
  std::int64_t robot = 0;  ///< robot index, 0-based
  double at_s = 0.0;       ///< fails at the first iteration starting at or after this time
};

/// A recharging station out of service over [from_s, until_s): it charges nobody and sends away
/// every robot on its pad, in its queue or heading to it; every robot knows (docs/paper-map.md).
struct StationOutageDef {
  std::int64_t station = 0;  ///< station index, 0-based
  double from_s = 0.0;
  double until_s = 0.0;
};

/// Fault injection. Message loss and delay are comms.drop_probability and
/// comms.delay_rounds. The defaults inject nothing: a fault-free run is bit-identical to one
/// without this section.
struct FaultsDef {
  std::vector<RobotFailureDef> robot_failures;
  /// Random failures: each robot fails at an exponentially distributed time of this rate,
  /// drawn once per robot from the run's seed (0: never).
  double robot_failure_rate_per_s = 0.0;
  std::vector<StationOutageDef> station_outages;
};

struct ScenarioDef {
  std::string name = "paper";
  std::uint64_t seed = 1;
  std::int64_t iterations = 10000;
  double dt_s = 0.033;
  std::string robotarium_profile = "v1";  ///< "v1" (paper era, default) or "v2" (upstream)
  ArenaDef arena;
  RobotsDef robots;
  SitesDef sites;
  ObstaclesDef obstacles;
  CommsDef comms;
  MotionDef motion;
  SafetyDef safety;
  PolicyDef policy;
  FaultsDef faults;
};

/// The paper scenario of paper-spec.md: 5 robots, 5 treasures, 5 bins, 2 stations.
ScenarioDef paper_scenario_def();

/// The paper scenario tiled to `robots` robots at the paper's density (scaled.cpp): ceil(robots/5)
/// copies of the paper arena and its sites in a near-square grid.
ScenarioDef scaled_paper_scenario_def(std::int64_t robots);

}  // namespace endure
