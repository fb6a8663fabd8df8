// Simulation: owns the Model (scenario, planner, profile), the WorldState, the Policy and the
// per-run buffers, and advances the world one Robotarium iteration (0.033 s) at a time.
// Simulation::step() is the whole loop on one screen (design.md); each stage is a free function
// that can be tested alone.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "endure/comms/comm_graph.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/motion/robotarium.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/policy/policy.hpp"
#include "endure/safety/barrier.hpp"
#include "endure/safety/energy_sufficiency.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/events.hpp"
#include "endure/world/faults.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

class Simulation {
 public:
  /// A run of `scenario` under policy `policy_name` with random streams keyed by `seed`.
  Simulation(Scenario scenario, std::string_view policy_name, std::uint64_t seed);
  /// The same, with a policy made by `make` (one not in the policy table, e.g. a learning
  /// environment's actions: env/foraging_env.hpp).
  Simulation(Scenario scenario, const PolicyFactory& make, std::uint64_t seed);

  /// One iteration: faults, graph, decisions, energy sufficiency, goals, barrier, motion,
  /// energy, arrivals; then, in debug and sanitizer builds, every world invariant
  /// (world/invariants.hpp).
  void step();

  const Model& model() const { return *model_; }
  const Scenario& scenario() const { return model_->scenario(); }
  const WorldState& world() const { return world_; }
  const StepEvents& events() const { return events_; }
  const CommGraph& graph() const { return graph_; }
  const PathPlanner& planner() const { return model_->planner(); }
  const Policy& policy() const { return *policy_; }
  const ViolationCounts& violations() const { return violations_; }
  const BarrierStats& barrier_stats() const { return barrier_stats_; }
  /// What the energy-sufficiency layer overrode (all zero when safety.energy_sufficiency is off).
  const SufficiencyStats& sufficiency_stats() const { return sufficiency_.stats(); }
  /// Unicycle commands sent to the robots in the last step (after the barrier).
  const std::vector<Twist>& twists() const { return twists_; }
  /// Distance travelled by each robot so far (m).
  const std::vector<double>& distance_m() const { return distance_m_; }
  std::uint64_t seed() const { return seed_; }

 private:
  std::shared_ptr<const Model> model_;  ///< on the heap: the policy keeps a reference to it
  std::uint64_t seed_;
  WorldState world_;
  UnicycleBarrier barrier_;
  EnergySufficiencyFilter sufficiency_;
  std::unique_ptr<Policy> policy_;
  FaultSchedule faults_;
  // Per-iteration buffers, kept to avoid allocation in the loop.
  NearPairs near_pairs_;  // robots within the communication range, found once per step
  NearPairFinder near_finder_;
  CommGraph graph_;
  std::vector<Command> commands_;
  std::vector<Twist> twists_;
  std::vector<Heading> headings_;  // of the poses, shared by every stage of a step
  std::vector<Pose> previous_poses_;
  std::vector<std::uint8_t> fixed_;
  std::vector<double> distance_m_;
  StepEvents events_;
  ViolationCounts violations_;
  BarrierStats barrier_stats_;
  ViolationScratch violation_scratch_;
};

/// Stage: the nominal unicycle command of every robot toward its current target (through the
/// path planner's next waypoint when there are obstacles), with the scenario's controller, capped
/// at each robot's own speed limit. Robots with no target (idle, charging, dead) get zero.
void track_goals(const Scenario& scenario, const WorldState& world, const PathPlanner& planner,
                 const RobotariumProfile& profile, std::span<const Heading> headings,
                 std::vector<Twist>& twists);

}  // namespace endure
