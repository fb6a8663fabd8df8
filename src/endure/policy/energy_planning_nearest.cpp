// The nearest-first variants of energy_planning.cpp's plain searches: treasure sites scored ring
// by ring until no farther one can win (NearestSites), stations in reach counted on a grid
// (PointCounter) and the cheapest station found nearest first. Equivalence tests pin each to
// its plain version.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "endure/energy/energy.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/energy_planning.hpp"
#include "endure/policy/energy_planning_internal.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {

using energy_planning_detail::evaluate_treasure;
using energy_planning_detail::first_ring_m;
using energy_planning_detail::station_cost;

namespace {

// Squared distance from p to q, as SpatialGrid measures it (so reach tests agree bit for bit).
double grid_dist_sq(Vec2 q, Vec2 p) {
  const Vec2 d = q - p;
  return d.x * d.x + d.y * d.y;
}

}  // namespace

double energy_planning_detail::first_ring_m(const ScenarioDef& def) {
  const double area_m2 =
      (def.arena.x_max_m - def.arena.x_min_m) * (def.arena.y_max_m - def.arena.y_min_m);
  const auto sites = static_cast<double>(std::max<std::size_t>(1, def.sites.treasures.size()));
  return 2.0 * std::sqrt(area_m2 / sites);
}

void NearestSites::start(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                         Vec2 position, double energy_pct, double extra_reserve_pct,
                         const SiteUtilityBound& bound) {
  scenario_ = &scenario;
  planner_ = &planner;
  robot_ = robot;
  position_ = position;
  energy_pct_ = energy_pct;
  extra_reserve_pct_ = extra_reserve_pct;
  bound_ = bound;
  reach_m_ = energy_reach_m(scenario, robot, energy_pct);
  radius_m_ = -1.0;
  seen_ = 0;
  scored_.clear();
}

double NearestSites::bound() const {
  if (radius_m_ < 0.0) return std::numeric_limits<double>::infinity();
  if (!std::isfinite(bound_.max_value)) return bound_.max_value;  // no sites
  const ScenarioDef& def = scenario_->def();
  const RobotParamsDef& params = scenario_->robot(robot_);
  // The straight line is a lower bound on the way only without obstacles, and energy grows
  // with the distance only while no drain is negative.
  if (planner_->has_obstacles() || params.static_drain_pct < 0.0 || params.carry_drain_pct < 0.0 ||
      params.move_drain_pct_per_m < 0.0)
    return std::numeric_limits<double>::infinity();
  const double speed = cruise_speed_mps(*scenario_, robot_);
  const double tau_pct = travel_energy_pct(params, radius_m_, speed, def.dt_s, false);
  const double carry_pct = travel_energy_pct(params, bound_.min_carry_m, speed, def.dt_s, true);
  const double u = scenario_->value_weight_pct(robot_) * bound_.max_value - (tau_pct + carry_pct);
  // A hair above, so rounding in a site's own sums never lets it beat the bound.
  return u + 1e-9 * (1.0 + std::abs(u));
}

bool NearestSites::extend() {
  const ScenarioDef& def = scenario_->def();
  const std::size_t sites = def.sites.treasures.size();
  if (radius_m_ >= reach_m_ || seen_ == sites) return false;
  double next_m = radius_m_ < 0.0 ? first_ring_m(def) : 2.0 * radius_m_;
  if (planner_->has_obstacles() || !(next_m < reach_m_)) next_m = reach_m_;
  scenario_->treasures_within(position_, next_m, ring_);
  const double inner_sq = radius_m_ * radius_m_;
  for (const std::int32_t j : ring_) {
    const auto site = static_cast<std::size_t>(j);
    if (radius_m_ >= 0.0 &&
        grid_dist_sq(def.sites.treasures[site].position_m, position_) <= inner_sq)
      continue;  // scored in an inner ring
    ++seen_;
    const TreasureOption o = evaluate_treasure(*scenario_, *planner_, robot_, position_,
                                               energy_pct_, extra_reserve_pct_, site);
    if (o.feasible) scored_.push_back(o);
  }
  radius_m_ = seen_ == sites ? reach_m_ : next_m;
  return true;
}

bool NearestSites::any_feasible() {
  while (scored_.empty())
    if (!extend()) return false;
  return true;
}

const TreasureOption* NearestSites::option(TreasureId j) {
  const std::size_t site = j.index();
  const double d_sq = grid_dist_sq(scenario_->def().sites.treasures[site].position_m, position_);
  if (!(d_sq <= reach_m_ * reach_m_)) return nullptr;
  if (radius_m_ >= 0.0 && d_sq <= radius_m_ * radius_m_) {
    for (const TreasureOption& o : scored_)
      if (o.treasure == j) return &o;
    return nullptr;  // scored and infeasible
  }
  single_ = evaluate_treasure(*scenario_, *planner_, robot_, position_, energy_pct_,
                              extra_reserve_pct_, site);
  return single_.feasible ? &single_ : nullptr;
}

