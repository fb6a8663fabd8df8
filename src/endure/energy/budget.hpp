// The energy budget of a scenario (`endure analyze`): what each robot drains and the stations
// supply, the cheapest delivery cycle, whether the team can be kept alive while it works, and
// upper bounds on what any policy can deliver. docs/energy-budget.md derives every formula.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace endure {

class Scenario;
class PathPlanner;

/// One robot's side of the budget. Rates are at cruise speed (cruise_speed_mps()), in percent
/// of a battery per second.
struct RobotBudget {
  double idle_drain_pct_per_s = 0.0;      ///< alpha / dt
  double moving_drain_pct_per_s = 0.0;    ///< (alpha + beta v dt) / dt
  double carrying_drain_pct_per_s = 0.0;  ///< (alpha + beta v dt + gamma) / dt
  double charge_net_pct_per_s = 0.0;      ///< (delta - alpha) / dt, while on a station
  /// Cheapest delivery cycle from a full charge: station -> treasure site -> its bin -> nearest
  /// station, by planned path length at cruise speed; -1 / infinity when no site is reachable.
  std::int64_t cycle_treasure = -1;
  std::int64_t cycle_station = -1;
  double cycle_energy_pct = 0.0;
  double cycle_s = 0.0;
  bool cycle_fits_battery = false;  ///< cycle_energy_pct <= battery capacity - E_min
  /// Share of one station's time this robot needs when it works without pause (as many
  /// bin -> site -> bin rounds per charge as the battery less E_min allows; charge time over
  /// charge time plus time away) and when it idles (alpha / delta).
  double working_station_share = 0.0;
  double idle_station_share = 0.0;
  /// The site or bin farthest, in energy, from its nearest station ("sites.bins[2]"), and
  /// whether a robot at E_min (policy.min_energy_pct) there can still reach one.
  std::string worst_station_leg_from;
  double worst_station_leg_pct = 0.0;
  bool reaches_station_at_min_energy = false;
};

/// Upper bound on what any policy can deliver in the run: `bound` is the coupled one, the two
/// others ignore each other's limit. `binding` names the smaller of the two ("energy", "time").
struct DeliveryBound {
  double bound = 0.0;
  double from_energy = 0.0;  ///< every battery and station joule spent on deliveries
  double from_time = 0.0;    ///< every robot-second spent delivering, none charging
  std::string binding;
};

struct EnergyBudget {
  std::vector<RobotBudget> robots;
  std::int64_t stations = 0;
  double station_supply_pct_per_s = 0.0;  ///< all stations together, gross delta / dt each
  double team_idle_drain_pct_per_s = 0.0;
  /// The team can be kept alive in steady state while it works: its idle station shares sum
  /// below the station count and every robot's cheapest cycle fits its battery.
  bool feasible = false;
  /// Largest team (robots taken by ascending idle share) that feasible would accept.
  std::int64_t sustainable_robots = 0;
  /// Largest team that can work without pause, each robot on its cheapest cycle.
  std::int64_t full_work_robots = 0;
  DeliveryBound treasure_bound;  ///< treasures delivered
  DeliveryBound value_bound;     ///< treasure value delivered
};

/// The budget of `scenario` over a run of `iterations` (-1: scenario.def().iterations).
EnergyBudget analyze_energy_budget(const Scenario& scenario, const PathPlanner& planner,
                                   std::int64_t iterations = -1);

/// How many robots may work at once so that the stations keep the team alive: the largest k
/// (at most the sustainable team) such that k working robots and the rest of the sustainable
/// team idling need no more than the stations' time, by the team's mean working and idle
/// station shares (EnergyBudget). The whole team when it is feasible with everyone working.
std::int64_t duty_robots(const EnergyBudget& budget);

}  // namespace endure
