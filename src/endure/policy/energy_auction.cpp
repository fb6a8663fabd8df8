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
  const Vec2 p = view.own.pose.position();
  view.scenario.treasures_within(p, energy_reach_m(view.scenario, self_, view.own.energy_pct),
                                 treasures_near_);
  evaluate_treasure_list(view.scenario, view.planner, self_, p, view.own.energy_pct, wait_pct_,
                         treasures_near_, options_);
  // Only feasible options are kept: an infeasible one is never bid on, and a claim on it is
  // dropped as one on a site out of reach is (option_slot -1), so the auction is unchanged while
  // every pass over the options reads a fraction of them.
  std::erase_if(options_, [](const TreasureOption& o) { return !o.feasible; });
  options_scored_ = true;
}

bool EnergyAwareAgent::is_bidding(const AgentView& view) const {
  // Bidders: robots heading to a treasure, and idle ones; with connectivity maintenance an idle
  // robot that is cut off reconnects first (paper Sec. 2.4) and bids once it hears the others.
  if (view.own.carrying.valid()) return false;
  if (view.own.task.kind == Task::Kind::kTreasure) return true;
  if (view.own.task.kind != Task::Kind::kNone || view.own.detour == Detour::kReconnect)
    return false;
  return !view.scenario.def().policy.connectivity_maintenance || closest_unheard(view) < 0;
}

bool EnergyAwareAgent::auction_step(const AgentView& view) {
  const std::int64_t now = view.iteration;
  if (!bidding_) return false;
  const std::size_t treasures = options_.size();
  std::vector<std::uint8_t>& allowed = allowed_;
  allowed.assign(treasures, 1);
  bool heard_anyone = false;
  for_each_other(book_, self_, [&](std::size_t k, const RobotRecord& rec) {
    if (!is_fresh(rec, now)) return;
    heard_anyone = true;
    if (!rec.claim.valid() || rec.state == RobotState::kDead) return;
    const std::int64_t m = option_slot(rec.claim);  // out of reach: not competing for it
    if (m >= 0 && beats(rec.bid_utility, k, options_[static_cast<std::size_t>(m)].utility, self_))
      allowed[static_cast<std::size_t>(m)] = 0;
  });
  const TreasureId before = claim_;
  if (claim_.valid()) {
    const std::int64_t m = option_slot(claim_);
    if (m < 0 || !allowed[static_cast<std::size_t>(m)] ||
        !options_[static_cast<std::size_t>(m)].feasible)
      claim_ = TreasureId{};  // outbid (or no longer affordable): exclude it and bid again
  }
  if (!claim_.valid()) {
    const std::int64_t b = best_option(options_, allowed);
    if (b >= 0) {
      claim_ = options_[static_cast<std::size_t>(b)].treasure;
      if (!heard_anyone) ++self_assignments_;
    }
  }
  claim_utility_ =
      claim_.valid() ? options_[static_cast<std::size_t>(option_slot(claim_))].utility : 0.0;
  if (claim_ != before) ++claim_changes_;
  return claim_ != before;
}

}  // namespace endure
