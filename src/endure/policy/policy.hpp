// The Policy interface: every allocation policy (greedy baseline, energy-aware, cbaa, centralized)
// is a sibling behind it, and one conformance suite runs them all (tests/policy/).
// A policy reads the world through PolicyView and answers with one Command per robot; only the
// simulation applies commands, so a policy can decide but never move a treasure.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "endure/world/command.hpp"

namespace endure {

class Scenario;
class PathPlanner;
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

/// Names accepted by make_policy, in documentation order.
const std::vector<std::string>& policy_names();

/// A new policy for one run. `seed` keys its random streams. Throws std::invalid_argument for
/// an unknown name (validate() rejects unknown names first).
std::unique_ptr<Policy> make_policy(std::string_view name, const Scenario& scenario,
                                    std::uint64_t seed);

}  // namespace endure
