// Deadlock detection and escape (paper Sec. 2.3) and connectivity maintenance (paper Sec. 2.4)
// for record-based agents.
#include "endure/policy/agent_rules.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "endure/energy/energy.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/policy/deadlock_rules.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"

namespace endure {

bool gather_claims(const RecordBook& book, std::size_t self, std::int64_t now,
                   std::vector<HeardClaim>& out) {
  out.clear();
  bool heard_anyone = false;
  for_each_other(book, self, [&](std::size_t k, const RobotRecord& rec) {
    if (!is_fresh(rec, now)) return;
    heard_anyone = true;
    if (!rec.claim.valid() || rec.state == RobotState::kDead) return;
    out.push_back({static_cast<std::int32_t>(rec.claim.index()), static_cast<std::int32_t>(k),
                   rec.bid_utility});
  });
  std::sort(out.begin(), out.end(),
            [](const HeardClaim& a, const HeardClaim& b) { return a.site < b.site; });
  return heard_anyone;
}

bool among_fullest(const AgentView& view, const RecordBook& book, std::size_t self,
                   std::int64_t work_robots, bool rank_at_start) {
  const double own = view.own.energy_pct;
  const auto fuller_than_self = [&](std::size_t k, double energy_pct) {
    return energy_pct > own || (energy_pct == own && k < self);
  };
  std::int64_t fuller = 0, heard = 1;
  if (view.iteration == 0 && rank_at_start) {
    for (std::size_t k = 0; k < view.scenario.robot_count(); ++k)
      if (k != self && fuller_than_self(k, view.scenario.robot(k).initial_energy_pct)) ++fuller;
    return fuller < work_robots;
  }
  for_each_other(book, self, [&](std::size_t k, const RobotRecord& rec) {
    if (!is_fresh(rec, view.iteration) || !is_believed_alive(rec)) return;
    ++heard;
    if (fuller_than_self(k, rec.energy_pct)) ++fuller;
  });
  return heard <= work_robots || fuller < work_robots;
}

double finish_delivery_pct(const AgentView& view, std::size_t self) {
  const ScenarioDef& def = view.scenario.def();
  const RobotParamsDef& params = view.scenario.robot(self);
  const Vec2 p = view.own.pose.position();
  const Vec2 bin = def.sites.bins[view.own.bin.index()].position_m;
  const double speed = cruise_speed_mps(view.scenario, self);
  const StationId after = nearest_station(view.scenario, bin);
  return travel_energy_pct(params, view.planner.path_length_m(p, bin), speed, def.dt_s, true) +
         travel_energy_pct(
             params, view.planner.path_length_m(bin, def.sites.stations[after.index()].position_m),
             speed, def.dt_s, false) +
         def.policy.arrival_reserve_pct;
}

std::span<const HeardClaim> claims_on(std::span<const HeardClaim> claims, std::int32_t site) {
  const auto first =
      std::lower_bound(claims.begin(), claims.end(), site,
                       [](const HeardClaim& c, std::int32_t j) { return c.site < j; });
  auto last = first;
  while (last != claims.end() && last->site == site) ++last;
  return {first, last};
}

std::int32_t DeadlockWatch::check(const AgentView& view, const RecordBook& book, std::size_t self,
                                  Command& command) {
  const ScenarioDef& def = view.scenario.def();
  const std::int64_t now = view.iteration;
  if (!def.policy.deadlock_avoidance || !is_moving(view.own.state) ||
      command.kind != Command::Kind::kKeep) {
    close_since_.clear();
    return -1;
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
    const RobotRecord& rec = book.known(k);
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
        right_of_way(rec.state, rec.energy_pct, k, view.own.state, view.own.energy_pct, self);
    close_since_.clear();
    if (!yields) return k32;
    const double escape_s = def.policy.escape_time_s;
    const double reach_m = cruise_speed_mps(view.scenario, self) * escape_s;
    const double noise =
        noise_.uniform(-def.policy.deadlock_noise_rad, def.policy.deadlock_noise_rad);
    const Vec2 away = p - rec.position_m;
    const Vec2 goal = sidestep_goal(p, std::atan2(away.y, away.x), noise, reach_m, def.arena);
    command = Command::escape(goal, static_cast<std::int64_t>(std::ceil(escape_s / def.dt_s)));
    return k32;
  }
  std::swap(close_since_, near);
  return -1;
}

std::int32_t Reconnector::closest_unheard(const AgentView& view, const RecordBook& book,
                                          std::size_t self) const {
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
  for_each_other(book, self, [&](std::size_t k, const RobotRecord& rec) {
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

void Reconnector::maintain(const AgentView& view, const RecordBook& book, std::size_t self,
                           bool has_claim, Command& command) {
  const ScenarioDef& def = view.scenario.def();
  const std::int64_t now = view.iteration;
  if (!def.policy.connectivity_maintenance || view.own.task.kind != Task::Kind::kNone ||
      command.kind != Command::Kind::kKeep || has_claim || view.own.detour == Detour::kPark)
    return;
  const auto fresh = [&](std::size_t k) { return is_fresh(book.known(k), now); };
  const Vec2 p = view.own.pose.position();
  const std::int32_t closest = closest_unheard(view, book, self);
  std::erase_if(lost_, [&](std::int32_t k) {  // heard again: no longer lost
    return fresh(static_cast<std::size_t>(k));
  });
  if (reconnect_target_ >= 0 && fresh(static_cast<std::size_t>(reconnect_target_)))
    reconnect_target_ = -1;  // heard again: a later search for it starts afresh
  if (view.own.detour == Detour::kReconnect) {
    const bool target_heard =
        reconnect_target_ < 0 || fresh(static_cast<std::size_t>(reconnect_target_));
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
  const Vec2 goal = book.known(static_cast<std::size_t>(closest)).position_m;
  if (closest != reconnect_target_) {  // a new search; a resumed one keeps what is left
    reconnect_target_ = closest;
    const double drive_iterations = travel_iterations(
        view.planner.path_length_m(p, goal), cruise_speed_mps(view.scenario, self), def.dt_s);
    reconnect_budget_iterations_ = static_cast<std::int64_t>(
        std::ceil(2.0 * drive_iterations + def.policy.deadlock_time_s / def.dt_s));
    reconnect_spent_iterations_ = 0;
  }
  reconnect_anchor_m_ = p, reconnect_anchor_spent_ = reconnect_spent_iterations_;
  command = Command::reconnect(goal);
  ++reconnections_started_;
}

}  // namespace endure
