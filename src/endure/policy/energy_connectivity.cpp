// Connectivity maintenance (paper Sec. 2.4): an idle agent cut off from robots it believes
// alive drives to the last known position of the closest one until it hears it again, and
// gives up on a robot it cannot find there.
#include "endure/policy/energy_aware.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/comms/comm_graph.hpp"
#include "endure/energy/energy.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

std::int32_t EnergyAwareAgent::closest_unheard(const AgentView& view) const {
  // Cut off: a robot it believes alive (and has not given up on) has not been heard lately.
  // While it still hears others, only a lost neighbour counts: one last heard within comm range
  // of where it is now. Paper Sec. 2.4 drives to "the previously-closest robot", assumed still
  // within one comm radius of its last position. Chasing a robot across the arena while
  // connected to the rest (with the paper's 1 m range, one charging at the far station) costs
  // about a tenth of the team's time on the paper scenario.
  // Heard by no one, it goes after the closest robot wherever that was last heard.
  const std::int64_t now = view.iteration;
  const Vec2 p = view.own.pose.position();
  const double range_m = view.scenario.def().comms.comm_range_m;
  bool hears_anyone = false;
  std::int32_t closest = -1;
  double closest_m = std::numeric_limits<double>::infinity();
  for_each_other(book_, self_, [&](std::size_t k, const RobotRecord& rec) {
    if (is_fresh(rec, now)) {
      hears_anyone = true;
      return;
    }
    if (!is_believed_alive(rec) ||
        std::binary_search(lost_.begin(), lost_.end(), static_cast<std::int32_t>(k)))
      return;
    const double d = distance(p, rec.position_m);
    if (d < closest_m) closest = static_cast<std::int32_t>(k), closest_m = d;
  });
  return hears_anyone && closest_m > range_m ? -1 : closest;
}

void EnergyAwareAgent::maintain_connectivity(const AgentView& view, Command& command) {
  const ScenarioDef& def = view.scenario.def();
  const std::int64_t now = view.iteration;
  if (!def.policy.connectivity_maintenance || view.own.task.kind != Task::Kind::kNone ||
      command.kind != Command::Kind::kKeep || claim_.valid() || view.own.detour == Detour::kPark)
    return;
  const Vec2 p = view.own.pose.position();
  const std::int32_t closest = closest_unheard(view);
  std::erase_if(lost_, [&](std::int32_t k) {  // heard again: no longer lost
    return fresh(static_cast<std::size_t>(k), now);
  });
  if (reconnect_target_ >= 0 && fresh(static_cast<std::size_t>(reconnect_target_), now))
    reconnect_target_ = -1;  // heard again: a later search for it starts afresh
  if (view.own.detour == Detour::kReconnect) {
    const bool target_heard =
        reconnect_target_ < 0 || fresh(static_cast<std::size_t>(reconnect_target_), now);
    if (closest < 0 || target_heard) {
      command = Command::release();  // reconnected: rejoin the auction
      reconnect_target_ = -1;
      return;
    }
    // Reached the last known position and still unheard: give up on that robot. Also when
    // the search has taken twice as long as the drive should, or has not moved
    // deadlock_distance_m in deadlock_time_s: a robot that failed there still occupies the
    // spot, and failed robots on the way block it for good.
    ++reconnect_spent_iterations_;
    if (distance(p, reconnect_anchor_m_) >= def.policy.deadlock_distance_m)
      reconnect_anchor_m_ = p, reconnect_anchor_spent_ = reconnect_spent_iterations_;
    const bool stalled =
        static_cast<double>(reconnect_spent_iterations_ - reconnect_anchor_spent_) * def.dt_s >=
        def.policy.deadlock_time_s;
    if (distance(p, view.own.detour_goal_m) > def.sites.arrival_radius_m && !stalled &&
        reconnect_spent_iterations_ < reconnect_budget_iterations_)
      return;
    lost_.insert(std::upper_bound(lost_.begin(), lost_.end(), reconnect_target_),
                 reconnect_target_);
    command = Command::release();
    reconnect_target_ = -1;
    return;
  }
  if (closest < 0) return;
  const Vec2 goal = book_.known(static_cast<std::size_t>(closest)).position_m;
  if (closest != reconnect_target_) {  // a new search; a resumed one keeps what is left
    reconnect_target_ = closest;
    const double drive_iterations = travel_iterations(
        view.planner.path_length_m(p, goal), cruise_speed_mps(view.scenario, self_), def.dt_s);
    reconnect_budget_iterations_ = static_cast<std::int64_t>(
        std::ceil(2.0 * drive_iterations + def.policy.deadlock_time_s / def.dt_s));
    reconnect_spent_iterations_ = 0;
  }
  reconnect_anchor_m_ = p, reconnect_anchor_spent_ = reconnect_spent_iterations_;
  command = Command::reconnect(goal);
  ++reconnections_started_;
}

}  // namespace endure
