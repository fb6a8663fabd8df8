#include "endure/energy/budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "endure/energy/energy.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The shortest planned path (m) from `from` to any of `targets`, and its index. Paths are never
// shorter than the straight line, so targets are tried nearest first and the rest pruned.
std::pair<std::size_t, double> nearest_by_path(const PathPlanner& planner, Vec2 from,
                                               const std::vector<Vec2>& targets) {
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k)
    order.emplace_back(distance(from, targets[k]), k);
  std::sort(order.begin(), order.end());
  std::pair<std::size_t, double> best{0, kInf};
  for (const auto& [straight_m, k] : order) {
    if (straight_m >= best.second) break;
    const double path_m = planner.path_length_m(from, targets[k]);
    if (path_m < best.second) best = {k, path_m};
  }
  return best;
}

enum class SiteKind { kBin, kStation };

// As nearest_by_path() over `targets`, the scenario's bins or stations (`kind`); without
// obstacles from the scenario's grids.
std::pair<std::size_t, double> nearest(const Scenario& scenario, const PathPlanner& planner,
                                       Vec2 from, SiteKind kind, const std::vector<Vec2>& targets) {
  if (planner.has_obstacles()) return nearest_by_path(planner, from, targets);
  const std::size_t k = kind == SiteKind::kBin ? scenario.nearest_bin(from).index()
                                               : scenario.nearest_station(from).index();
  return {k, distance(from, targets[k])};
}

// Share of a station's time a robot needs to recover `energy_pct` spent over `away_s`, charging
// at net `gain_pct_per_s`.
double station_share(double energy_pct, double away_s, double gain_pct_per_s) {
  if (energy_pct <= 0.0) return 0.0;
  if (gain_pct_per_s <= 0.0) return kInf;
  const double charge_s = energy_pct / gain_pct_per_s;
  return charge_s / (charge_s + away_s);
}

// The largest n such that the n smallest shares sum to less than `capacity` (at most, when
// `strict` is false). Sums within rounding of the capacity count as equal to it: ten robots
// with share 0.01 / 0.05 fill two stations exactly.
std::int64_t largest_team(std::vector<double> shares, double capacity, bool strict) {
  constexpr double kRounding = 1e-9;
  std::sort(shares.begin(), shares.end());
  const double limit = capacity * (strict ? 1.0 - kRounding : 1.0 + kRounding);
  double sum = 0.0;
  std::int64_t n = 0;
  for (double s : shares) {
    sum += s;
    if (strict ? sum >= limit : sum > limit) break;
    ++n;
  }
  return n;
}

// The legs every robot shares, by planned path length (m): per treasure site, to the bin the
// world delivers to (the nearest one) and from the nearest station; per bin, to the nearest
// station; and the shortest carry (site to any bin) and approach (any bin or station to the site).
struct SiteLegs {
  std::vector<std::size_t> site_bin, site_station, bin_station;
  std::vector<double> site_bin_m, site_station_m, bin_station_m;
  std::vector<double> carry_min_m, approach_min_m;
};

SiteLegs site_legs(const Scenario& scenario, const PathPlanner& planner) {
  const SitesDef& sites = scenario.def().sites;
  std::vector<Vec2> bins, stations;
  for (const BinDef& b : sites.bins) bins.push_back(b.position_m);
  for (const StationDef& st : sites.stations) stations.push_back(st.position_m);
  SiteLegs legs;
  for (std::size_t j = 0; j < sites.treasures.size(); ++j) {
    const Vec2 site = sites.treasures[j].position_m;
    const std::size_t bin = scenario.treasure_bin(j).index();
    legs.site_bin.push_back(bin);
    legs.site_bin_m.push_back(planner.path_length_m(site, bins[bin]));
    const auto [station, station_m] =
        nearest(scenario, planner, site, SiteKind::kStation, stations);
    legs.site_station.push_back(station);
    legs.site_station_m.push_back(station_m);
    const double carry_m = nearest(scenario, planner, site, SiteKind::kBin, bins).second;
    legs.carry_min_m.push_back(carry_m);
    legs.approach_min_m.push_back(std::min(carry_m, station_m));
  }
  for (const Vec2 bin : bins) {
    const auto [station, station_m] = nearest(scenario, planner, bin, SiteKind::kStation, stations);
    legs.bin_station.push_back(station);
    legs.bin_station_m.push_back(station_m);
  }
  return legs;
}

