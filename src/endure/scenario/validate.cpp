// validate(): every problem in a ScenarioDef, each with its key path (design.md, errors). Checks
// are grouped by section; each reports and carries on, so the user sees all problems at once.
// Non-finite numbers are reported once by a visitor over every field; the range checks below skip
// them so that a NaN does not also read as "must be positive".
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "endure/core/geometry.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/policy/policy.hpp"
#include "endure/scenario/fields.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/scenario/validate_internal.hpp"

namespace endure {
namespace {

constexpr std::int64_t kMaxIterations = 1000000000;
constexpr std::int64_t kMaxRoundsPerIteration = 1000;
// Magnitude bounds: far beyond any sensible robot world, and far enough from the double range
// that no product or sum of a run (speed x time, value x deliveries, width x height) overflows
// to inf or turns into NaN.
constexpr double kMaxMagnitude = 1e9;
constexpr double kMaxArenaCoordinateM = 1e6;
constexpr double kMaxDtS = 1.0;
// The simple-polygon check compares every pair of edges.
constexpr std::size_t kMaxPolygonVertices = 10000;
// The path planner's set-up tests pairs of obstacle corners before the first iteration. Counted
// as kDiscSides per disc and vertices + 8 per polygon (its convex corners are rounded by arcs of
// at most 45 degrees).
/// The path planner's set-up work, corners^2 x the largest obstacle's corners
/// (validate_obstacles()): 1000 discs (16,000 corners) take 8 s; a polygon of 2000 vertices about
/// 1 s, as its visibility tests look only at the edges near them (docs/reliability.md).
constexpr double kMaxPlannerWork = 1e10;

}  // namespace

namespace validate_detail {

void require_positive(Problems& p, const std::string& key, double x) {
  if (std::isfinite(x) && x <= 0.0) p.add(key, "must be positive, got " + fmt_num(x));
}

void require_non_negative(Problems& p, const std::string& key, double x) {
  if (std::isfinite(x) && x < 0.0) p.add(key, "must not be negative, got " + fmt_num(x));
}

void require_in_range(Problems& p, const std::string& key, double x, double lo, double hi) {
  if (std::isfinite(x) && (x < lo || x > hi))
    p.add(key, "must be in [" + fmt_num(lo) + ", " + fmt_num(hi) + "], got " + fmt_num(x));
}

void require_count_in_range(Problems& p, const std::string& key, std::int64_t n, std::int64_t lo,
                            std::int64_t hi) {
  if (n < lo || n > hi)
    p.add(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                   std::to_string(n));
}

bool arena_is_usable(const ArenaDef& a) {
  for (double v : {a.x_min_m, a.x_max_m, a.y_min_m, a.y_max_m})
    if (!std::isfinite(v) || std::abs(v) > kMaxArenaCoordinateM) return false;
  return a.x_min_m < a.x_max_m && a.y_min_m < a.y_max_m;
}

bool inside_arena(Vec2 q, const ArenaDef& a) {
  return q.x >= a.x_min_m && q.x <= a.x_max_m && q.y >= a.y_min_m && q.y <= a.y_max_m;
}

/// The obstacle containing q, as a key path ("obstacles.discs[0]"), or nullopt.
std::optional<std::string> obstacle_containing(Vec2 q, const ObstaclesDef& o) {
  for (std::size_t i = 0; i < o.discs.size(); ++i)
    if (distance(q, o.discs[i].center_m) < o.discs[i].radius_m)
      return indexed("obstacles.discs", i);
  for (std::size_t i = 0; i < o.polygons.size(); ++i)
    if (o.polygons[i].vertices_m.size() >= 3 && point_in_polygon(q, o.polygons[i].vertices_m))
      return indexed("obstacles.polygons", i);
  return std::nullopt;
}

/// A point the robots must reach or start from: inside the arena and outside every obstacle.
void validate_point(const ScenarioDef& d, Problems& p, const std::string& key, Vec2 q) {
  if (!std::isfinite(q.x) || !std::isfinite(q.y)) return;
  if (!inside_arena(q, d.arena)) {
    p.add(key, "(" + fmt_num(q.x) + ", " + fmt_num(q.y) + ") is outside the arena");
    return;
  }
  if (auto obstacle = obstacle_containing(q, d.obstacles))
    p.add(key, "(" + fmt_num(q.x) + ", " + fmt_num(q.y) + ") is inside " + *obstacle);
}

/// Range checks shared by the [robots] defaults and the resolved parameters of each robot.

}  // namespace validate_detail

namespace {

using namespace validate_detail;

/// Reports every non-finite double anywhere in the def, with its exact key path.
class NonFiniteFinder {
 public:
  explicit NonFiniteFinder(Problems& problems, std::string prefix = "")
      : problems_(problems), prefix_(std::move(prefix)) {}

