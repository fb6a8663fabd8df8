// Deadlocks (paper Sec. 2.3): the agent's detection and escape, and the world's count of the
// deadlocks resolved (metrics only: robots cannot know it, and no decision reads it).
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

void EnergyAwareAgent::detect_deadlock(const AgentView& view, Command& command) {
  const ScenarioDef& def = view.scenario.def();
  const std::int64_t now = view.iteration;
  if (!def.policy.deadlock_avoidance || !is_moving(view.own.state) ||
      command.kind != Command::Kind::kKeep) {
    close_since_.clear();
    return;
  }
  const Vec2 p = view.own.pose.position();
  const auto hold_iterations =
      static_cast<std::int64_t>(std::ceil(def.policy.deadlock_time_s / def.dt_s));
  // The robots too close now, each with the iteration it came too close (kept from last
  // iteration's list if it was already there); robots no longer close drop out.
  std::vector<CloseSince>& near = near_;
  near.clear();
  for (std::int32_t k32 : view.neighbours) {
    const auto k = static_cast<std::size_t>(k32);
    const RobotRecord& rec = book_.known(k);
    if (!is_fresh(rec, now) || !is_moving(rec.state) ||
        distance(p, rec.position_m) >= def.policy.deadlock_distance_m)
      continue;
    const auto before = std::find_if(close_since_.begin(), close_since_.end(),
                                     [&](const CloseSince& c) { return c.robot == k32; });
    const std::int64_t since = before != close_since_.end() ? before->since : now;
    near.push_back({k32, since});
    if (now - since < hold_iterations) continue;
    // Deadlocked (paper Sec. 2.3). Two robots that both back away meet again on the same line
    // (a robot called to a pad and one leaving it, in a corner, did so until the caller ran
    // dry), so only one escapes: the one without right of way (see right_of_way()) yields,
    // moving away from the other plus a random angle around a step aside (perpendicular to the
    // line between them, on the side the walls cut short less), for escape_time_s. The
    // other keeps its way.
    const bool yields =
        right_of_way(rec.state, rec.energy_pct, k, view.own.state, view.own.energy_pct, self_);
    deadlock_with_ = k32;
    close_since_.clear();
    if (!yields) return;
    const double escape_s = def.policy.escape_time_s;
    const double reach_m = cruise_speed_mps(view.scenario, self_) * escape_s;
    const double noise =
        noise_.uniform(-def.policy.deadlock_noise_rad, def.policy.deadlock_noise_rad);
    const Vec2 away = p - rec.position_m;
    const Vec2 goal = sidestep_goal(p, std::atan2(away.y, away.x), noise, reach_m, def.arena);
    command = Command::escape(goal, static_cast<std::int64_t>(std::ceil(escape_s / def.dt_s)));
    return;
  }
  std::swap(close_since_, near);
}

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

}  // namespace endure