// Best delivered quantity per unit of energy and per iteration of robots with parameters `p`
// over every site: the shortest carry and approach legs, each less the two arrival radii, at the
// robot's top speed.
struct DeliveryRates {
  double per_energy = 0.0;     // quantity per pct
  double per_iteration = 0.0;  // quantity per iteration
};

DeliveryRates delivery_rates(const Scenario& scenario, const SiteLegs& legs,
                             const RobotParamsDef& p, const std::vector<double>& quantity) {
  const ScenarioDef& def = scenario.def();
  const double speed_mps =
      std::min(robotarium_profile(def.robotarium_profile).max_linear_mps, p.max_speed_mps);
  const double radii_m = 2.0 * def.sites.arrival_radius_m;
  DeliveryRates best;
  for (std::size_t j = 0; j < quantity.size(); ++j) {
    if (!std::isfinite(legs.carry_min_m[j]) || !std::isfinite(legs.approach_min_m[j])) continue;
    const double carry_m = std::max(0.0, legs.carry_min_m[j] - radii_m);
    const double approach_m = std::max(0.0, legs.approach_min_m[j] - radii_m);
    const double energy_pct = travel_energy_pct(p, carry_m, speed_mps, def.dt_s, true) +
                              travel_energy_pct(p, approach_m, speed_mps, def.dt_s, false);
    const double iterations =
        std::max(travel_iterations(carry_m + approach_m, speed_mps, def.dt_s), 1.0);
    best.per_energy = std::max(best.per_energy, energy_pct > 0.0 ? quantity[j] / energy_pct : kInf);
    best.per_iteration = std::max(best.per_iteration, quantity[j] / iterations);
  }
  return best;
}

// Any policy's deliveries D (in `quantity` units) over T iterations satisfy, with C the
// robot-iterations spent charging (C <= stations * T):
//   D <= per_energy * (sum E_0 + gain * C)   (energy: batteries plus net station supply)
//   D <= per_iteration * (robots * T - C)     (time: a charging robot delivers nothing)
// plus one free approach leg per robot (its first trip starts anywhere). The bound is the best
// C; respawn delays cap each site's count. Heterogeneous teams take every robot's best rates.
DeliveryBound delivery_bound(const Scenario& scenario, const SiteLegs& legs,
                             const std::vector<const RobotParamsDef*>& kinds,
                             const std::vector<double>& quantity, std::int64_t iterations) {
  const ScenarioDef& def = scenario.def();
  const double n = static_cast<double>(scenario.robot_count());
  const double t_it = static_cast<double>(iterations);
  double e0_pct = 0.0, gain_pct = 0.0;
  for (std::size_t i = 0; i < scenario.robot_count(); ++i)
    e0_pct += scenario.robot(i).initial_energy_pct;
  DeliveryRates r;
  for (const RobotParamsDef* p : kinds) {
    gain_pct = std::max(gain_pct, p->charge_pct - p->static_drain_pct);
    const DeliveryRates k = delivery_rates(scenario, legs, *p, quantity);
    r.per_energy = std::max(r.per_energy, k.per_energy);
    r.per_iteration = std::max(r.per_iteration, k.per_iteration);
  }
  const double first_trips = n * *std::max_element(quantity.begin(), quantity.end());
  const double charge_cap_it = static_cast<double>(def.sites.stations.size()) * t_it;

  DeliveryBound out;
  out.from_energy = r.per_energy * (e0_pct + gain_pct * charge_cap_it) + first_trips;
  out.from_time = r.per_iteration * n * t_it + first_trips;
  out.binding = out.from_energy <= out.from_time ? "energy" : "time";
  // min(energy(C), time(C)) is largest where the two lines cross, clamped to the feasible C.
  const double denom = r.per_energy * gain_pct + r.per_iteration;
  double c_it = denom > 0.0 ? (r.per_iteration * n * t_it - r.per_energy * e0_pct) / denom : 0.0;
  if (!std::isfinite(c_it)) c_it = 0.0;
  c_it = std::clamp(c_it, 0.0, std::min(charge_cap_it, n * t_it));
  out.bound =
      std::min(r.per_energy * (e0_pct + gain_pct * c_it), r.per_iteration * (n * t_it - c_it)) +
      first_trips;

  double respawn_cap = 0.0;
  const double run_s = t_it * def.dt_s;
  for (std::size_t j = 0; j < quantity.size(); ++j) {
    const double respawn_s = def.sites.treasures[j].respawn_s;
    respawn_cap += respawn_s > 0.0 ? quantity[j] * (1.0 + std::floor(run_s / respawn_s)) : kInf;
  }
  out.bound = std::min(out.bound, respawn_cap);
  // Drains of zero make 0 * inf terms; the bound that is a number then holds alone.
  if (std::isnan(out.bound))
    out.bound = std::isnan(out.from_time) ? out.from_energy : out.from_time;
  return out;
}

