// Agents: a distributed policy written as one object per robot. An agent sees only its
// AgentView: its own robot as the robot senses itself, the static model (scenario and planner),
// the messages that reached it over the communication graph, its current neighbours and the
// stations' service status. Nothing in the view names another robot's true state or a
// station's occupancy: what an agent knows of others it learns from their messages.
//
// What a robot can know of the stations (docs/paper-map.md, "Station status is global
// knowledge"): whether each is in service, as the stations report it over a channel of their
// own; and, of its own charge, whether its station has given it the pad (the station calls the
// robot it serves). Who else charges, queues or heads where it learns only from records.
//
// AgentHost (agent_host.hpp) runs one agent per robot over the one message network. This header
// also holds the simplest kind of agent, `Agent`, for policies written outside endure: each
// iteration it decides once and fills the record its robot broadcasts (policy/robot_records.hpp),
// and what it hears at iteration t was written at t-1 or before.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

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
  BinId bin;            ///< where it delivers its load (chosen at pick-up)
  Detour detour = Detour::kNone;
  Vec2 detour_goal_m;
  bool holds_pad = false;  ///< its charge station has given it the pad (charging or called)
};

/// Everything one agent may read in one iteration.
struct AgentView {
  std::size_t self;          ///< the robot's index
  std::int64_t iteration;    ///< the current iteration (time is iteration * dt_s)
  const Scenario& scenario;  ///< the static model: sites, stations, parameters
  const PathPlanner& planner;
  const OwnRobot& own;
  /// Record agents: the freshest record it holds of each robot it has heard of, by robot id,
  /// its own included (RobotRecord::stamp says when its writer wrote it). Empty for agents
  /// that keep what they hear themselves.
  std::span<const HeardRecord> heard;
  /// The robots within communication range now, ascending.
  std::span<const std::int32_t> neighbours;
  /// Per station, 1 while it is in service (the stations' own status report).
  std::span<const std::uint8_t> stations_in_service;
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

/// A distributed policy of the agents `make_agent` builds, hosted by AgentHost with a record
/// book per robot.
std::unique_ptr<Policy> make_agent_policy(std::string name, const PolicySetup& setup,
                                          const AgentFactory& make_agent);

/// Registers a distributed policy made of the agents `make_agent` builds (register_policy
/// with kind kDistributed and a make_agent_policy factory).
void register_agent_policy(PolicyInfo info, AgentFactory make_agent);

}  // namespace endure