  template <class T>
  void field(std::string_view key, const T& value) {
    if (!all_finite(value)) {
      problems_.add(prefix_ + std::string(key), "not a finite number");
      return;
    }
    const double largest = largest_magnitude(value);
    if (largest > kMaxMagnitude)
      problems_.add(
          prefix_ + std::string(key),
          "magnitude " + fmt_num(largest) + " is above the limit of " + fmt_num(kMaxMagnitude));
  }
  template <class E>
  void table_array(std::string_view key, const std::vector<E>& elements) {
    for (std::size_t i = 0; i < elements.size(); ++i) {
      NonFiniteFinder inner(problems_, prefix_ + indexed(key, i) + ".");
      visit_fields(elements[i], inner);
    }
  }

 private:
  static bool all_finite(double x) { return std::isfinite(x); }
  static bool all_finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
  static bool all_finite(const Pose& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
  }
  static bool all_finite(const std::optional<double>& x) { return !x || std::isfinite(*x); }
  template <class T>
  static bool all_finite(const std::vector<T>& xs) {
    for (const auto& x : xs)
      if (!all_finite(x)) return false;
    return true;
  }
  template <class T>
  static bool all_finite(const T&) {
    return true;  // integers, strings, bools
  }
  static double largest_magnitude(double x) { return std::abs(x); }
  static double largest_magnitude(Vec2 p) { return std::max(std::abs(p.x), std::abs(p.y)); }
  static double largest_magnitude(const Pose& p) {
    return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.theta)});
  }
  static double largest_magnitude(const std::optional<double>& x) { return x ? std::abs(*x) : 0.0; }
  template <class T>
  static double largest_magnitude(const std::vector<T>& xs) {
    double m = 0.0;
    for (const auto& x : xs) m = std::max(m, largest_magnitude(x));
    return m;
  }
  template <class T>
  static double largest_magnitude(const T&) {
    return 0.0;  // integers (range-checked one by one), strings, bools
  }

  Problems& problems_;
  std::string prefix_;
};

template <std::size_t N>
void require_one_of(Problems& p, const std::string& key, const std::string& value,
                    const std::array<std::string_view, N>& names) {
  for (auto name : names)
    if (value == name) return;
  std::string list;
  for (auto name : names) list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  p.add(key, "unknown name \"" + value + "\"; expected one of " + list);
}

/// policy.name must be a row of the policy table (policy/policy.hpp), built-in or registered.
void require_policy_name(Problems& p, const std::string& value) {
  if (is_policy_name(value)) return;
  std::string list;
  for (const std::string& name : policy_names())
    list += (list.empty() ? "\"" : ", \"") + name + "\"";
  p.add("policy.name", "unknown policy \"" + value + "\"; expected one of " + list);
}

