// Template body of greedy_match (greedy_baseline.hpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "endure/core/spatial_grid.hpp"
#include "endure/core/vec2.hpp"

namespace endure {

// The rounds of greedy_match. `pick.begin_round(sites)` is called when the site list changes;
// `pick(robot, sites)` returns (index into sites, cost) of the robot's nearest site, ties to the
// lower site id, with cost infinity when none is reachable.
template <class Pick>
std::vector<std::pair<std::size_t, std::size_t>> greedy_rounds(std::vector<std::size_t> robots,
                                                               std::vector<std::size_t> sites,
                                                               Pick& pick) {
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  while (!robots.empty() && !sites.empty()) {
    pick.begin_round(sites);
    // Each robot's nearest site, then per site its closest picker (ties: lower robot index).
    std::vector<std::size_t> winner(sites.size(), robots.size());
    std::vector<double> winner_cost(sites.size(), kNone);
    for (std::size_t a = 0; a < robots.size(); ++a) {
      const auto [b, c] = pick(robots[a], sites);
      if (!(c < kNone)) continue;
      if (c < winner_cost[b] ||
          (c == winner_cost[b] && winner[b] < robots.size() && robots[a] < robots[winner[b]]))
        winner[b] = a, winner_cost[b] = c;
    }
    std::vector<std::uint8_t> robot_done(robots.size(), 0), site_done(sites.size(), 0);
    for (std::size_t b = 0; b < sites.size(); ++b) {
      if (winner[b] == robots.size()) continue;
      matches.emplace_back(robots[winner[b]], sites[b]);
      robot_done[winner[b]] = 1;
      site_done[b] = 1;
    }
    std::vector<std::size_t> next_robots, next_sites;
    for (std::size_t a = 0; a < robots.size(); ++a)
      if (!robot_done[a]) next_robots.push_back(robots[a]);
    for (std::size_t b = 0; b < sites.size(); ++b)
      if (!site_done[b]) next_sites.push_back(sites[b]);
    if (next_robots.size() == robots.size()) break;  // nothing reachable (all costs infinite)
    robots = std::move(next_robots);
    sites = std::move(next_sites);
  }
  return matches;
}

template <class Cost>
std::vector<std::pair<std::size_t, std::size_t>> greedy_match(std::vector<std::size_t> robots,
                                                              std::vector<std::size_t> sites,
                                                              Cost cost) {
  struct ScanPick {
    Cost& cost;
    void begin_round(const std::vector<std::size_t>&) {}
    std::pair<std::size_t, double> operator()(std::size_t robot,
                                              const std::vector<std::size_t>& sites) {
      std::size_t pick = 0;
      double pick_cost = std::numeric_limits<double>::infinity();
      for (std::size_t b = 0; b < sites.size(); ++b) {
        const double c = cost(robot, sites[b]);
        if (c < pick_cost || (c == pick_cost && sites[b] < sites[pick])) {
          pick = b;
          pick_cost = c;
        }
      }
      return {pick, pick_cost};
    }
  } pick{cost};
  return greedy_rounds(std::move(robots), std::move(sites), pick);
}

template <class Cost, class RobotPosition, class SitePosition>
std::vector<std::pair<std::size_t, std::size_t>> greedy_match_nearest(
    std::vector<std::size_t> robots, std::vector<std::size_t> sites, Cost cost,
    RobotPosition robot_position, SitePosition site_position) {
  struct GridPick {
    Cost& cost;
    RobotPosition& robot_position;
    SitePosition& site_position;
    SpatialGrid grid{1.0};
    std::vector<Vec2> points;
    void begin_round(const std::vector<std::size_t>& sites) {
      points.clear();
      for (const std::size_t s : sites) points.push_back(site_position(s));
      grid.build(points);
    }
    std::pair<std::size_t, double> operator()(std::size_t robot,
                                              const std::vector<std::size_t>& sites) {
      const Vec2 p = robot_position(robot);
      // The nearest by the grid, then every site as near (ties), decided by `cost` itself.
      const double reach_m = distance(p, points[grid.nearest(p)]) * (1.0 + 1e-9) + 1e-12;
      std::size_t pick = sites.size();
      double pick_cost = std::numeric_limits<double>::infinity();
      grid.for_each_neighbor(p, reach_m, [&](std::size_t b) {
        const double c = cost(robot, sites[b]);
        if (pick == sites.size() || c < pick_cost || (c == pick_cost && sites[b] < sites[pick])) {
          pick = b;
          pick_cost = c;
        }
      });
      return {pick, pick_cost};
    }
  } pick{cost, robot_position, site_position, SpatialGrid{1.0}, {}};
  return greedy_rounds(std::move(robots), std::move(sites), pick);
}

}  // namespace endure
