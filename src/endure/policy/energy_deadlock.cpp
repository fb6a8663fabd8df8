// Deadlocks (paper Sec. 2.3): the world's count of the deadlocks agents detected and resolved
// (metrics only: robots cannot know it, and no decision reads it). Detection and escape are
// agent_rules.cpp's DeadlockWatch.
#include "endure/policy/energy_aware.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/comms/comm_graph.hpp"
#include "endure/energy/energy.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/deadlock_rules.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

void DeadlockMonitor::observe(const PolicyView& view,
                              std::vector<std::pair<std::int32_t, std::int32_t>>& pairs) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const std::int64_t now = view.world.iteration;
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  const auto escape_iterations =
      static_cast<std::int64_t>(std::ceil(def.policy.escape_time_s / def.dt_s));
  const auto hold_iterations =
      static_cast<std::int64_t>(std::ceil(def.policy.deadlock_time_s / def.dt_s));
  for (const auto& [a, b] : pairs)
    pending_.push_back({a, b, now + escape_iterations, now + escape_iterations + hold_iterations});
  detected_ += static_cast<std::int64_t>(pairs.size());
  std::erase_if(pending_, [&](const Pending& d) {
    if (now < d.check_from) return false;
    const auto a = static_cast<std::size_t>(d.a), b = static_cast<std::size_t>(d.b);
    const bool apart =
        distance(r.pose[a].position(), r.pose[b].position()) >= def.policy.deadlock_distance_m;
    if (apart || !is_moving(r.state[a]) || !is_moving(r.state[b])) {
      ++resolved_;
      return true;
    }
    return now > d.check_until;
  });
}

void DeadlockMonitor::add_counters(PolicyCounters& total) const {
  total["deadlocks_detected"] = static_cast<double>(detected_);
  total["deadlocks_resolved"] = static_cast<double>(resolved_);
}

}  // namespace endure
