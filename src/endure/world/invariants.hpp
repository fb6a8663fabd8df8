// The world's invariants in one place: what must hold after every iteration, whatever
// the policy commands. Simulation::step() asserts them in debug and sanitizer builds
// (ENDURE_ASSERTS_ON); the soak test checks them explicitly in any build.
#pragma once

#include <string>
#include <vector>

#include "endure/world/world_state.hpp"

namespace endure {

class Scenario;

/// One broken invariant: which one (`name`, a stable identifier) and where (`detail`, with the
/// robot, station or site index and the offending values).
struct BrokenInvariant {
  /// finite_pose, energy_range, one_state, station_service, claims, delivered_value.
  std::string name;
  std::string detail;
};

/// Every invariant that `world` breaks; empty when all hold. Allocates only when one is broken.
///   finite_pose      every pose is finite
///   energy_range     every battery is finite and within [0, E_max] of its robot
///   one_state        every robot is in exactly one valid state, dead iff not alive
///   station_service  a station serves at most one robot, and only a living one bound for it;
///                    a robot waits in at most one queue once; an out-of-service station serves
///                    and queues nobody
///   claims           tasks, loads and states agree (carrying implies fetching that treasure, a
///                    charging state implies a charge task, the dead hold nothing)
///   delivered_value  the delivered totals equal the sums over sites of delivered treasures and
///                    their values, and every pick-up is delivered, dropped, lost or carried
std::vector<BrokenInvariant> check_invariants(const Scenario& scenario, const WorldState& world);

/// Prints every broken invariant to stderr and aborts if there is one. For debug builds.
void assert_invariants(const Scenario& scenario, const WorldState& world);

}  // namespace endure