RobotBudget robot_budget(const Scenario& scenario, const SiteLegs& legs, const RobotParamsDef& p,
                         double cruise_mps) {
  const ScenarioDef& def = scenario.def();
  const double dt_s = def.dt_s;
  RobotBudget b;
  b.idle_drain_pct_per_s = p.static_drain_pct / dt_s;
  b.moving_drain_pct_per_s = b.idle_drain_pct_per_s + p.move_drain_pct_per_m * cruise_mps;
  b.carrying_drain_pct_per_s = b.moving_drain_pct_per_s + p.carry_drain_pct / dt_s;
  b.charge_net_pct_per_s = (p.charge_pct - p.static_drain_pct) / dt_s;
  b.idle_station_share = p.charge_pct > 0.0 ? p.static_drain_pct / p.charge_pct
                                            : (p.static_drain_pct > 0.0 ? kInf : 0.0);
  auto pct = [&](double m, bool carrying) {
    return travel_energy_pct(p, m, cruise_mps, dt_s, carrying);
  };

  // One delivery per charge: the station nearest the site -> site -> its bin -> the station
  // nearest that bin, leaving E_min on return: the reserve against the slow-downs (controller,
  // barrier, queues) that cruise-speed predictions leave out.
  const double usable_pct = p.battery_capacity_pct - def.policy.min_energy_pct;
  b.cycle_energy_pct = kInf;
  b.cycle_s = kInf;
  b.working_station_share = kInf;
  for (std::size_t j = 0; j < legs.site_bin.size(); ++j) {
    const double back_m = legs.bin_station_m[legs.site_bin[j]];
    const double carry_pct = pct(legs.site_bin_m[j], true);
    const double energy_pct = pct(legs.site_station_m[j], false) + carry_pct + pct(back_m, false);
    if (!std::isfinite(energy_pct)) continue;
    const double cycle_s = (legs.site_station_m[j] + legs.site_bin_m[j] + back_m) / cruise_mps;
    if (energy_pct < b.cycle_energy_pct) {
      b.cycle_energy_pct = energy_pct;
      b.cycle_s = cycle_s;
      b.cycle_treasure = static_cast<std::int64_t>(j);
      b.cycle_station = static_cast<std::int64_t>(legs.site_station[j]);
    }
    // Working without pause: as many bin -> site -> bin rounds as one charge allows.
    if (energy_pct > usable_pct) continue;
    const double round_pct = pct(legs.site_bin_m[j], false) + carry_pct;
    const double rounds = round_pct > 0.0 ? std::floor((usable_pct - energy_pct) / round_pct) : 0.0;
    const double period_s = cycle_s + rounds * 2.0 * legs.site_bin_m[j] / cruise_mps;
    b.working_station_share =
        std::min(b.working_station_share,
                 station_share(energy_pct + rounds * round_pct, period_s, b.charge_net_pct_per_s));
  }
  b.cycle_fits_battery = b.cycle_energy_pct <= usable_pct;

  auto check_leg = [&](double m, std::string key) {
    const double e = pct(m, false);
    if (b.worst_station_leg_from.empty() || e > b.worst_station_leg_pct) {
      b.worst_station_leg_pct = e;
      b.worst_station_leg_from = std::move(key);
    }
  };
  for (std::size_t j = 0; j < legs.site_station_m.size(); ++j)
    check_leg(legs.site_station_m[j], fmt::format("sites.treasures[{}]", j));
  for (std::size_t k = 0; k < legs.bin_station_m.size(); ++k)
    check_leg(legs.bin_station_m[k], fmt::format("sites.bins[{}]", k));
  b.reaches_station_at_min_energy = b.worst_station_leg_pct <= def.policy.min_energy_pct;
  return b;
}

}  // namespace

