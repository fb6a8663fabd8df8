#include "endure/sim/simulation.hpp"

#include <algorithm>

#include "endure/core/assert.hpp"
#include "endure/energy/energy.hpp"
#include "endure/world/invariants.hpp"
#include "endure/world/transitions.hpp"

namespace endure {

namespace {

// The Robotarium profile with the scenario's arena as the barrier's and the checker's boundary
// (identical to the testbed's for the paper arena; larger for scaled-up scenes).
RobotariumProfile profile_for(const ScenarioDef& def) {
  RobotariumProfile profile = robotarium_profile(def.robotarium_profile);
  profile.boundary_x_min_m = def.arena.x_min_m;
  profile.boundary_x_max_m = def.arena.x_max_m;
  profile.boundary_y_min_m = def.arena.y_min_m;
  profile.boundary_y_max_m = def.arena.y_max_m;
  return profile;
}

BarrierOptions barrier_options_for(const SafetyDef& safety) {
  return BarrierOptions{safety.barrier_solver == BarrierSolver::kClustered,
                        safety.barrier_solver == BarrierSolver::kDecentralized};
}

}  // namespace

Simulation::Simulation(Scenario scenario, std::string_view policy_name, std::uint64_t seed)
    : Simulation(
          std::move(scenario),
          [policy_name](const PolicySetup& setup) {
            return make_policy(policy_name, setup.scenario, setup.seed);
          },
          seed) {}

Simulation::Simulation(Scenario scenario, const PolicyFactory& make, std::uint64_t seed)
    : scenario_(std::move(scenario)),
      profile_(profile_for(scenario_.def())),
      seed_(seed),
      world_(make_world(scenario_, seed)),
      planner_(scenario_.def().arena, scenario_.def().obstacles),
      barrier_(profile_, scenario_.def().obstacles, barrier_options_for(scenario_.def().safety)),
      policy_(make(PolicySetup{scenario_, seed})),
      faults_(make_fault_schedule(scenario_, seed)) {
  const std::size_t n = world_.robots.size();
  commands_.resize(n);
  twists_.resize(n);
  previous_poses_.resize(n);
  fixed_.resize(n, 0);
  distance_m_.resize(n, 0.0);
  compute_headings(world_.robots.pose, headings_);  // then kept up to date by step_unicycles()
  near_finder_.find(world_.robots.pose, scenario_.def().comms.comm_range_m, near_pairs_);
  build_comm_graph(near_pairs_, world_.robots.alive, graph_);
}

void Simulation::step() {
  events_.clear();
  apply_faults(faults_, world_, events_);
  RobotColumns& robots = world_.robots;
  // One sweep for the pairs within the communication range; the barrier and the collision count
  // take their (closer) pairs from it too. Poses do not change until step_unicycles().
  near_finder_.find(robots.pose, scenario_.def().comms.comm_range_m, near_pairs_);
  build_comm_graph(near_pairs_, robots.alive, graph_);
  std::fill(commands_.begin(), commands_.end(), Command{});
  policy_->decide(PolicyView{scenario_, world_, graph_, planner_}, commands_);
  apply_commands(scenario_, world_, commands_);
  track_goals(scenario_, world_, planner_, profile_, headings_, twists_);
  if (scenario_.def().safety.barrier) {
    for (std::size_t i = 0; i < robots.size(); ++i) fixed_[i] = robots.alive[i] ? 0 : 1;
    if (!barrier_.filter(robots.pose, twists_, barrier_stats_, fixed_, headings_, &near_pairs_))
      ++events_.barrier_failures;
  }
  count_violations(robots.pose, twists_, profile_, violations_, violation_scratch_, fixed_,
                   headings_, &near_pairs_);
  std::copy(robots.pose.begin(), robots.pose.end(), previous_poses_.begin());
  step_unicycles(robots.pose, twists_, profile_, headings_);
  apply_energy(scenario_, world_, previous_poses_, distance_m_, events_);
  resolve_arrivals(scenario_, world_, events_);
  ++world_.iteration;
#if ENDURE_ASSERTS_ON
  assert_invariants(scenario_, world_);
#endif
}

void track_goals(const Scenario& scenario, const WorldState& world, const PathPlanner& planner,
                 const RobotariumProfile& profile, std::span<const Heading> headings,
                 std::vector<Twist>& twists) {
  const RobotColumns& r = world.robots;
  const bool unicycle = scenario.def().motion.controller == Controller::kUnicyclePosition;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const std::optional<Vec2> target = robot_target(scenario, world, i);
    if (!target) {
      twists[i] = Twist{};
      continue;
    }
    const Pose& pose = r.pose[i];
    const Vec2 goal =
        planner.has_obstacles() ? planner.next_waypoint(pose.position(), *target) : *target;
    Twist u;
    if (unicycle) {
      u = profile.version == RobotariumVersion::kV1
              ? clf_unicycle_position_controller(pose, goal, profile)
              : uni_position_controller(pose, goal, profile);
    } else {
      u = si_to_uni_dynamics(si_position_controller(pose.position(), goal, profile), headings[i],
                             profile);
    }
    // Heterogeneous teams: a slower robot scales its whole command, keeping the curvature.
    const double cap = scenario.robot(i).max_speed_mps;
    if (std::abs(u.v) > cap) {
      const double s = cap / std::abs(u.v);
      u = Twist{u.v * s, u.omega * s};
    }
    twists[i] = u;
  }
}

}  // namespace endure
