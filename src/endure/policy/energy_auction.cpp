// The energy-aware agent's side of the auction (paper eq. 2, Algorithm 2): it scores the sites
// within its energy reach, and bids its best feasible site that no fresh record it holds claims
// with a better bid (ties: the lower id); outbid, it excludes that site and bids again.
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

namespace {

// (utility, lower id) order of bids: true if bid a beats bid b.
bool beats(double utility_a, std::size_t id_a, double utility_b, std::size_t id_b) {
  return utility_a > utility_b || (utility_a == utility_b && id_a < id_b);
}

}  // namespace

void EnergyAwareAgent::score_options(const AgentView& view) {
  // Sites are scored nearest first, only as far as a question needs (NearestSites): the same
  // options as scoring every site within reach and keeping the feasible ones.
  sites_.start(view.scenario, view.planner, self_, view.own.pose.position(), view.own.energy_pct,
               wait_pct_, bound_);
  options_scored_ = true;
}

bool EnergyAwareAgent::is_bidding(const AgentView& view) const {
  // Bidders: robots heading to a treasure, and idle ones; with connectivity maintenance an idle
  // robot that is cut off reconnects first (paper Sec. 2.4) and bids once it hears the others.
  if (view.own.carrying.valid()) return false;
  if (view.own.task.kind == Task::Kind::kTreasure) return true;
  if (view.own.task.kind != Task::Kind::kNone || view.own.detour == Detour::kReconnect || !on_duty_)
    return false;
  return !view.scenario.def().policy.connectivity_maintenance ||
         reconnector_.closest_unheard(view, book_, self_) < 0;
}

bool EnergyAwareAgent::on_duty(const AgentView& view) const {
  // The stations can keep only work_robots_ robots working (the rest idling): the fullest ones
  // it hears work; the others rest beside a station and charge by Algorithm 1 as robots with no
  // feasible task do. A robot holding a claim keeps it until it has fetched it.
  if (work_robots_ >= static_cast<std::int64_t>(view.scenario.robot_count()) || claim_.valid() ||
      view.own.task.kind == Task::Kind::kTreasure)
    return true;
  // Ranked by what it hears from the first iteration on: ranking iteration 0 by the starting
  // energies, as booking does, cost energy-aware value and robots on the suite.
  return among_fullest(view, book_, self_, work_robots_, false);
}

bool EnergyAwareAgent::auction_step(const AgentView& view) {
  const std::int64_t now = view.iteration;
  if (!bidding_) return false;
  // The claims of others it trusts (fresh, by robots not dead), by site.
  const bool heard_anyone = gather_claims(book_, self_, now, claims_);
  // A site it may bid on: no claim it trusts beats its own bid there.
  const auto allowed = [&](const TreasureOption& o) {
    for (const HeardClaim& c : claims_on(claims_, static_cast<std::int32_t>(o.treasure.index())))
      if (beats(c.bid, static_cast<std::size_t>(c.robot), o.utility, self_)) return false;
    return true;
  };
  const TreasureId before = claim_;
  claim_utility_ = 0.0;
  if (claim_.valid()) {
    const TreasureOption* held = sites_.option(claim_);
    if (held == nullptr || !allowed(*held))
      claim_ = TreasureId{};  // outbid (or no longer affordable): exclude it and bid again
    else
      claim_utility_ = held->utility;
  }
  if (!claim_.valid()) {
    const TreasureOption* best = sites_.best(allowed);
    if (best != nullptr) {
      claim_ = best->treasure;
      claim_utility_ = best->utility;
      if (!heard_anyone) ++self_assignments_;
    }
  }
  if (claim_ != before) ++claim_changes_;
  return claim_ != before;
}

}  // namespace endure