PointCounter::PointCounter(std::span<const Vec2> points, double cell_m) : cell_m_(cell_m) {
  if (points.empty()) return;
  double x1 = points[0].x, y1 = points[0].y;
  x0_ = x1, y0_ = y1;
  for (const Vec2& q : points) {
    x0_ = std::min(x0_, q.x), y0_ = std::min(y0_, q.y);
    x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
  }
  nx_ = static_cast<std::int64_t>((x1 - x0_) / cell_m_) + 1;
  ny_ = static_cast<std::int64_t>((y1 - y0_) / cell_m_) + 1;
  cell_start_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
  std::vector<std::int64_t> cell(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    cell[k] = cell_y(points[k].y) * nx_ + cell_x(points[k].x);
    ++cell_start_[static_cast<std::size_t>(cell[k]) + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  points_.resize(points.size());
  std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < points.size(); ++k)
    points_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[k])]++)] = points[k];
}

std::int64_t PointCounter::cell_x(double x) const {
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x - x0_) / cell_m_)), 0,
                                  nx_ - 1);
}

std::int64_t PointCounter::cell_y(double y) const {
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((y - y0_) / cell_m_)), 0,
                                  ny_ - 1);
}

std::size_t PointCounter::count_tested(std::int64_t cy, std::int64_t first, std::int64_t last,
                                       Vec2 p, double r2) const {
  std::size_t n = 0;
  if (first > last) return 0;
  const auto begin =
      static_cast<std::size_t>(cell_start_[static_cast<std::size_t>(cy * nx_ + first)]);
  const auto end =
      static_cast<std::size_t>(cell_start_[static_cast<std::size_t>(cy * nx_ + last + 1)]);
  for (std::size_t k = begin; k < end; ++k) n += grid_dist_sq(points_[k], p) <= r2 ? 1 : 0;
  return n;
}

std::size_t PointCounter::count_within(Vec2 p, double radius_m) const {
  if (points_.empty() || !(radius_m >= 0.0)) return 0;
  if (std::isinf(radius_m)) return points_.size();
  const double r2 = radius_m * radius_m;
  // Cells well inside: every point in them is within radius_m by a margin far above rounding.
  const double inner_r2 = r2 * (1.0 - 1e-9);
  const double box_m = radius_m * (1.0 + 1e-9) + 1e-12;
  const std::int64_t y_lo = cell_y(p.y - box_m), y_hi = cell_y(p.y + box_m);
  // The disc holds the points' whole bounding box (the usual case at full energy): all of them.
  const double far_x =
      std::max(std::abs(p.x - x0_), std::abs(p.x - (x0_ + cell_m_ * static_cast<double>(nx_))));
  const double far_y =
      std::max(std::abs(p.y - y0_), std::abs(p.y - (y0_ + cell_m_ * static_cast<double>(ny_))));
  if (far_x * far_x + far_y * far_y < inner_r2) return points_.size();
  std::size_t n = 0;
  for (std::int64_t cy = y_lo; cy <= y_hi; ++cy) {
    const double row_lo = y0_ + static_cast<double>(cy) * cell_m_;
    const double row_hi = row_lo + cell_m_;
    // The row's nearest and farthest y from p (the edge rows hold every point beyond them too).
    const double dy_near = p.y < row_lo ? row_lo - p.y : p.y > row_hi ? p.y - row_hi : 0.0;
    const double dy_far = cy == 0 || cy == ny_ - 1
                              ? std::numeric_limits<double>::infinity()
                              : std::max(std::abs(p.y - row_lo), std::abs(p.y - row_hi));
    if (dy_near * dy_near > r2 * (1.0 + 1e-9) + 1e-12) continue;
    const double w_out = std::sqrt(std::max(0.0, r2 - dy_near * dy_near)) * (1.0 + 1e-9) + 1e-12;
    const std::int64_t x_lo = cell_x(p.x - w_out), x_hi = cell_x(p.x + w_out);
    // Whole cells: inside [p.x - w_in, p.x + w_in] in x and the row within dy_far in y (the edge
    // columns, holding every point beyond them, are never whole).
    std::int64_t in_lo = x_hi + 1, in_hi = x_hi;
    if (dy_far * dy_far < inner_r2) {
      const double w_in = std::sqrt(inner_r2 - dy_far * dy_far);
      in_lo = std::max<std::int64_t>(
          1, static_cast<std::int64_t>(std::ceil((p.x - w_in - x0_) / cell_m_)));
      in_hi = std::min<std::int64_t>(
          nx_ - 2, static_cast<std::int64_t>(std::floor((p.x + w_in - x0_) / cell_m_)) - 1);
      in_lo = std::max(in_lo, x_lo);
      in_hi = std::min(in_hi, x_hi);
    }
    if (in_lo > in_hi) {
      n += count_tested(cy, x_lo, x_hi, p, r2);
      continue;
    }
    n += count_tested(cy, x_lo, in_lo - 1, p, r2);
    n += static_cast<std::size_t>(cell_start_[static_cast<std::size_t>(cy * nx_ + in_hi + 1)] -
                                  cell_start_[static_cast<std::size_t>(cy * nx_ + in_lo)]);
    n += count_tested(cy, in_hi + 1, x_hi, p, r2);
  }
  return n;
}

