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
const std::vector<std::pair<std::size_t, std::size_t>>& greedy_rounds(
    std::span<const std::size_t> robot_list, std::span<const std::size_t> site_list, Pick& pick,
    GreedyMatchScratch& s) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<std::size_t>& robots = s.robots;
  std::vector<std::size_t>& sites = s.sites;
  robots.assign(robot_list.begin(), robot_list.end());
  sites.assign(site_list.begin(), site_list.end());
  s.matches.clear();
  while (!robots.empty() && !sites.empty()) {
    pick.begin_round(sites);
    // Each robot's nearest site, then per site its closest picker (ties: lower robot index).
    s.winner.assign(sites.size(), robots.size());
    s.winner_cost.assign(sites.size(), kNone);
    for (std::size_t a = 0; a < robots.size(); ++a) {
      const auto [b, c] = pick(robots[a], sites);
      if (!(c < kNone)) continue;
      if (c < s.winner_cost[b] ||
          (c == s.winner_cost[b] && s.winner[b] < robots.size() && robots[a] < robots[s.winner[b]]))
        s.winner[b] = a, s.winner_cost[b] = c;
    }
    s.robot_done.assign(robots.size(), 0);
    s.site_done.assign(sites.size(), 0);
    for (std::size_t b = 0; b < sites.size(); ++b) {
      if (s.winner[b] == robots.size()) continue;
      s.matches.emplace_back(robots[s.winner[b]], sites[b]);
      s.robot_done[s.winner[b]] = 1;
      s.site_done[b] = 1;
    }
    s.next_robots.clear();
    s.next_sites.clear();
    for (std::size_t a = 0; a < robots.size(); ++a)
      if (!s.robot_done[a]) s.next_robots.push_back(robots[a]);
    for (std::size_t b = 0; b < sites.size(); ++b)
      if (!s.site_done[b]) s.next_sites.push_back(sites[b]);
    if (s.next_robots.size() == robots.size()) break;  // nothing reachable (all costs infinite)
    robots.swap(s.next_robots);
    sites.swap(s.next_sites);
  }
  return s.matches;
}

template <class Cost>
const std::vector<std::pair<std::size_t, std::size_t>>& greedy_match(
    std::span<const std::size_t> robots, std::span<const std::size_t> sites, Cost cost,
    GreedyMatchScratch& scratch) {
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
  return greedy_rounds(robots, sites, pick, scratch);
}

template <class Cost>
std::vector<std::pair<std::size_t, std::size_t>> greedy_match(std::vector<std::size_t> robots,
                                                              std::vector<std::size_t> sites,
                                                              Cost cost) {
  GreedyMatchScratch scratch;
  return greedy_match(std::span<const std::size_t>(robots), std::span<const std::size_t>(sites),
                      cost, scratch);
}

template <class Cost, class RobotPosition, class SitePosition>
const std::vector<std::pair<std::size_t, std::size_t>>& greedy_match_nearest(
    std::span<const std::size_t> robots, std::span<const std::size_t> sites, Cost cost,
    RobotPosition robot_position, SitePosition site_position, GreedyMatchScratch& scratch) {
  struct GridPick {
    Cost& cost;
    RobotPosition& robot_position;
    SitePosition& site_position;
    SpatialGrid& grid;
    std::vector<Vec2>& points;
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
  } pick{cost, robot_position, site_position, scratch.grid, scratch.points};
  return greedy_rounds(robots, sites, pick, scratch);
}

template <class Cost, class RobotPosition, class SitePosition>
std::vector<std::pair<std::size_t, std::size_t>> greedy_match_nearest(
    std::vector<std::size_t> robots, std::vector<std::size_t> sites, Cost cost,
    RobotPosition robot_position, SitePosition site_position) {
  GreedyMatchScratch scratch;
  return greedy_match_nearest(std::span<const std::size_t>(robots),
                              std::span<const std::size_t>(sites), cost, robot_position,
                              site_position, scratch);
}

}  // namespace endure
