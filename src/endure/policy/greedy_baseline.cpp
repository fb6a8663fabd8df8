#include "endure/policy/greedy_baseline.hpp"

#include <algorithm>
#include <numeric>

#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

GreedyBaseline::GreedyBaseline(const Scenario& scenario)
    : low_battery_pct_(scenario.def().policy.greedy_low_battery_pct),
      charge_target_pct_(scenario.def().policy.greedy_charge_target_pct) {}

void GreedyBaseline::decide(const PolicyView& view, std::vector<Command>& commands) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const auto path_m = [&](std::size_t i, Vec2 to) {
    return view.planner.path_length_m(r.pose[i].position(), to);
  };

  // Robots that need a charge: those already waiting in place, and available ones below the
  // threshold (the baseline checks the battery only when a robot becomes available).
  std::vector<std::size_t>& needs_charge = needs_charge_;
  std::vector<std::size_t>& available = available_;
  needs_charge.clear();
  available.clear();
  for (std::size_t i = 0; i < r.size(); ++i) {
    const bool waiting = r.state[i] == RobotState::kWaitForCharger && !r.task[i].station.valid();
    const bool idle = r.state[i] == RobotState::kIdle;
    if (waiting || (idle && r.energy_pct[i] < low_battery_pct_))
      needs_charge.push_back(i);
    else if (idle)
      available.push_back(i);
  }

  // Straight-line costs (no obstacles) let a grid find each robot's nearest site.
  // Returns the scratch's match list: each is read through before the next match.
  const auto match = [&](std::span<const std::size_t> robots, std::span<const std::size_t> sites,
                         auto site_position) -> const auto& {
    const auto cost = [&](std::size_t i, std::size_t s) { return path_m(i, site_position(s)); };
    if (view.planner.has_obstacles()) return greedy_match(robots, sites, cost, match_scratch_);
    return greedy_match_nearest(
        robots, sites, cost, [&](std::size_t i) { return r.pose[i].position(); }, site_position,
        match_scratch_);
  };
  const auto station_position = [&](std::size_t s) { return def.sites.stations[s].position_m; };
  const auto treasure_position = [&](std::size_t j) { return def.sites.treasures[j].position_m; };

  // The free stations only when someone needs one: finding them reads every robot's task.
  std::vector<std::size_t>& free_stations = free_stations_;
  free_stations.clear();
  if (!needs_charge.empty()) {
    const std::vector<std::uint8_t> station_free = endure::free_stations(view.world);
    for (std::size_t s = 0; s < station_free.size(); ++s)
      if (station_free[s]) free_stations.push_back(s);
  }
  for (const auto& [i, s] : match(needs_charge, free_stations, station_position)) {
    commands[i] = Command::charge(StationId{s}, charge_target_pct_);
  }
  for (std::size_t i : needs_charge)
    if (commands[i].kind == Command::Kind::kKeep && r.state[i] == RobotState::kIdle)
      commands[i] = Command::wait_for_station(charge_target_pct_);

  if (available.empty()) return;
  // The free sites, compacted without a branch on which are free (random in index order, so
  // mispredicted at swarm sizes): every site is written, the count advances for free ones.
  std::vector<std::size_t>& free_treasures = free_treasures_;
  const std::vector<std::uint8_t> claimed = claimed_treasures(view.world);
  free_treasures.resize(def.sites.treasures.size());
  std::size_t free_count = 0;
  for (std::size_t j = 0; j < def.sites.treasures.size(); ++j) {
    free_treasures[free_count] = j;
    free_count += view.world.treasures[j].available & (claimed[j] == 0) ? 1 : 0;
  }
  free_treasures.resize(free_count);
  for (const auto& [i, j] : match(available, free_treasures, treasure_position)) {
    commands[i] = Command::fetch(TreasureId{j});
  }
}

}  // namespace endure
