// The greedy baseline of the paper (Section 3; paper-spec.md "The greedy baseline"):
// centralised and value-blind. Each available robot is given the nearest free treasure, the
// closest robot keeping a contested one; below 30% a robot goes to the nearest free station,
// or waits in place until one frees, and charges to 60%.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "endure/core/spatial_grid.hpp"
#include "endure/core/vec2.hpp"
#include "endure/policy/policy.hpp"

namespace endure {

/// The buffers a greedy matching reuses from call to call, so that a policy matching every
/// iteration allocates nothing once they have grown. (Allocated afresh, the 80 kB buffers of a
/// 10 000-robot match were returned to the system when freed and faulted back in every
/// iteration: a third of the step's time.)
struct GreedyMatchScratch {
  std::vector<std::size_t> robots, sites, next_robots, next_sites, winner;
  std::vector<double> winner_cost;
  std::vector<std::uint8_t> robot_done, site_done;
  std::vector<Vec2> points;  // site positions of the round, for the grid
  SpatialGrid grid{1.0};
  std::vector<std::pair<std::size_t, std::size_t>> matches;
};

class GreedyBaseline final : public WholeWorldPolicy {
 public:
  explicit GreedyBaseline(const Scenario& scenario);
  std::string_view name() const override { return "greedy"; }
  void decide(const PolicyView& view, std::vector<Command>& commands) override;

 private:
  // With at most one available robot per this many free sites (no obstacles), the sites are
  // matched by match_few_to_nearest_sites(); otherwise by greedy_match_nearest().
  static constexpr std::size_t kFewRobotsPerFreeSite = 16;
  // Gives the few available robots their nearest free sites (`free`: one flag per site, cleared
  // when a site is taken), in O(robots) per round.
  void match_few_to_nearest_sites(const PolicyView& view, std::span<const std::size_t> available,
                                  std::vector<std::uint8_t>& free, std::size_t free_count,
                                  std::vector<Command>& commands);

  struct Pick {
    std::size_t site;
    double cost;
    std::size_t robot;
  };
  double low_battery_pct_;
  double charge_target_pct_;
  // Per-iteration buffers, kept to avoid allocation in decide().
  std::vector<std::size_t> free_stations_, needs_charge_, available_, free_treasures_, robots_left_;
  std::vector<std::uint8_t> free_sites_;
  std::vector<std::int32_t> near_sites_;
  std::vector<Pick> picks_;
  GreedyMatchScratch match_scratch_;
};

/// One greedy matching round set (paper Section 3): every robot in `robots` picks its nearest
/// site in `sites` by `cost(robot, site)`; where several pick the same site the cheapest keeps
/// it (ties: lower robot index); repeat until robots or sites run out. Returns (robot, site)
/// pairs in assignment order (in scratch.matches, valid until its next use). Shared by the
/// baseline's treasure and station choices.
template <class Cost>
const std::vector<std::pair<std::size_t, std::size_t>>& greedy_match(
    std::span<const std::size_t> robots, std::span<const std::size_t> sites, Cost cost,
    GreedyMatchScratch& scratch);
/// The same with buffers of its own.
template <class Cost>
std::vector<std::pair<std::size_t, std::size_t>> greedy_match(std::vector<std::size_t> robots,
                                                              std::vector<std::size_t> sites,
                                                              Cost cost);

/// greedy_match() when the cost is the straight-line distance between `robot_position(robot)`
/// and `site_position(site)` (no obstacles): each robot's nearest site comes from a grid over the
/// sites instead of a scan, so a round costs O(robots + sites). Same result, ties included.
template <class Cost, class RobotPosition, class SitePosition>
const std::vector<std::pair<std::size_t, std::size_t>>& greedy_match_nearest(
    std::span<const std::size_t> robots, std::span<const std::size_t> sites, Cost cost,
    RobotPosition robot_position, SitePosition site_position, GreedyMatchScratch& scratch);
/// The same with buffers of its own.
template <class Cost, class RobotPosition, class SitePosition>
std::vector<std::pair<std::size_t, std::size_t>> greedy_match_nearest(
    std::vector<std::size_t> robots, std::vector<std::size_t> sites, Cost cost,
    RobotPosition robot_position, SitePosition site_position);

}  // namespace endure

#include "endure/policy/greedy_match.inl"
