#include "endure/metrics/run_metrics.hpp"

#include <algorithm>
#include <stdexcept>

#include "endure/sim/simulation.hpp"
#include "endure_git_describe.inc"  // ENDURE_GIT_DESCRIBE, written at every build

namespace endure {

double RunSummary::at(const std::string& name) const {
  for (const auto& [key, value] : metrics)
    if (key == name) return value;
  throw std::out_of_range("no metric named " + name);
}

const std::vector<CounterKey>& policy_counter_keys() {
  // Communication a policy does not report, it does not do (0); a mechanism it lacks has no
  // count (null). docs/metrics.md says which policy reports which.
  static const std::vector<CounterKey> kKeys = {{"messages_sent", 0.0},
                                                {"message_bytes", 0.0},
                                                {"messages_dropped", 0.0},
                                                {"exchange_rounds", 0.0},
                                                {"auction_rounds", kNotApplicable},
                                                {"claim_changes", kNotApplicable},
                                                {"self_assignments", kNotApplicable},
                                                {"assignments_solved", kNotApplicable},
                                                {"deadlocks_detected", kNotApplicable},
                                                {"deadlocks_resolved", kNotApplicable},
                                                {"reconnections", kNotApplicable},
                                                {"recharges", kNotApplicable},
                                                {"planned_recharges", kNotApplicable},
                                                {"forced_recharges", kNotApplicable},
                                                {"station_yields", kNotApplicable},
                                                {"schedule_overrides", kNotApplicable},
                                                {"turned_back", kNotApplicable}};
  return kKeys;
}

std::string endure_version() {
  return std::string(ENDURE_VERSION) + "+" + ENDURE_GIT_DESCRIBE;
}

RunMetrics::RunMetrics(std::size_t robot_count)
    : state_iterations_(robot_count),
      delivered_(robot_count, 0),
      delivered_value_(robot_count, 0.0),
      death_time_s_(robot_count, kNotApplicable) {}

void RunMetrics::record(const Simulation& sim) {
  const WorldState& world = sim.world();
  const RobotColumns& r = world.robots;
  const double dt_s = sim.scenario().def().dt_s;
  std::size_t alive = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    ++state_iterations_[i][static_cast<std::size_t>(r.state[i])];
    alive += r.alive[i];
  }
  alive_sum_ += static_cast<double>(alive);
  for (const Delivery& d : sim.events().deliveries) {
    ++delivered_[d.robot.index()];
    delivered_value_[d.robot.index()] += d.value;
  }
  for (RobotId id : sim.events().deaths)
    death_time_s_[id.index()] = static_cast<double>(world.iteration) * dt_s;
  robots_failed_ += static_cast<std::int64_t>(sim.events().failures.size());
  for (const StationState& station : world.stations) outage_iterations_ += !station.in_service;

  // Connectivity: alive robots outside the largest component count as disconnected.
  const CommGraph& g = sim.graph();
  component_size_.assign(r.size(), 0);
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r.alive[i]) ++component_size_[static_cast<std::size_t>(g.component[i])];
  std::size_t largest = 0;
  for (std::size_t c = 0; c < component_size_.size(); ++c)
    if (component_size_[c] > component_size_[largest]) largest = c;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!r.alive[i]) continue;
    if (static_cast<std::size_t>(g.component[i]) != largest) ++disconnected_iterations_;
    if (g.neighbors_of(i).empty() && alive > 1) ++isolated_iterations_;
  }
  if (alive > 0 && static_cast<std::size_t>(component_size_[largest]) == alive)
    ++connected_iterations_;
  ++iterations_;
}

