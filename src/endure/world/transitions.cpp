#include "endure/world/transitions.hpp"

#include <algorithm>
#include <cmath>

#include "endure/core/assert.hpp"
#include "endure/core/geometry.hpp"
#include "endure/scenario/scenario.hpp"

namespace endure {

namespace {

// The pad goes to the waiting robot with the least energy (ties: the first to arrive): the one
// that can least afford to wait.
void promote_queue(WorldState& world, StationId s) {
  StationState& station = world.stations[s.index()];
  if (station.occupant.valid() || station.queue.empty()) return;
  auto next = station.queue.begin();
  for (auto it = station.queue.begin(); it != station.queue.end(); ++it)
    if (world.robots.energy_pct[it->index()] < world.robots.energy_pct[next->index()]) next = it;
  station.occupant = *next;
  station.occupant_charging = false;
  station.queue.erase(next);
  refresh_state(world, station.occupant.index());
}

// Removes robot i from whatever station it charges at or queues at, and calls the next robot.
void leave_station(WorldState& world, std::size_t i) {
  const Task& task = world.robots.task[i];
  if (task.kind != Task::Kind::kCharge || !task.station.valid()) return;
  const StationId s = task.station;
  StationState& station = world.stations[s.index()];
  const RobotId id{i};
  if (station.occupant == id) {
    station.occupant = RobotId{};
    station.occupant_charging = false;
  }
  std::erase(station.queue, id);
  world.robots.task[i] = Task{};
  promote_queue(world, s);
}

std::int64_t queue_index(const StationState& station, RobotId id) {
  const auto it = std::find(station.queue.begin(), station.queue.end(), id);
  return it == station.queue.end() ? -1 : static_cast<std::int64_t>(it - station.queue.begin());
}

}  // namespace

namespace {
// Spots on an arc around a station, inside the quadrant that faces away from the two nearest
// walls, so each robot drives to the pad along its own radius and no spot lies on another's
// way in. Waiting slots and parking spots alternate in angle.
Vec2 arc_candidate(const Scenario& scenario, StationId s, std::size_t k, double radius_m,
                   double first_deg) {
  const ScenarioDef& def = scenario.def();
  const ArenaDef& a = def.arena;
  const Vec2 station = def.sites.stations[s.index()].position_m;
  const double sx = station.x <= 0.5 * (a.x_min_m + a.x_max_m) ? 1.0 : -1.0;  // toward the centre
  const double sy = station.y <= 0.5 * (a.y_min_m + a.y_max_m) ? 1.0 : -1.0;
  // Angle measured from the horizontal toward the centre, turning toward the vertical.
  const double step_deg = kSpotArcStepDeg * static_cast<double>(k % kSpotsPerArc);
  const double ring = 1.0 + static_cast<double>(k / kSpotsPerArc) * 0.6;
  const double angle = (first_deg + step_deg) * kPi / 180.0;
  const Vec2 p{station.x + sx * radius_m * ring * std::cos(angle),
               station.y + sy * radius_m * ring * std::sin(angle)};
  constexpr double kWallMarginM = 0.12;
  return {std::clamp(p.x, a.x_min_m + kWallMarginM, a.x_max_m - kWallMarginM),
          std::clamp(p.y, a.y_min_m + kWallMarginM, a.y_max_m - kWallMarginM)};
}

// True if a robot at p keeps `clearance_m` from every obstacle (outside each polygon too).
bool clear_of_obstacles(const ObstaclesDef& obstacles, Vec2 p, double clearance_m) {
  for (const DiscObstacleDef& d : obstacles.discs)
    if (distance(p, d.center_m) < d.radius_m + clearance_m) return false;
  for (const PolygonObstacleDef& poly : obstacles.polygons)
    if (distance_to_polygon(p, poly.vertices_m) < clearance_m) return false;
  return true;
}

// Candidates looked at beyond k for the k-th spot clear of obstacles.
constexpr std::size_t kSpotSearchCandidates = 64;

// The k-th arc spot that a robot can stand on: spots inside an obstacle's clearance (where a
// robot sent to them stops short, never joins the queue and runs dry) are skipped. Without
// obstacles, or if too few are clear, the k-th candidate.
Vec2 arc_spot(const Scenario& scenario, StationId s, std::size_t k, double radius_m,
              double first_deg) {
  const ObstaclesDef& obstacles = scenario.def().obstacles;
  if (obstacles.discs.empty() && obstacles.polygons.empty())
    return arc_candidate(scenario, s, k, radius_m, first_deg);
  const double clearance_m = obstacles.clearance_m + kSpotObstacleMarginM;
  std::size_t clear = 0;
  for (std::size_t c = 0; c < k + kSpotSearchCandidates; ++c) {
    const Vec2 p = arc_candidate(scenario, s, c, radius_m, first_deg);
    if (clear_of_obstacles(obstacles, p, clearance_m) && clear++ == k) return p;
  }
  return arc_candidate(scenario, s, k, radius_m, first_deg);
}
}  // namespace

Vec2 queue_slot_position(const Scenario& scenario, StationId s, std::size_t k) {
  return arc_spot(scenario, s, k, kQueueSlotSpacingM, 10.0);
}

Vec2 park_position(const Scenario& scenario, StationId s, std::size_t k) {
  return arc_spot(scenario, s, k, kParkSpacingM, 10.0 + 0.5 * kSpotArcStepDeg);
}

StationId nearest_station(const Scenario& scenario, Vec2 p) {
  return scenario.nearest_station(p);
}

BinId nearest_bin(const Scenario& scenario, Vec2 p) {
  return scenario.nearest_bin(p);
}

void refresh_state(WorldState& world, std::size_t i) {
  RobotColumns& r = world.robots;
  RobotState& state = r.state[i];
  if (!r.alive[i]) {
    state = RobotState::kDead;
    return;
  }
  if (r.escape_until_iteration[i] > world.iteration) {
    state = RobotState::kEscapingDeadlock;
    return;
  }
  const Task& task = r.task[i];
  switch (task.kind) {
    case Task::Kind::kTreasure:
      state = r.carrying[i].valid() ? RobotState::kGoToBin : RobotState::kGoToTreasure;
      return;
    case Task::Kind::kCharge: {
      if (!task.station.valid()) {
        state = RobotState::kWaitForCharger;
        return;
      }
      const StationState& station = world.stations[task.station.index()];
      if (station.occupant == RobotId{i})
        state = station.occupant_charging ? RobotState::kCharging : RobotState::kGoToCharger;
      else
        state = queue_index(station, RobotId{i}) >= 0 ? RobotState::kWaitForCharger
                                                      : RobotState::kGoToCharger;
      return;
    }
    case Task::Kind::kNone:
      state = r.detour[i] == Detour::kReconnect ? RobotState::kReconnecting : RobotState::kIdle;
      return;
  }
}

void apply_commands(const Scenario& scenario, WorldState& world,
                    std::span<const Command> commands) {
  (void)scenario;
  RobotColumns& r = world.robots;
  ENDURE_ASSERT(commands.size() == r.size(), "one command per robot");
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Command& c = commands[i];
    if (!r.alive[i] || c.kind == Command::Kind::kKeep) continue;
    switch (c.kind) {
      case Command::Kind::kKeep:
        break;
      case Command::Kind::kFetch:
        ENDURE_ASSERT(!r.carrying[i].valid(), "fetch while carrying");
        if (r.carrying[i].valid()) break;
        leave_station(world, i);
        r.task[i] = Task{Task::Kind::kTreasure, c.treasure, StationId{}, 0.0};
        r.detour[i] = Detour::kNone;
        break;
      case Command::Kind::kCharge: {
        if (r.carrying[i].valid()) {
          // Survival first: a robot that cannot finish its delivery drops the load (lost).
          r.carrying[i] = TreasureId{};
          r.carried_value[i] = 0.0;
          r.task[i] = Task{};
          ++world.treasures_dropped;
        }
        Task& task = r.task[i];
        if (task.kind == Task::Kind::kCharge && task.station == c.station) {
          task.charge_to_pct = c.charge_to_pct;  // same station: only the target changes
          break;
        }
        leave_station(world, i);
        r.task[i] = Task{Task::Kind::kCharge, TreasureId{}, c.station, c.charge_to_pct};
        r.detour[i] = Detour::kNone;
        break;
      }
      case Command::Kind::kWaitForStation:
        ENDURE_ASSERT(!r.carrying[i].valid(), "wait for station while carrying");
        if (r.carrying[i].valid()) break;
        leave_station(world, i);
        r.task[i] = Task{Task::Kind::kCharge, TreasureId{}, StationId{}, c.charge_to_pct};
        break;
      case Command::Kind::kEscape:
        r.escape_until_iteration[i] = world.iteration + c.duration_iterations;
        r.escape_goal_m[i] = c.goal_m;
        break;
      case Command::Kind::kReconnect:
      case Command::Kind::kPark:
        r.detour[i] = c.kind == Command::Kind::kReconnect ? Detour::kReconnect : Detour::kPark;
        r.detour_goal_m[i] = c.goal_m;
        break;
      case Command::Kind::kRelease:
        if (r.task[i].kind == Task::Kind::kTreasure && !r.carrying[i].valid()) r.task[i] = Task{};
        if (r.task[i].kind == Task::Kind::kCharge) leave_station(world, i);
        r.detour[i] = Detour::kNone;
        break;
    }
    refresh_state(world, i);
  }
}

