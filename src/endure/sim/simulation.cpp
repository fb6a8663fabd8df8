#include "endure/sim/simulation.hpp"

#include <algorithm>

#include "endure/core/assert.hpp"
#include "endure/energy/energy.hpp"
#include "endure/world/invariants.hpp"
#include "endure/world/transitions.hpp"

namespace endure {

namespace {

BarrierOptions barrier_options_for(const SafetyDef& safety) {
  return BarrierOptions{safety.barrier_solver == BarrierSolver::kClustered,
                        safety.barrier_solver == BarrierSolver::kDecentralized};
}

}  // namespace

Simulation::Simulation(Scenario scenario, std::string_view policy_name, std::uint64_t seed)
    : Simulation(
          std::move(scenario),
          [policy_name](const PolicySetup& setup) {
            return make_policy(policy_name, setup.model, setup.seed);
          },
          seed) {}

Simulation::Simulation(Scenario scenario, const PolicyFactory& make, std::uint64_t seed)
    : model_(std::make_shared<const Model>(std::move(scenario))),
      seed_(seed),
      world_(make_world(model_->scenario(), seed)),
      barrier_(model_->profile(), model_->def().obstacles,
               barrier_options_for(model_->def().safety)),
      policy_(make(PolicySetup{*model_, seed})),
      faults_(make_fault_schedule(model_->scenario(), seed)) {
  const std::size_t n = world_.robots.size();
  commands_.resize(n);
  twists_.resize(n);
  previous_poses_.resize(n);
  fixed_.resize(n, 0);
  distance_m_.resize(n, 0.0);
  compute_headings(world_.robots.pose, headings_);  // then kept up to date by step_unicycles()
  near_finder_.find(world_.robots.pose, model_->def().comms.comm_range_m, near_pairs_);
  build_comm_graph(near_pairs_, world_.robots.alive, graph_);
}

void Simulation::step() {
  const Scenario& scenario = model_->scenario();
  const PathPlanner& planner = model_->planner();
  const RobotariumProfile& profile = model_->profile();
  events_.clear();
  apply_faults(faults_, world_, events_);
  RobotColumns& robots = world_.robots;
  // One sweep for the pairs within the communication range; the barrier and the collision count
  // take their (closer) pairs from it too. Poses do not change until step_unicycles().
  near_finder_.find(robots.pose, scenario.def().comms.comm_range_m, near_pairs_);
  build_comm_graph(near_pairs_, robots.alive, graph_);
  std::fill(commands_.begin(), commands_.end(), Command{});
  policy_->decide(PolicyView{scenario, world_, graph_, planner}, commands_);
  if (scenario.def().safety.energy_sufficiency)
    sufficiency_.filter(scenario, planner, world_, commands_);  // energy barrier
  apply_commands(scenario, world_, commands_);
  track_goals(scenario, world_, planner, profile, headings_, twists_);
  const PoseContext context{fixed_, headings_, &near_pairs_};  // what the stages below share
  if (scenario.def().safety.barrier) {
    for (std::size_t i = 0; i < robots.size(); ++i) fixed_[i] = robots.alive[i] ? 0 : 1;
    if (!barrier_.filter(robots.pose, twists_, barrier_stats_, context)) ++events_.barrier_failures;
  }
  count_violations(robots.pose, twists_, profile, violations_, violation_scratch_, context);
  std::copy(robots.pose.begin(), robots.pose.end(), previous_poses_.begin());
  step_unicycles(robots.pose, twists_, profile, headings_);
  apply_energy(scenario, world_, previous_poses_, distance_m_, events_);
  resolve_arrivals(scenario, world_, events_);
  ++world_.iteration;
#if ENDURE_ASSERTS_ON
  assert_invariants(scenario, world_);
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