PointCounter station_counter(const Scenario& scenario) {
  const ScenarioDef& def = scenario.def();
  std::vector<Vec2> points;
  for (const StationDef& st : def.sites.stations) points.push_back(st.position_m);
  const double area_m2 =
      (def.arena.x_max_m - def.arena.x_min_m) * (def.arena.y_max_m - def.arena.y_min_m);
  const double spacing_m =
      std::sqrt(area_m2 / static_cast<double>(std::max<std::size_t>(1, points.size())));
  return PointCounter(points, std::max(1e-3, 2.0 * spacing_m));
}

namespace {

// At most this many stations, cheapest_station_nearest_first() takes all within reach at once.
constexpr std::size_t kFewStations = 8;

}  // namespace

StationChoice cheapest_station_nearest_first(
    const Scenario& scenario, const PathPlanner& planner, std::size_t robot, Vec2 position,
    const std::function<double(StationId)>& wait_iterations,
    const std::function<bool(StationId)>& usable, double within_m) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& params = scenario.robot(robot);
  const double speed = cruise_speed_mps(scenario, robot);
  const std::size_t count = def.sites.stations.size();
  // The travel energy of the ring radius bounds what any station beyond it costs only without
  // obstacles (the straight line is then the way) and with no negative drain.
  const bool bounded = !planner.has_obstacles() && params.static_drain_pct >= 0.0 &&
                       params.move_drain_pct_per_m >= 0.0;
  thread_local std::vector<std::int32_t> ring;
  StationChoice best;
  double best_cost = std::numeric_limits<double>::infinity();
  double inner_m = -1.0;  // every station within it is visited (-1: none yet)
  std::size_t seen = 0;
  // The first ring holds about two stations on average: the nearest one is usually the
  // cheapest, and a ring much wider than it costs a station_cost() per station inside.
  const double first_m = 0.8 * std::sqrt((def.arena.x_max_m - def.arena.x_min_m) *
                                         (def.arena.y_max_m - def.arena.y_min_m) /
                                         static_cast<double>(std::max<std::size_t>(1, count)));
  while (seen < count && inner_m < within_m) {
    double radius_m = inner_m < 0.0 ? first_m : 2.0 * inner_m;
    // A few stations are scored outright: the rings' searches would cost more than they save.
    if (!bounded || !(radius_m < within_m) || count <= kFewStations) radius_m = within_m;
    if (std::isinf(radius_m)) {
      ring.resize(count);
      for (std::size_t s = 0; s < count; ++s) ring[s] = static_cast<std::int32_t>(s);
    } else {
      scenario.stations_within(position, radius_m, ring);
    }
    const double inner_sq = inner_m * inner_m;
    for (const std::int32_t k : ring) {
      const auto s = static_cast<std::size_t>(k);
      if (inner_m >= 0.0 && grid_dist_sq(def.sites.stations[s].position_m, position) <= inner_sq)
        continue;  // visited in an inner ring
      ++seen;
      const StationId id{s};
      if (usable && !usable(id)) continue;
      const auto [choice, cost] =
          station_cost(scenario, planner, params, speed, position, id, wait_iterations);
      if (cost < best_cost || (cost == best_cost && best.station.valid() && id < best.station))
        best_cost = cost, best = choice;
    }
    inner_m = radius_m;
    if (!bounded || !best.station.valid()) continue;
    // A hair below, so rounding in a station's own sums never lets it undercut the bound.
    const double floor_pct = travel_energy_pct(params, inner_m, speed, def.dt_s, false);
    if (best_cost < floor_pct - 1e-9 * (1.0 + std::abs(floor_pct))) break;
  }
  return best;
}

}  // namespace endure