EnergyBudget analyze_energy_budget(const Scenario& scenario, const PathPlanner& planner,
                                   std::int64_t iterations) {
  if (iterations < 0) iterations = scenario.def().iterations;
  const ScenarioDef& def = scenario.def();
  const SiteLegs legs = site_legs(scenario, planner);
  EnergyBudget out;
  out.stations = static_cast<std::int64_t>(def.sites.stations.size());
  // Robots with equal parameters and speed share one budget: a large team has few kinds.
  std::vector<const RobotParamsDef*> kinds;
  std::vector<RobotBudget> kind_budgets;
  std::vector<double> idle_shares, work_shares;
  bool all_cycles_fit = true;
  double max_charge_pct = 0.0;
  for (std::size_t i = 0; i < scenario.robot_count(); ++i) {
    const RobotParamsDef& p = scenario.robot(i);
    std::size_t k = 0;
    while (k < kinds.size() && !(*kinds[k] == p)) ++k;
    if (k == kinds.size()) {
      kinds.push_back(&p);
      kind_budgets.push_back(robot_budget(scenario, legs, p, cruise_speed_mps(scenario, i)));
    }
    const RobotBudget& b = kind_budgets[k];
    out.team_idle_drain_pct_per_s += b.idle_drain_pct_per_s;
    max_charge_pct = std::max(max_charge_pct, p.charge_pct);
    all_cycles_fit = all_cycles_fit && b.cycle_fits_battery;
    // A robot that cannot complete a cycle cannot work, whatever the stations give.
    idle_shares.push_back(b.cycle_fits_battery ? b.idle_station_share : kInf);
    work_shares.push_back(b.working_station_share);
    out.robots.push_back(b);
  }
  out.station_supply_pct_per_s = static_cast<double>(out.stations) * max_charge_pct / def.dt_s;
  const double capacity = static_cast<double>(out.stations);
  out.sustainable_robots = largest_team(idle_shares, capacity, true);
  out.full_work_robots = largest_team(work_shares, capacity, false);
  out.feasible =
      all_cycles_fit && out.sustainable_robots == static_cast<std::int64_t>(scenario.robot_count());

  std::vector<double> ones(def.sites.treasures.size(), 1.0), values;
  for (const TreasureDef& t : def.sites.treasures) values.push_back(t.value);
  out.treasure_bound = delivery_bound(scenario, legs, kinds, ones, iterations);
  out.value_bound = delivery_bound(scenario, legs, kinds, values, iterations);
  return out;
}

std::int64_t duty_robots(const EnergyBudget& budget) {
  const auto team = static_cast<std::int64_t>(budget.robots.size());
  const std::int64_t kept = std::min(team, budget.sustainable_robots);
  if (team == 0 || kept <= 0) return 0;
  double work = 0.0, idle = 0.0;
  for (const RobotBudget& r : budget.robots)
    work += r.working_station_share, idle += r.idle_station_share;
  work /= static_cast<double>(team);
  idle /= static_cast<double>(team);
  const auto stations = static_cast<double>(budget.stations);
  std::int64_t k = kept;
  while (k > 0 && static_cast<double>(k) * work + static_cast<double>(kept - k) * idle > stations)
    --k;
  return std::max<std::int64_t>(1, k);
}

}  // namespace endure
