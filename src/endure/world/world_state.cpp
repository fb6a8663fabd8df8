#include "endure/world/world_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "endure/core/errors.hpp"
#include "endure/core/geometry.hpp"
#include "endure/core/rng.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {

std::string_view to_string(RobotState state) {
  static constexpr std::array<std::string_view, kRobotStateCount> kNames{
      "idle",     "go_to_treasure",    "go_to_bin",    "go_to_charger", "wait_for_charger",
      "charging", "escaping_deadlock", "reconnecting", "dead"};
  return kNames[static_cast<std::size_t>(state)];
}

void RobotColumns::resize(std::size_t n) {
  pose.resize(n);
  energy_pct.resize(n);
  state.resize(n, RobotState::kIdle);
  task.resize(n);
  carrying.resize(n);
  carried_value.resize(n, 0.0);
  bin.resize(n);
  escape_until_iteration.resize(n, 0);
  escape_goal_m.resize(n);
  detour.resize(n, Detour::kNone);
  detour_goal_m.resize(n);
  alive.resize(n, 1);
}

namespace {

bool inside_obstacle(Vec2 p, const ObstaclesDef& obstacles, double margin_m) {
  for (const auto& disc : obstacles.discs)
    if (distance(p, disc.center_m) < disc.radius_m + margin_m) return true;
  for (const auto& polygon : obstacles.polygons)
    if (distance_to_polygon(p, polygon.vertices_m) < margin_m) return true;
  return false;
}

// The robots placed so far, in square cells of the spacing, so a candidate is compared with the
// robots near it only: the same answer as comparing it with every robot, in O(1) per candidate.
class PlacedRobots {
 public:
  explicit PlacedRobots(double spacing_m) : spacing_m_(spacing_m) {}

  /// True if every placed robot is at least the spacing from p (always, for a spacing of 0).
  bool clear_of_all(Vec2 p, const std::vector<Pose>& poses) const {
    if (!(spacing_m_ > 0.0)) return true;
    const std::int64_t cx = cell(p.x);
    const std::int64_t cy = cell(p.y);
    // Two cells either way: a pair closer than the spacing is at most one cell apart, plus one
    // for the rounding of the division.
    for (std::int64_t y = cy - 2; y <= cy + 2; ++y)
      for (std::int64_t x = cx - 2; x <= cx + 2; ++x) {
        const auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (const std::size_t k : it->second)
          if (norm_sq(poses[k].position() - p) < spacing_m_ * spacing_m_) return false;
      }
    return true;
  }

  void add(Vec2 p, std::size_t k) {
    if (spacing_m_ > 0.0) cells_[key(cell(p.x), cell(p.y))].push_back(k);
  }

 private:
  std::int64_t cell(double v) const {
    return static_cast<std::int64_t>(std::floor(v / spacing_m_));
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ static_cast<std::uint64_t>(y & 0xffffffff);
  }

