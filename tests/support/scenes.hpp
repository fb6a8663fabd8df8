// Hand-built situations for tests: the paper scenario with robots placed by hand, and a tiny
// harness that runs one policy decision on a world the test arranges.
#pragma once

#include <vector>

#include "endure/comms/comm_graph.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/policy.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure::test {

/// The paper scenario with robots at `poses` (so none is random).
inline ScenarioDef paper_with_robots(std::vector<Pose> poses) {
  ScenarioDef def = paper_scenario_def();
  def.robots.count = static_cast<std::int64_t>(poses.size());
  def.robots.initial_poses = std::move(poses);
  return def;
}

/// The paper's energy coefficients applied every iteration (scenarios/paper-literal.toml), ten
/// times the default's: for tests whose hand arithmetic or tight budgets need them.
inline ScenarioDef with_literal_rates(ScenarioDef def) {
  def.robots.params.static_drain_pct = 0.1;
  def.robots.params.move_drain_pct_per_m = 2.0;
  def.robots.params.carry_drain_pct = 0.1;
  def.robots.params.charge_pct = 0.5;
  return def;
}

/// A world and everything a policy needs to decide on it.
struct Situation {
  Model model;
  const Scenario& scenario;  ///< model's parts
  const PathPlanner& planner;
  WorldState world;
  CommGraph graph;

  explicit Situation(const ScenarioDef& def)
      : model(make_scenario(def)),
        scenario(model.scenario()),
        planner(model.planner()),
        world(make_world(scenario, scenario.def().seed)) {
    refresh_graph();
  }
  void refresh_graph() {
    graph = comm_graph_reference(world.robots.pose, world.robots.alive,
                                 scenario.def().comms.comm_range_m);
  }
  /// One decision of `policy` on the current world, applied to it.
  std::vector<Command> decide_and_apply(Policy& policy) {
    refresh_graph();
    std::vector<Command> commands(world.robots.size());
    policy.decide(PolicyView{scenario, world, graph, planner}, commands);
    apply_commands(scenario, world, commands);
    return commands;
  }
};

}  // namespace endure::test