void validate_top_level(const ScenarioDef& d, Problems& p) {
  if (d.name.empty()) p.add("name", "must not be empty");
  if (d.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    p.add("seed", "must fit a TOML integer (at most 9223372036854775807)");
  require_count_in_range(p, "iterations", d.iterations, 0, kMaxIterations);
  require_positive(p, "dt_s", d.dt_s);
  if (std::isfinite(d.dt_s) && d.dt_s > kMaxDtS)
    p.add("dt_s", "must be at most " + fmt_num(kMaxDtS) +
                      " s per iteration (the Robotarium's is "
                      "0.033), got " +
                      fmt_num(d.dt_s));
  require_one_of(p, "robotarium_profile", d.robotarium_profile, kProfileNames);
}

/// True if the arena's bounds are finite, within the coordinate limit and not empty, so its
/// width and height are finite positive numbers that later checks may compute with.

void validate_arena(const ArenaDef& a, Problems& p) {
  const std::pair<const char*, double> bounds[] = {{"arena.x_min_m", a.x_min_m},
                                                   {"arena.x_max_m", a.x_max_m},
                                                   {"arena.y_min_m", a.y_min_m},
                                                   {"arena.y_max_m", a.y_max_m}};
  for (const auto& [key, v] : bounds)
    if (std::isfinite(v) && std::abs(v) > kMaxArenaCoordinateM && std::abs(v) <= kMaxMagnitude)
      p.add(key, "must be in [" + fmt_num(-kMaxArenaCoordinateM) + ", " +
                     fmt_num(kMaxArenaCoordinateM) + "] m, got " + fmt_num(v));
  if (std::isfinite(a.x_min_m) && std::isfinite(a.x_max_m) && a.x_min_m >= a.x_max_m)
    p.add("arena.x_max_m", "arena is empty: x_max_m must exceed x_min_m");
  if (std::isfinite(a.y_min_m) && std::isfinite(a.y_max_m) && a.y_min_m >= a.y_max_m)
    p.add("arena.y_max_m", "arena is empty: y_max_m must exceed y_min_m");
}

void validate_sites(const ScenarioDef& d, Problems& p) {
  const SitesDef& s = d.sites;
  require_positive(p, "sites.arrival_radius_m", s.arrival_radius_m);
  if (d.robots.count > 0) {
    if (s.treasures.empty()) p.add("sites.treasures", "at least one treasure site is needed");
    if (s.bins.empty()) p.add("sites.bins", "at least one collection bin is needed");
    if (s.stations.empty()) p.add("sites.stations", "at least one recharging station is needed");
  }
  for (std::size_t i = 0; i < s.treasures.size(); ++i) {
    const std::string key = indexed("sites.treasures", i);
    validate_point(d, p, key + ".position_m", s.treasures[i].position_m);
    require_non_negative(p, key + ".value", s.treasures[i].value);
    require_non_negative(p, key + ".respawn_s", s.treasures[i].respawn_s);
  }
  for (std::size_t i = 0; i < s.bins.size(); ++i)
    validate_point(d, p, indexed("sites.bins", i) + ".position_m", s.bins[i].position_m);
  for (std::size_t i = 0; i < s.stations.size(); ++i)
    validate_point(d, p, indexed("sites.stations", i) + ".position_m", s.stations[i].position_m);
}

/// Why the closed polygon `v` is not simple (edges that cross or touch, a repeated vertex, an
/// edge folding back on the previous one), or nullopt if it is. Every pair of non-adjacent
/// edges is compared (O(n^2); callers bound n), with a bounding-box test first.
std::optional<std::string> self_intersection(const std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  const auto next = [n](std::size_t i) { return (i + 1) % n; };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i];
    const Vec2 b = v[next(i)];
    const Vec2 c = v[next(next(i))];
    if (a.x == b.x && a.y == b.y)
      return "vertices " + std::to_string(i) + " and " + std::to_string(next(i)) + " coincide";
    const double turn = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
    const double along = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
    if (turn == 0.0 && along < 0.0)
      return "the edge from vertex " + std::to_string(next(i)) + " folds back over the one before";
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i];
    const Vec2 b = v[next(i)];
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the wrap-around
      const Vec2 c = v[j];
      const Vec2 d = v[next(j)];
      if (std::max(c.x, d.x) < std::min(a.x, b.x) || std::min(c.x, d.x) > std::max(a.x, b.x) ||
          std::max(c.y, d.y) < std::min(a.y, b.y) || std::min(c.y, d.y) > std::max(a.y, b.y))
        continue;
      if (segments_intersect(a, b, c, d))
        return "edges " + std::to_string(i) + "-" + std::to_string(next(i)) + " and " +
               std::to_string(j) + "-" + std::to_string(next(j)) + " cross";
    }
  }
  return std::nullopt;
}

void validate_obstacles(const ObstaclesDef& o, Problems& p) {
  require_non_negative(p, "obstacles.clearance_m", o.clearance_m);
  // The path planner tests the tangent pairs of corners, each against the shapes along it:
  // at most about corners^2 x the largest shape's corners of work.
  std::size_t largest = o.discs.empty() ? 0 : static_cast<std::size_t>(PathPlanner::kDiscSides);
  std::size_t corners = o.discs.size() * static_cast<std::size_t>(PathPlanner::kDiscSides);
  for (const auto& polygon : o.polygons) {
    corners += polygon.vertices_m.size() + 8;
    largest = std::max(largest, polygon.vertices_m.size() + 8);
  }
  const double work =
      static_cast<double>(corners) * static_cast<double>(corners) * static_cast<double>(largest);
  if (work > kMaxPlannerWork)
    p.add("obstacles",
          fmt::format("the obstacles have about {} corners ({} per disc, vertices + 8 per "
                      "polygon), the largest {}; the path planner's work, corners^2 x the "
                      "largest, is about {:.2g}, over its limit of {:.0g} (about 1000 discs, or "
                      "one polygon of 2000 vertices)",
                      corners, PathPlanner::kDiscSides, largest, work, kMaxPlannerWork));
  for (std::size_t i = 0; i < o.discs.size(); ++i)
    require_positive(p, indexed("obstacles.discs", i) + ".radius_m", o.discs[i].radius_m);
  for (std::size_t i = 0; i < o.polygons.size(); ++i) {
    const auto& v = o.polygons[i].vertices_m;
    const std::string key = indexed("obstacles.polygons", i) + ".vertices_m";
    if (v.size() < 3) {
      p.add(key, "a polygon needs at least 3 vertices, got " + std::to_string(v.size()));
    } else if (v.size() > kMaxPolygonVertices) {
      p.add(key, "has " + std::to_string(v.size()) + " vertices; the limit is " +
                     std::to_string(kMaxPolygonVertices) + " per polygon");
    } else if (!std::isfinite(polygon_signed_area(v))) {
      // Non-finite vertices are reported by the finite-number check.
    } else if (polygon_signed_area(v) == 0.0) {
      p.add(key, "polygon has zero area");
    } else if (const auto why = self_intersection(v)) {
      p.add(key, "the polygon is not simple: " + *why +
                     " (draw its outline without crossing; split it into simple polygons)");
    }
  }
}

