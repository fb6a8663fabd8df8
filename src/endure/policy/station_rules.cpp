#include "endure/policy/station_rules.hpp"

#include <limits>

#include "endure/energy/energy.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {

StationId home_station(const Scenario& scenario, const PathPlanner& planner, std::size_t robot,
                       Vec2 position, double energy_pct, std::span<const std::int32_t> candidates,
                       StationId fallback, const std::function<bool(std::size_t)>& in_service,
                       const std::function<double(std::size_t)>& residents) {
  const ScenarioDef& def = scenario.def();
  const RobotParamsDef& params = scenario.robot(robot);
  const double speed = cruise_speed_mps(scenario, robot);
  StationId best = fallback;
  double best_score = std::numeric_limits<double>::infinity();
  for (const std::int32_t k : candidates) {
    const auto s = static_cast<std::size_t>(k);
    if (!in_service(s)) continue;
    const Vec2 pad = def.sites.stations[s].position_m;
    const double travel_pct =
        travel_energy_pct(params, planner.path_length_m(position, pad), speed, def.dt_s, false);
    if (travel_pct + def.policy.min_energy_pct > energy_pct) continue;
    const double score = residents(s) * kResidentCostPct + travel_pct;
    if (score < best_score) best_score = score, best = StationId{s};
  }
  return best;
}

}  // namespace endure
