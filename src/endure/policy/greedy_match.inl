// Template body of greedy_match (greedy_baseline.hpp).
#pragma once

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

namespace endure {

template <class Cost>
std::vector<std::pair<std::size_t, std::size_t>> greedy_match(std::vector<std::size_t> robots,
                                                              std::vector<std::size_t> sites,
                                                              Cost cost) {
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  while (!robots.empty() && !sites.empty()) {
    // Each robot's nearest site (ties: lower site index), then per site its closest picker.
    std::vector<std::size_t> winner(sites.size(), robots.size());
    std::vector<double> winner_cost(sites.size(), kNone);
    for (std::size_t a = 0; a < robots.size(); ++a) {
      std::size_t pick = 0;
      double pick_cost = kNone;
      for (std::size_t b = 0; b < sites.size(); ++b) {
        const double c = cost(robots[a], sites[b]);
        if (c < pick_cost || (c == pick_cost && sites[b] < sites[pick])) {
          pick = b;
          pick_cost = c;
        }
      }
      if (pick_cost < winner_cost[pick] ||
          (pick_cost == winner_cost[pick] && winner[pick] < robots.size() &&
           robots[a] < robots[winner[pick]]))
        winner[pick] = a, winner_cost[pick] = pick_cost;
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

}  // namespace endure