void kill_robot(WorldState& world, std::size_t i, StepEvents& events) {
  RobotColumns& r = world.robots;
  if (!r.alive[i]) return;
  leave_station(world, i);
  if (r.carrying[i].valid()) ++world.treasures_lost;
  r.alive[i] = 0;
  r.energy_pct[i] = 0.0;
  r.task[i] = Task{};
  r.carrying[i] = TreasureId{};
  r.carried_value[i] = 0.0;
  r.detour[i] = Detour::kNone;
  r.escape_until_iteration[i] = 0;
  r.state[i] = RobotState::kDead;
  events.deaths.push_back(RobotId{i});
}

void release_from_station(WorldState& world, std::size_t i) {
  leave_station(world, i);
  refresh_state(world, i);
}

void resolve_arrivals(const Scenario& scenario, WorldState& world, StepEvents& events) {
  const ScenarioDef& def = scenario.def();
  const double radius_sq = def.sites.arrival_radius_m * def.sites.arrival_radius_m;
  RobotColumns& r = world.robots;
  const std::int64_t next_iteration = world.iteration + 1;

  // A site goes unavailable only at a pick-up with a respawn delay: with none, none is pending.
  if (scenario.has_respawn_delays())
    for (TreasureSiteState& site : world.treasures)
      if (!site.available && next_iteration >= site.respawn_at_iteration) site.available = true;

  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!r.alive[i]) continue;
    const Vec2 p = r.pose[i].position();
    Task& task = r.task[i];
    if (task.kind == Task::Kind::kTreasure && !r.carrying[i].valid()) {
      const TreasureDef& treasure = def.sites.treasures[task.treasure.index()];
      TreasureSiteState& site = world.treasures[task.treasure.index()];
      // Distance first: the site's state is read only by a robot that has arrived.
      if (norm_sq(p - treasure.position_m) <= radius_sq && site.available) {
        r.carrying[i] = task.treasure;
        r.carried_value[i] = treasure.value;
        r.bin[i] = nearest_bin(scenario, p);
        ++site.picked_up;
        const auto respawn_iterations =
            static_cast<std::int64_t>(std::ceil(treasure.respawn_s / def.dt_s - 1e-9));
        if (respawn_iterations > 0) {
          site.available = false;
          site.respawn_at_iteration = next_iteration + respawn_iterations;
        }
        events.pickups.push_back(RobotId{i});
      }
    } else if (task.kind == Task::Kind::kTreasure) {
      const Vec2 bin = def.sites.bins[r.bin[i].index()].position_m;
      if (norm_sq(p - bin) <= radius_sq) {
        events.deliveries.push_back({RobotId{i}, r.carrying[i], r.bin[i], r.carried_value[i]});
        ++world.treasures_delivered;
        ++world.treasures[r.carrying[i].index()].delivered;
        world.treasure_value_delivered += r.carried_value[i];
        r.carrying[i] = TreasureId{};
        r.carried_value[i] = 0.0;
        task = Task{};
      }
    } else if (task.kind == Task::Kind::kCharge && task.station.valid()) {
      StationState& station = world.stations[task.station.index()];
      const Vec2 pad = def.sites.stations[task.station.index()].position_m;
      const RobotId id{i};
      const double d_sq = norm_sq(p - pad);
      if (station.occupant == id) {
        if (!station.occupant_charging && d_sq <= radius_sq) {
          station.occupant_charging = true;
          events.charge_starts.push_back(id);
        } else if (station.occupant_charging &&
                   r.energy_pct[i] >=
                       std::min(task.charge_to_pct, scenario.robot(i).battery_capacity_pct)) {
          events.charge_ends.push_back(id);
          leave_station(world, i);
        }
      } else if (queue_index(station, id) < 0 && station.in_service) {
        // Served in order of arrival near the station: the first robot within the join
        // distance of a free station takes the pad (so two never contest it), later ones queue.
        const Vec2 slot = queue_slot_position(scenario, task.station, station.queue.size());
        const bool near = d_sq <= kQueueJoinDistanceM * kQueueJoinDistanceM;
        if (!station.occupant.valid() && station.queue.empty() && near) {
          station.occupant = id;
          station.occupant_charging = d_sq <= radius_sq;
          if (station.occupant_charging) events.charge_starts.push_back(id);
        } else if ((station.occupant.valid() || !station.queue.empty()) &&
                   (near || norm_sq(p - slot) <= radius_sq)) {
          station.queue.push_back(id);
        }
      }
    }
  }
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r.alive[i] && r.escape_until_iteration[i] != 0 &&
        r.escape_until_iteration[i] <= next_iteration)
      r.escape_until_iteration[i] = 0;
    refresh_state(world, i);
  }
}

