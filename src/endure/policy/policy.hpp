// The Policy interface: every allocation policy (greedy baseline, energy-aware, cbaa, centralized)
// is a sibling behind it, and one conformance suite runs them all (tests/policy/).
// A policy reads the world through PolicyView and answers with one Command per robot; only the
// simulation applies commands, so a policy can decide but never move a treasure.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "endure/world/command.hpp"

namespace endure {

class Scenario;
class PathPlanner;
class Model;
struct WorldState;
struct CommGraph;

/// Read-only view handed to a policy each iteration.
struct PolicyView {
  const Scenario& scenario;
  const WorldState& world;
  const CommGraph& graph;
  const PathPlanner& planner;
};

/// Counters a policy reports (messages, auction rounds, deadlocks...). Keys are metric names.
using PolicyCounters = std::map<std::string, double>;

class Policy {
 public:
  virtual ~Policy() = default;
  /// The registry name ("greedy", "energy-aware", ...).
  virtual std::string_view name() const = 0;
  /// Fills `commands` (already sized to the robot count, all kKeep) for this iteration.
  virtual void decide(const PolicyView& view, std::vector<Command>& commands) = 0;
  /// Cumulative counters for the run summary; policies add their own keys.
  virtual PolicyCounters counters() const { return {}; }
};

/// A whole-world policy: one planner for the team that reads the true state of every robot and
/// site through PolicyView (greedy, centralized). A distributed policy is an AgentHost
/// (agent_host.hpp), whose agents see only their AgentView.
class WholeWorldPolicy : public Policy {};

/// How a policy decides: each robot from what it knows and hears (distributed), or one planner
/// for the whole team from the true world state (whole-world).
enum class PolicyKind { kDistributed, kWholeWorld };

/// "distributed" or "whole-world".
std::string_view to_string(PolicyKind kind);

/// One row of the policy table: what `policy.name` may say, and what `--help` and the docs show.
struct PolicyInfo {
  std::string name;         ///< the value of policy.name, e.g. "energy-aware"
  std::string description;  ///< one line
  PolicyKind kind = PolicyKind::kDistributed;
  /// Full scenario keys the policy reads (e.g. "policy.value_weight"); each must exist.
  std::vector<std::string> parameter_keys;
};

/// What a policy is made from: the run's static model (scenario, planner, profile; built once,
/// outliving the policy) and the run's seed (which keys its random streams).
struct PolicySetup {
  const Model& model;
  std::uint64_t seed;
};

using PolicyFactory = std::function<std::unique_ptr<Policy>(const PolicySetup& setup)>;

/// Adds a policy to the table, after the built-in ones. From then on `policy.name = info.name`
/// validates, `make_policy` builds it and it is listed in the table. Call it before starting
/// runs (it is thread-safe, but a run started earlier does not see it). Throws
/// std::invalid_argument for an empty or taken name, no factory, or a parameter key that is
/// not a scenario key.
void register_policy(PolicyInfo info, PolicyFactory factory);

/// The policy table: the built-in policies in documentation order, then registered ones.
std::vector<PolicyInfo> policy_table();

/// The names of policy_table(), in its order.
std::vector<std::string> policy_names();

/// Whether `name` is in the policy table.
bool is_policy_name(std::string_view name);

/// A new policy for one run. Throws std::invalid_argument for a name not in the table
/// (validate() rejects such names first).
std::unique_ptr<Policy> make_policy(std::string_view name, const Model& model, std::uint64_t seed);

}  // namespace endure
