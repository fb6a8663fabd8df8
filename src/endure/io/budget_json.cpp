#include "endure/io/budget_json.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace endure {

namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json bound_json(const DeliveryBound& b) {
  return {{"bound", number(b.bound)},
          {"from_energy", number(b.from_energy)},
          {"from_time", number(b.from_time)},
          {"binding", b.binding}};
}

}  // namespace

std::string energy_budget_to_json(const EnergyBudget& budget, int indent) {
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotBudget& r : budget.robots) {
    robots.push_back({{"idle_drain_pct_per_s", number(r.idle_drain_pct_per_s)},
                      {"moving_drain_pct_per_s", number(r.moving_drain_pct_per_s)},
                      {"carrying_drain_pct_per_s", number(r.carrying_drain_pct_per_s)},
                      {"charge_net_pct_per_s", number(r.charge_net_pct_per_s)},
                      {"cycle_treasure", r.cycle_treasure},
                      {"cycle_station", r.cycle_station},
                      {"cycle_energy_pct", number(r.cycle_energy_pct)},
                      {"cycle_s", number(r.cycle_s)},
                      {"cycle_fits_battery", r.cycle_fits_battery},
                      {"working_station_share", number(r.working_station_share)},
                      {"idle_station_share", number(r.idle_station_share)},
                      {"worst_station_leg_from", r.worst_station_leg_from},
                      {"worst_station_leg_pct", number(r.worst_station_leg_pct)},
                      {"reaches_station_at_min_energy", r.reaches_station_at_min_energy}});
  }
  const nlohmann::json j = {{"feasible", budget.feasible},
                            {"robots", budget.robots.size()},
                            {"sustainable_robots", budget.sustainable_robots},
                            {"full_work_robots", budget.full_work_robots},
                            {"stations", budget.stations},
                            {"station_supply_pct_per_s", number(budget.station_supply_pct_per_s)},
                            {"team_idle_drain_pct_per_s", number(budget.team_idle_drain_pct_per_s)},
                            {"treasure_bound", bound_json(budget.treasure_bound)},
                            {"value_bound", bound_json(budget.value_bound)},
                            {"per_robot", robots}};
  return j.dump(indent) + "\n";
}

}  // namespace endure