void validate_comms(const CommsDef& c, Problems& p) {
  require_positive(p, "comms.comm_range_m", c.comm_range_m);
  require_count_in_range(p, "comms.rounds_per_iteration", c.rounds_per_iteration, 1,
                         kMaxRoundsPerIteration);
  require_in_range(p, "comms.drop_probability", c.drop_probability, 0.0, 1.0);
  require_count_in_range(p, "comms.delay_rounds", c.delay_rounds, 0, kMaxIterations);
  require_count_in_range(p, "comms.record_horizon_hops", c.record_horizon_hops, 0, kMaxRobots);
}

void validate_policy(const PolicyDef& q, Problems& p) {
  require_policy_name(p, q.name);
  require_non_negative(p, "policy.value_weight", q.value_weight);
  require_in_range(p, "policy.min_energy_pct", q.min_energy_pct, 0.0, 100.0);
  require_in_range(p, "policy.arrival_reserve_pct", q.arrival_reserve_pct, 0.0, 100.0);
  require_positive(p, "policy.deadlock_distance_m", q.deadlock_distance_m);
  require_positive(p, "policy.deadlock_time_s", q.deadlock_time_s);
  require_in_range(p, "policy.deadlock_noise_rad", q.deadlock_noise_rad, 0.0, kPi);
  require_positive(p, "policy.escape_time_s", q.escape_time_s);
  require_in_range(p, "policy.greedy_low_battery_pct", q.greedy_low_battery_pct, 0.0, 100.0);
  require_in_range(p, "policy.greedy_charge_target_pct", q.greedy_charge_target_pct, 0.0, 100.0);
  require_in_range(p, "policy.cbaa_low_battery_pct", q.cbaa_low_battery_pct, 0.0, 100.0);
  require_in_range(p, "policy.cbaa_charge_target_pct", q.cbaa_charge_target_pct, 0.0, 100.0);
  // A robot that charges to at most its "low" level would turn straight back to the station.
  if (q.greedy_low_battery_pct >= q.greedy_charge_target_pct)
    p.add("policy.greedy_charge_target_pct", "must be above greedy_low_battery_pct");
  if (q.cbaa_low_battery_pct >= q.cbaa_charge_target_pct)
    p.add("policy.cbaa_charge_target_pct", "must be above cbaa_low_battery_pct");
}

void validate_faults(const ScenarioDef& d, Problems& p) {
  const FaultsDef& f = d.faults;
  for (std::size_t i = 0; i < f.robot_failures.size(); ++i) {
    const RobotFailureDef& failure = f.robot_failures[i];
    const std::string key = indexed("faults.robot_failures", i);
    if (failure.robot < 0 || failure.robot >= d.robots.count)
      p.add(key + ".robot", "robot " + std::to_string(failure.robot) +
                                " does not exist (robots.count is " +
                                std::to_string(d.robots.count) + ")");
    require_non_negative(p, key + ".at_s", failure.at_s);
  }
  require_non_negative(p, "faults.robot_failure_rate_per_s", f.robot_failure_rate_per_s);
  const auto stations = static_cast<std::int64_t>(d.sites.stations.size());
  for (std::size_t i = 0; i < f.station_outages.size(); ++i) {
    const StationOutageDef& outage = f.station_outages[i];
    const std::string key = indexed("faults.station_outages", i);
    if (outage.station < 0 || outage.station >= stations)
      p.add(key + ".station", "station " + std::to_string(outage.station) +
                                  " does not exist (there are " + std::to_string(stations) +
                                  " stations)");
    require_non_negative(p, key + ".from_s", outage.from_s);
    if (std::isfinite(outage.from_s) && std::isfinite(outage.until_s) &&
        outage.until_s <= outage.from_s)
      p.add(key + ".until_s", "must be after from_s (" + fmt_num(outage.from_s) + "), got " +
                                  fmt_num(outage.until_s));
  }
}

}  // namespace

std::vector<InputProblem> validate(const ScenarioDef& def, const std::string& file) {
  Problems problems(file);
  NonFiniteFinder finder(problems);
  visit_fields(def, finder);
  validate_top_level(def, problems);
  validate_arena(def.arena, problems);
  validate_robots(def, problems);
  validate_sites(def, problems);
  validate_obstacles(def.obstacles, problems);
  validate_comms(def.comms, problems);
  validate_comm_pairs(def, problems);
  validate_policy(def.policy, problems);
  validate_faults(def, problems);
  return problems.take();
}

}  // namespace endure
