#include "endure/world/invariants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "endure/scenario/scenario.hpp"

namespace endure {

namespace {

class Report {
 public:
  explicit Report(std::vector<BrokenInvariant>& out) : out_(out) {}
  template <class... Args>
  void add(const char* name, fmt::format_string<Args...> format, Args&&... args) {
    out_.push_back({name, fmt::format(format, std::forward<Args>(args)...)});
  }

 private:
  std::vector<BrokenInvariant>& out_;
};

void check_robot(const Scenario& scenario, const WorldState& world, std::size_t i, Report& report) {
  const RobotColumns& r = world.robots;
  const ScenarioDef& def = scenario.def();
  const Pose& pose = r.pose[i];
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
    report.add("finite_pose", "robot {}: pose ({}, {}, {})", i, pose.x, pose.y, pose.theta);

  const double e = r.energy_pct[i];
  const double capacity = scenario.robot(i).battery_capacity_pct;
  if (!std::isfinite(e) || e < 0.0 || e > capacity)
    report.add("energy_range", "robot {}: energy {} outside [0, {}]", i, e, capacity);

  const RobotState state = r.state[i];
  if (static_cast<std::size_t>(state) >= kRobotStateCount) {
    report.add("one_state", "robot {}: state value {} is no state", i,
               static_cast<int>(static_cast<std::uint8_t>(state)));
    return;
  }
  if (r.alive[i] > 1 || (r.alive[i] == 1) == (state == RobotState::kDead))
    report.add("one_state", "robot {}: alive = {} but state {}", i, r.alive[i], to_string(state));

  const Task& task = r.task[i];
  const TreasureId carrying = r.carrying[i];
  const std::string_view name = to_string(state);
  if (!r.alive[i] && (task.kind != Task::Kind::kNone || carrying.valid()))
    report.add("claims", "robot {}: dead but holds a task or a load", i);
  if (task.kind == Task::Kind::kTreasure &&
      (!task.treasure.valid() || task.treasure.index() >= world.treasures.size()))
    report.add("claims", "robot {}: fetches treasure site {}, which does not exist", i,
               task.treasure.value);
  if (task.kind == Task::Kind::kCharge && task.station.valid() &&
      task.station.index() >= world.stations.size())
    report.add("claims", "robot {}: bound for station {}, which does not exist", i,
               task.station.value);
  if (carrying.valid()) {
    if (task.kind != Task::Kind::kTreasure || task.treasure != carrying)
      report.add("claims", "robot {}: carries from site {} but its task is not that treasure", i,
                 carrying.value);
    else if (r.carried_value[i] != def.sites.treasures[carrying.index()].value)
      report.add("claims", "robot {}: carries value {}, site {} gives {}", i, r.carried_value[i],
                 carrying.value, def.sites.treasures[carrying.index()].value);
    if (!r.bin[i].valid() || r.bin[i].index() >= def.sites.bins.size())
      report.add("claims", "robot {}: carries to bin {}, which does not exist", i, r.bin[i].value);
  } else if (r.carried_value[i] != 0.0) {
    report.add("claims", "robot {}: carries nothing but carried_value is {}", i,
               r.carried_value[i]);
  }
  // The state follows from the task (refresh_state); an escape is a detour over any task.
  const bool task_fits = [&] {
    switch (state) {
      case RobotState::kGoToTreasure:
        return task.kind == Task::Kind::kTreasure && !carrying.valid();
      case RobotState::kGoToBin:
        return task.kind == Task::Kind::kTreasure && carrying.valid();
      case RobotState::kGoToCharger:
      case RobotState::kWaitForCharger:
      case RobotState::kCharging:
        return task.kind == Task::Kind::kCharge;
      case RobotState::kIdle:
      case RobotState::kReconnecting:
      case RobotState::kDead:
        return task.kind == Task::Kind::kNone;
      case RobotState::kEscapingDeadlock:
        return true;
    }
    return false;
  }();
  if (!task_fits)
    report.add("claims", "robot {}: state {} does not fit its task (kind {})", i, name,
               static_cast<int>(task.kind));
  if (state == RobotState::kCharging) {
    const bool on_pad = task.station.valid() && task.station.index() < world.stations.size() &&
                        world.stations[task.station.index()].occupant == RobotId{i} &&
                        world.stations[task.station.index()].occupant_charging;
    if (!on_pad)
      report.add("station_service", "robot {}: charging but not on the pad of station {}", i,
                 task.station.value);
  }
}

// A robot referenced by a station must exist, live and be bound for that station.
void check_station_robot(const WorldState& world, std::size_t s, RobotId id, const char* role,
                         Report& report) {
  const RobotColumns& r = world.robots;
  if (!id.valid() || id.index() >= r.size()) {
    report.add("station_service", "station {}: {} {} does not exist", s, role, id.value);
    return;
  }
  const std::size_t i = id.index();
  if (!r.alive[i]) report.add("station_service", "station {}: {} robot {} is dead", s, role, i);
  if (r.task[i].kind != Task::Kind::kCharge || r.task[i].station != StationId{s})
    report.add("station_service", "station {}: {} robot {} is not bound for it", s, role, i);
}

void check_station(const WorldState& world, std::size_t s, Report& report) {
  const StationState& station = world.stations[s];
  if (station.occupant.valid()) check_station_robot(world, s, station.occupant, "occupant", report);
  if (station.occupant_charging && !station.occupant.valid())
    report.add("station_service", "station {}: charges with no occupant", s);
  for (std::size_t k = 0; k < station.queue.size(); ++k) {
    const RobotId id = station.queue[k];
    check_station_robot(world, s, id, "queued", report);
    if (id == station.occupant)
      report.add("station_service", "station {}: robot {} both on the pad and queued", s, id.value);
    if (std::find(station.queue.begin() + static_cast<std::ptrdiff_t>(k) + 1, station.queue.end(),
                  id) != station.queue.end())
      report.add("station_service", "station {}: robot {} queued twice", s, id.value);
  }
  if (!station.in_service && (station.occupant.valid() || !station.queue.empty()))
    report.add("station_service", "station {}: out of service but serves or queues robots", s);
}

void check_totals(const Scenario& scenario, const WorldState& world, Report& report) {
  const auto& treasures = scenario.def().sites.treasures;
  std::int64_t delivered = 0, picked_up = 0, carried = 0;
  double value = 0.0;
  for (std::size_t j = 0; j < world.treasures.size(); ++j) {
    delivered += world.treasures[j].delivered;
    picked_up += world.treasures[j].picked_up;
    value += static_cast<double>(world.treasures[j].delivered) * treasures[j].value;
  }
  for (std::size_t i = 0; i < world.robots.size(); ++i) carried += world.robots.carrying[i].valid();
  if (delivered != world.treasures_delivered)
    report.add("delivered_value", "treasures_delivered {} but the sites delivered {}",
               world.treasures_delivered, delivered);
  // The running total adds values in delivery order, the check in site order: allow rounding.
  const double tolerance = 1e-9 * std::max(1.0, std::abs(value));
  if (!(std::abs(world.treasure_value_delivered - value) <= tolerance))
    report.add("delivered_value",
               "treasure_value_delivered {} but the delivered treasures are worth {}",
               world.treasure_value_delivered, value);
  const std::int64_t accounted =
      world.treasures_delivered + world.treasures_dropped + world.treasures_lost + carried;
  if (picked_up != accounted)
    report.add("delivered_value",
               "{} pick-ups but {} delivered + {} dropped + {} lost + {} carried", picked_up,
               world.treasures_delivered, world.treasures_dropped, world.treasures_lost, carried);
}

}  // namespace

std::vector<BrokenInvariant> check_invariants(const Scenario& scenario, const WorldState& world) {
  std::vector<BrokenInvariant> broken;
  Report report(broken);
  for (std::size_t i = 0; i < world.robots.size(); ++i) check_robot(scenario, world, i, report);
  for (std::size_t s = 0; s < world.stations.size(); ++s) check_station(world, s, report);
  check_totals(scenario, world, report);
  return broken;
}

void assert_invariants(const Scenario& scenario, const WorldState& world) {
  const std::vector<BrokenInvariant> broken = check_invariants(scenario, world);
  if (broken.empty()) return;
  for (const BrokenInvariant& b : broken)
    std::fprintf(stderr, "iteration %lld: invariant broken: %s: %s\n",
                 static_cast<long long>(world.iteration), b.name.c_str(), b.detail.c_str());
  std::abort();
}

}  // namespace endure
