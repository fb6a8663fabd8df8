// Agents: a distributed policy written as one object per robot. An agent sees only its
// AgentView: its own robot as the robot senses itself, the static scenario and planner, the
// records that reached it over the communication graph, and its current neighbours. Nothing in
// the view names another robot's true state or a station's state.
//
// AgentPolicy hosts one agent per robot. Each iteration, every alive robot's agent decides and
// fills the record its robot broadcasts; then the records travel comms.rounds_per_iteration
// exchange rounds over the graph (comms/message_network.hpp: hop by hop, with loss, delay and the
// record horizon), so what an agent hears at iteration t was written at t-1 or before.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "endure/comms/message_network.hpp"
#include "endure/core/vec2.hpp"
#include "endure/policy/policy.hpp"
#include "endure/policy/robot_records.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

/// One robot as it senses itself: pose, battery, what it is doing, what it carries.
struct OwnRobot {
  Pose pose;
  double energy_pct = 0.0;
  RobotState state = RobotState::kIdle;
  Task task;
  TreasureId carrying;  ///< the site its load came from, or invalid
};

/// Everything one agent may read in one iteration.
struct AgentView {
  std::size_t self;          ///< the robot's index
  std::int64_t iteration;    ///< the current iteration (time is iteration * dt_s)
  const Scenario& scenario;  ///< the static model: sites, stations, parameters
  const PathPlanner& planner;
  OwnRobot own;
  /// The freshest record it holds of each robot it has heard of, by robot id, its own
  /// included (RobotRecord::stamp says when its writer wrote it).
  std::span<const HeardRecord> heard;
  /// The robots within communication range now, ascending.
  std::span<const std::int32_t> neighbours;
};

class Agent {
 public:
  virtual ~Agent() = default;
  /// This iteration's command for the agent's robot. `broadcast` comes filled with the robot's
  /// own record (stamp, position, energy, state, station and charge target of a charge task);
  /// the agent may set its claim and bid_utility. The host sends it after every agent decided.
  virtual Command decide(const AgentView& view, RobotRecord& broadcast) = 0;
  /// The agent's own counters (summed over agents into the run summary).
  virtual PolicyCounters counters() const { return {}; }
};

/// Builds the agent of robot `robot` for one run.
using AgentFactory =
    std::function<std::unique_ptr<Agent>(const PolicySetup& setup, std::size_t robot)>;

/// A distributed policy: one agent per robot and the message network between them. Counts
/// the network's messages, bytes, drops and exchange rounds.
class AgentPolicy final : public Policy {
 public:
  AgentPolicy(std::string name, const PolicySetup& setup, const AgentFactory& make_agent);
  std::string_view name() const override { return name_; }
  void decide(const PolicyView& view, std::vector<Command>& commands) override;
  PolicyCounters counters() const override;

 private:
  std::string name_;
  MessageNetwork<SentRecord> network_;
  std::vector<RecordBook> books_;  ///< what each robot has heard
  std::vector<std::unique_ptr<Agent>> agents_;
  std::int64_t rounds_per_iteration_;
};

/// Registers a distributed policy made of the agents `make_agent` builds (register_policy
/// with kind kDistributed and an AgentPolicy factory).
void register_agent_policy(PolicyInfo info, AgentFactory make_agent);

}  // namespace endure