RunSummary RunMetrics::summary(const Simulation& sim) const {
  const Scenario& scenario = sim.scenario();
  const WorldState& world = sim.world();
  const RobotColumns& r = world.robots;
  const double dt_s = scenario.def().dt_s;
  RunSummary s;
  s.policy = std::string(sim.policy().name());
  s.scenario = scenario.def().name;
  s.scenario_hash = scenario.hash_hex();
  s.version = endure_version();
  s.seed = sim.seed();

  std::array<std::int64_t, kRobotStateCount> state_total{};
  double distance_total = 0.0;
  std::size_t alive_end = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    RobotSummary rs;
    rs.robot = i;
    rs.battery_capacity_pct = scenario.robot(i).battery_capacity_pct;
    rs.energy_end_pct = r.energy_pct[i];
    rs.state_end = std::string(to_string(r.state[i]));
    rs.alive = r.alive[i] != 0;
    rs.death_time_s = death_time_s_[i];
    rs.distance_m = sim.distance_m()[i];
    rs.treasures_delivered = delivered_[i];
    rs.treasure_value_delivered = delivered_value_[i];
    for (std::size_t k = 0; k < kRobotStateCount; ++k)
      rs.state_s[k] = static_cast<double>(state_iterations_[i][k]) * dt_s;
    for (std::size_t k = 0; k < kRobotStateCount; ++k) state_total[k] += state_iterations_[i][k];
    distance_total += rs.distance_m;
    alive_end += r.alive[i];
    if (!rs.alive) s.death_times_s.push_back(rs.death_time_s);
    s.robots.push_back(rs);
  }
  std::sort(s.death_times_s.begin(), s.death_times_s.end());

  const auto iters = [&](RobotState st) {
    return static_cast<double>(state_total[static_cast<std::size_t>(st)]);
  };
  const auto n = static_cast<double>(iterations_);
  auto& m = s.metrics;
  m.emplace_back("iterations", n);
  m.emplace_back("robots", static_cast<double>(r.size()));
  // The paper's seven indices.
  m.emplace_back("alive_robots_end", static_cast<double>(alive_end));
  m.emplace_back("alive_robots_mean", n > 0 ? alive_sum_ / n : static_cast<double>(r.size()));
  m.emplace_back("distance_m", distance_total);
  m.emplace_back("go_to_charger_s", iters(RobotState::kGoToCharger) * dt_s);
  m.emplace_back("charging_s", iters(RobotState::kCharging) * dt_s);
  m.emplace_back("wait_for_charger_s", iters(RobotState::kWaitForCharger) * dt_s);
  m.emplace_back("treasures_delivered", static_cast<double>(world.treasures_delivered));
  m.emplace_back("treasure_value_delivered", world.treasure_value_delivered);
  // Extras (paper-spec.md, metrics).
  m.emplace_back("deaths", static_cast<double>(r.size() - alive_end));
  // Fault injection: deaths split by cause, and station-seconds out of service.
  m.emplace_back("robots_failed", static_cast<double>(robots_failed_));
  m.emplace_back("energy_deaths",
                 static_cast<double>(r.size() - alive_end) - static_cast<double>(robots_failed_));
  m.emplace_back("station_outage_s", static_cast<double>(outage_iterations_) * dt_s);
  m.emplace_back("treasures_dropped", static_cast<double>(world.treasures_dropped));
  m.emplace_back("first_death_s",
                 s.death_times_s.empty() ? kNotApplicable : s.death_times_s.front());
  for (std::size_t k = 0; k < kRobotStateCount; ++k) {
    const auto st = static_cast<RobotState>(k);
    if (st == RobotState::kGoToCharger || st == RobotState::kCharging ||
        st == RobotState::kWaitForCharger)
      continue;
    m.emplace_back(std::string(to_string(st)) + "_s", iters(st) * dt_s);
  }
  const ViolationCounts& v = sim.violations();
  m.emplace_back("collisions", static_cast<double>(v.collision_pairs));
  m.emplace_back("collision_steps", static_cast<double>(v.collision_steps));
  m.emplace_back("boundary_violations", static_cast<double>(v.boundary_steps));
  m.emplace_back("actuator_violations", static_cast<double>(v.actuator_steps));
  m.emplace_back("min_robot_distance_m", r.size() > 1 && n > 0 ? v.min_distance_m : kNotApplicable);
  m.emplace_back("barrier_failures", static_cast<double>(sim.barrier_stats().failures));
  m.emplace_back("sufficiency_overrides", static_cast<double>(sim.sufficiency_stats().overrides()));
  m.emplace_back("disconnected_s", static_cast<double>(disconnected_iterations_) * dt_s);
  m.emplace_back("isolated_s", static_cast<double>(isolated_iterations_) * dt_s);
  m.emplace_back("connected_fraction",
                 n > 0 ? static_cast<double>(connected_iterations_) / n : kNotApplicable);
  // The same counter keys for every policy, in one order; a counter the policy does not report
  // takes its documented default, and one it reports beyond the list is kept after them.
  PolicyCounters reported = sim.policy().counters();
  for (const CounterKey& key : policy_counter_keys()) {
    const auto it = reported.find(key.name);
    m.emplace_back(key.name, it == reported.end() ? key.when_unreported : it->second);
    if (it != reported.end()) reported.erase(it);
  }
  for (const auto& [key, value] : reported) m.emplace_back(key, value);
  return s;
}

}  // namespace endure