  double spacing_m_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

// Rejection sampling as the Robotarium's generate_initial_conditions does (robotarium-model.md §9),
// inside the arena shrunk like its default 2.5 x 1.5 box in the 3.2 x 2 arena, and clear of
// obstacles. Headings uniform in [-pi, pi). With placement tiles, each tile's robots are drawn
// inside the tile, shrunk the same way (by at most a quarter of its side).
std::vector<Pose> random_initial_poses(const Scenario& scenario, std::uint64_t seed) {
  const ScenarioDef& def = scenario.def();
  const std::size_t n = scenario.robot_count();
  const bool tiled = def.robots.placement_tiles_x > 0;
  const std::int64_t cols = tiled ? def.robots.placement_tiles_x : 1;
  const std::int64_t rows = tiled ? def.robots.placement_tiles_y : 1;
  const auto tiles = static_cast<std::size_t>(cols * rows);
  const double tile_w = (def.arena.x_max_m - def.arena.x_min_m) / static_cast<double>(cols);
  const double tile_h = (def.arena.y_max_m - def.arena.y_min_m) / static_cast<double>(rows);
  const double margin_x = tiled ? std::min(0.35, tile_w / 4.0) : 0.35;
  const double margin_y = tiled ? std::min(0.25, tile_h / 4.0) : 0.25;
  const double spacing = def.robots.min_spacing_m;
  const double clearance = def.obstacles.clearance_m + 0.055;
  Rng rng(seed, RngPurpose::kInitialPoses);
  std::vector<Pose> poses;
  poses.reserve(n);
  PlacedRobots placed(spacing);
  for (std::size_t t = 0; t < tiles; ++t) {
    const std::size_t end = (t + 1) * n / tiles;  // tile t gets robots t n / tiles .. end - 1
    const double x0 =
        def.arena.x_min_m + tile_w * static_cast<double>(static_cast<std::int64_t>(t) % cols);
    const double y0 =
        def.arena.y_min_m + tile_h * static_cast<double>(static_cast<std::int64_t>(t) / cols);
    // Untiled, the arena's own upper bounds (not x_min + width, which may round differently), so
    // the draw is the one from before tiles existed.
    const double x_lo = x0 + margin_x, x_hi = (tiled ? x0 + tile_w : def.arena.x_max_m) - margin_x;
    const double y_lo = y0 + margin_y, y_hi = (tiled ? y0 + tile_h : def.arena.y_max_m) - margin_y;
    const std::size_t max_candidates = 1000 + 1000 * (end - poses.size());
    for (std::size_t tries = 0; poses.size() < end && tries < max_candidates; ++tries) {
      const Vec2 p{rng.uniform(x_lo, x_hi), rng.uniform(y_lo, y_hi)};
      if (inside_obstacle(p, def.obstacles, clearance)) continue;
      if (!placed.clear_of_all(p, poses)) continue;
      placed.add(p, poses.size());
      poses.push_back({p.x, p.y, 0.0});
    }
    if (poses.size() < end)
      throw InputError(scenario.file(), "robots.count",
                       fmt::format("cannot place {} robots at least {} m apart and clear of the "
                                   "obstacles in the arena{}; lower robots.min_spacing_m or give "
                                   "robots.initial_poses",
                                   n, spacing, tiled ? "'s placement tiles" : ""));
  }
  for (auto& pose : poses) pose.theta = rng.uniform(-kPi, kPi);
  return poses;
}

}  // namespace

WorldState make_world(const Scenario& scenario, std::uint64_t seed) {
  const ScenarioDef& def = scenario.def();
  WorldState world;
  const std::size_t n = scenario.robot_count();
  world.robots.resize(n);
  world.robots.pose = def.robots.initial_poses.empty() ? random_initial_poses(scenario, seed)
                                                       : def.robots.initial_poses;
  for (std::size_t i = 0; i < n; ++i)
    world.robots.energy_pct[i] = scenario.robot(i).initial_energy_pct;
  world.treasures.resize(def.sites.treasures.size());
  world.stations.resize(def.sites.stations.size());
  return world;
}

std::vector<RobotId> claimants_of(const WorldState& world, TreasureId j) {
  std::vector<RobotId> out;
  const RobotColumns& r = world.robots;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r.task[i].kind == Task::Kind::kTreasure && r.task[i].treasure == j &&
        !r.carrying[i].valid())
      out.push_back(RobotId{i});
  return out;
}

std::vector<std::uint8_t> free_stations(const WorldState& world) {
  std::vector<std::uint8_t> free(world.stations.size(), 0);
  for (std::size_t s = 0; s < world.stations.size(); ++s) {
    const StationState& station = world.stations[s];
    free[s] = station.in_service && !station.occupant.valid() && station.queue.empty() ? 1 : 0;
  }
  const RobotColumns& r = world.robots;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r.task[i].kind == Task::Kind::kCharge && r.task[i].station.valid())
      free[r.task[i].station.index()] = 0;
  return free;
}

std::vector<std::uint8_t> claimed_treasures(const WorldState& world) {
  std::vector<std::uint8_t> claimed(world.treasures.size(), 0);
  if (claimed.empty()) return claimed;  // no site: nobody claims, and there is no site 0
  // Local spans: a byte store may alias anything, so through `world` every column would be
  // reloaded after each one. Every robot stores (a 0 to site 0 when it claims nothing): which
  // robots claim is random in index order, and a branch on it mispredicts at swarm sizes.
  const std::span<const Task> task = world.robots.task;
  const std::span<const TreasureId> carrying = world.robots.carrying;
  std::uint8_t* const out = claimed.data();
  for (std::size_t i = 0; i < task.size(); ++i) {
    const unsigned claims = unsigned{task[i].kind == Task::Kind::kTreasure} &
                            unsigned{task[i].treasure.valid()} & unsigned{!carrying[i].valid()};
    out[claims ? task[i].treasure.index() : 0] |= static_cast<std::uint8_t>(claims);
  }
  return claimed;
}

}  // namespace endure