std::optional<Vec2> robot_target(const Scenario& scenario, const WorldState& world, std::size_t i) {
  const ScenarioDef& def = scenario.def();
  const RobotColumns& r = world.robots;
  switch (r.state[i]) {
    case RobotState::kDead:
    case RobotState::kCharging:
      return std::nullopt;
    case RobotState::kIdle:
      if (r.detour[i] == Detour::kPark) return r.detour_goal_m[i];
      return std::nullopt;
    case RobotState::kEscapingDeadlock:
      return r.escape_goal_m[i];
    case RobotState::kReconnecting:
      return r.detour_goal_m[i];
    case RobotState::kGoToTreasure:
      return def.sites.treasures[r.task[i].treasure.index()].position_m;
    case RobotState::kGoToBin:
      return def.sites.bins[r.bin[i].index()].position_m;
    case RobotState::kGoToCharger: {
      // The robot the station serves next drives to the pad; others to the next waiting slot.
      const StationId s = r.task[i].station;
      const StationState& station = world.stations[s.index()];
      if (station.occupant == RobotId{i} || !station.occupant.valid())
        return def.sites.stations[s.index()].position_m;
      return queue_slot_position(scenario, s, station.queue.size());
    }
    case RobotState::kWaitForCharger: {
      const StationId s = r.task[i].station;
      if (!s.valid()) return std::nullopt;
      const std::int64_t k = queue_index(world.stations[s.index()], RobotId{i});
      return queue_slot_position(scenario, s,
                                 static_cast<std::size_t>(std::max<std::int64_t>(k, 0)));
    }
  }
  return std::nullopt;
}

}  // namespace endure
