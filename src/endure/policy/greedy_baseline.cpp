#include "endure/policy/greedy_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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
  const std::vector<std::uint8_t> claimed = claimed_treasures(view.world);
  std::vector<std::uint8_t>& free = free_sites_;
  free.resize(def.sites.treasures.size());
  std::size_t free_count = 0;
  // Written without a branch on which sites are free (random in index order, so mispredicted at
  // swarm sizes).
  for (std::size_t j = 0; j < free.size(); ++j) {
    free[j] =
        (unsigned{view.world.treasures[j].available} & unsigned{claimed[j] == 0}) != 0 ? 1 : 0;
    free_count += free[j];
  }
  if (!view.planner.has_obstacles() && available.size() * kFewRobotsPerFreeSite <= free_count) {
    match_few_to_nearest_sites(view, available, free, free_count, commands);
    return;
  }
  std::vector<std::size_t>& free_treasures = free_treasures_;
  free_treasures.resize(free.size());
  std::size_t listed = 0;
  for (std::size_t j = 0; j < free.size(); ++j) {
    free_treasures[listed] = j;
    listed += free[j];
  }
  free_treasures.resize(listed);
  for (const auto& [i, j] : match(available, free_treasures, treasure_position)) {
    commands[i] = Command::fetch(TreasureId{j});
  }
}

void GreedyBaseline::match_few_to_nearest_sites(const PolicyView& view,
                                                std::span<const std::size_t> available,
                                                std::vector<std::uint8_t>& free,
                                                std::size_t free_count,
                                                std::vector<Command>& commands) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const auto site_position = [&](std::int32_t j) {
    return def.sites.treasures[static_cast<std::size_t>(j)].position_m;
  };
  // greedy_match_nearest()'s rounds, each robot's nearest free site found from the scenario's
  // grid over all sites, so a round costs O(robots) instead of O(free sites). The picks are the
  // same: the nearest free site sets the reach, within it the cheapest wins (ties: the lower
  // site), by the same squared-distance test; per site the cheapest picker keeps it (ties: the
  // lower robot); matches are made by ascending site in each round. Free sites stay dense (at
  // least kFewRobotsPerFreeSite - 1 of every kFewRobotsPerFreeSite remain), so the searches
  // stay short.
  std::vector<std::size_t>& robots = robots_left_;
  robots.assign(available.begin(), available.end());
  std::vector<std::int32_t>& near = near_sites_;
  while (!robots.empty() && free_count > 0) {
    picks_.clear();
    for (const std::size_t i : robots) {
      const Vec2 p = r.pose[i].position();
      // Every site within the radius is listed, so once a free one is among them the nearest
      // of them is the nearest of all.
      double nearest_sq = -1.0;
      for (double radius_m = 1.0; nearest_sq < 0.0; radius_m *= 2.0) {
        view.scenario.treasures_within(p, radius_m, near);
        for (const std::int32_t j : near) {
          const double d_sq = norm_sq(p - site_position(j));
          if (free[static_cast<std::size_t>(j)] && (nearest_sq < 0.0 || d_sq < nearest_sq))
            nearest_sq = d_sq;
        }
      }
      view.scenario.treasures_within(p, std::sqrt(nearest_sq) * (1.0 + 1e-9) + 1e-12, near);
      Pick pick{0, std::numeric_limits<double>::infinity(), i};
      for (const std::int32_t j : near) {  // ascending, so of equal costs the lower site stays
        if (!free[static_cast<std::size_t>(j)]) continue;
        const double c = view.planner.path_length_m(p, site_position(j));
        if (c < pick.cost) pick = Pick{static_cast<std::size_t>(j), c, i};
      }
      picks_.push_back(pick);
    }
    std::sort(picks_.begin(), picks_.end(), [](const Pick& a, const Pick& b) {
      if (a.site != b.site) return a.site < b.site;
      return a.cost != b.cost ? a.cost < b.cost : a.robot < b.robot;
    });
    for (std::size_t k = 0; k < picks_.size(); ++k) {
      if (k > 0 && picks_[k].site == picks_[k - 1].site) continue;  // the site's winner is first
      commands[picks_[k].robot] = Command::fetch(TreasureId{picks_[k].site});
      free[picks_[k].site] = 0;
      --free_count;
    }
    // The robots left (still without a command), in index order.
    std::size_t kept = 0;
    for (const std::size_t i : robots)
      if (commands[i].kind == Command::Kind::kKeep) robots[kept++] = i;
    robots.resize(kept);
  }
}

}  // namespace endure
