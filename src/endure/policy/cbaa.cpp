// Design note. CBAA (Choi, Brunet and How 2009) alternates a bundle phase and a consensus phase:
//   bundle: an agent holding no task bids c_ij on its best treasure j among those where c_ij
//     beats its winning-bid list (c_ij > y_j, ties to the lower id), writing y_j = c_ij, z_j = i;
//   consensus: each message round, every agent max-merges the (y, z) lists of its neighbours;
//     an agent that finds itself outbid (z_j != i) releases j and bids again.
// The paper's CBAA assigns a fixed task set once; the sites here are persistent and robots die
// or drift out of range, so each entry carries two additions (docs say why):
//   - an epoch: when the winner picks its treasure up (or gives it up to go charge) it writes an
//     empty entry with epoch + 1, and a higher epoch always wins the merge, so the site is
//     auctioned afresh; within one epoch the highest fresh bid wins (ties: lower id);
//   - a confirmation stamp: the winner re-stamps its bid every iteration; a bid unconfirmed for
//     kCbaaStaleIterations counts as no bid, so a dead or cut-off winner does not block a site.
//     A cut-off robot therefore assigns itself; on reconnection the merge keeps one winner and
//     the loser re-bids.
// Lists travel over the message network (comms/message_network.hpp: one hop per round, loss,
// delay, horizon), comms.rounds_per_iteration rounds per iteration: every agent sends its
// list to each neighbour in an iteration's first round, and in later rounds only if it changed.
//
// Sparse lists. A site nobody has bid on has the default entry (epoch 0, no winner), and merging
// a default entry never changes one, so an agent stores only the entries it has heard, sorted by
// site, and sends only those: the same outcome as full lists. An agent scores only the sites
// within its energy reach (energy_reach_m); a site beyond it has an infeasible option, so no bid
// changes. With a record horizon H each entry counts the edges it has crossed since its writer
// (the bidder, or the winner releasing it) wrote it and is relayed only while that count is below
// H, and entries unrefreshed for kCbaaForgetIterations are forgotten: what an agent holds and
// sends is then bounded by the bids written within H hops in the last 2 s.
#include "endure/policy/cbaa.hpp"

#include <algorithm>
#include <iterator>

#include "endure/comms/comm_graph.hpp"
#include "endure/motion/model.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

namespace {

// What an agent believes of a site it holds no entry for: nobody has bid on it.
const CbaaEntry kNoEntry{};

bool site_before(const CbaaHeldEntry& e, std::int32_t treasure) {
  return e.treasure < treasure;
}

// The entry of `list` for `treasure`, or null if it holds none.
CbaaEntry* find_entry(std::vector<CbaaHeldEntry>& list, std::int32_t treasure) {
  const auto it = std::lower_bound(list.begin(), list.end(), treasure, site_before);
  return it != list.end() && it->treasure == treasure ? &it->entry : nullptr;
}

// The entry of `list` for `treasure`, inserted (the default entry) if missing.
CbaaEntry& entry_for(std::vector<CbaaHeldEntry>& list, std::int32_t treasure) {
  const auto it = std::lower_bound(list.begin(), list.end(), treasure, site_before);
  if (it != list.end() && it->treasure == treasure) return it->entry;
  return list.insert(it, CbaaHeldEntry{treasure, CbaaEntry{}})->entry;
}

std::int32_t site_of(TreasureId j) {
  return static_cast<std::int32_t>(j.index());
}

// True if the entry holds a winner who confirmed the bid recently.
bool held(const CbaaEntry& e, std::int64_t now) {
  return e.winner >= 0 && now - e.stamp <= kCbaaStaleIterations;
}

// True if a bid of `bid` by robot `id` beats entry e (CBAA: c_ij > y_j, ties to the lower id).
bool outbids(double bid, std::int32_t id, const CbaaEntry& e, std::int64_t now) {
  return !held(e, now) || bid > e.bid || (bid == e.bid && id < e.winner);
}

// Max-consensus of one entry with a neighbour's (its hops already counting the edge to here):
// returns true if `mine` changed. With `keep_shortest` (a record horizon) the same entry heard
// by a shorter way takes that hop count, so it is relayed as far as the horizon allows.
bool merge(CbaaEntry& mine, const CbaaEntry& theirs, std::int64_t now, bool keep_shortest) {
  if (theirs.epoch != mine.epoch) {
    if (theirs.epoch < mine.epoch) return false;
    mine = theirs;  // a newer auction of this site supersedes older bids
    return true;
  }
  if (theirs.winner == mine.winner) {
    if (theirs.stamp > mine.stamp) {
      mine = theirs;  // a fresher confirmation (or a newer bid) of the same winner
      return true;
    }
    if (keep_shortest && theirs.stamp == mine.stamp && theirs.bid == mine.bid &&
        theirs.hops < mine.hops) {
      mine.hops = theirs.hops;
      return true;
    }
    return false;
  }
  if (!held(theirs, now) || !outbids(theirs.bid, theirs.winner, mine, now)) return false;
  mine = theirs;
  return true;
}

}  // namespace

CbaaPolicy::CbaaPolicy(const Model& model, std::uint64_t seed)
    : agents_(model.scenario().robot_count()),
      network_(model.scenario().robot_count(), model.def().comms, seed),
      record_horizon_hops_(model.def().comms.record_horizon_hops) {}

const CbaaEntry& CbaaPolicy::belief(std::size_t i, std::size_t j) const {
  const std::vector<CbaaHeldEntry>& list = agents_[i].list;
  const auto treasure = static_cast<std::int32_t>(j);
  const auto it = std::lower_bound(list.begin(), list.end(), treasure, site_before);
  return it != list.end() && it->treasure == treasure ? it->entry : kNoEntry;
}

void CbaaPolicy::give_up_claim(std::size_t i, std::int64_t now) {
  Agent& a = agents_[i];
  if (!a.claim.valid()) return;
  CbaaEntry* e = find_entry(a.list, site_of(a.claim));
  if (e != nullptr && e->winner == static_cast<std::int32_t>(i)) {
    *e = CbaaEntry{e->epoch + 1, 0.0, now, -1, 0};  // auction the site afresh
    a.changed = true;
  }
  a.claim = TreasureId{};
  ++claim_changes_;
}

void CbaaPolicy::forget_before(std::int64_t stamp) {
  for (Agent& a : agents_)
    std::erase_if(a.list, [&](const CbaaHeldEntry& e) { return e.entry.stamp < stamp; });
}

namespace {

StationId nearest_in_service(const PolicyView& view, Vec2 p) {
  const auto& stations = view.scenario.def().sites.stations;
  StationId best;
  for (std::size_t k = 0; k < stations.size(); ++k)
    if (view.world.stations[k].in_service &&
        (!best.valid() ||
         norm_sq(stations[k].position_m - p) < norm_sq(stations[best.index()].position_m - p)))
      best = StationId{k};
  return best;
}

}  // namespace

void CbaaPolicy::start_iteration(const PolicyView& view, std::size_t i,
                                 std::vector<Command>& commands) {
  const ScenarioDef& def = view.scenario.def();
  const RobotColumns& r = view.world.robots;
  const std::int64_t now = view.world.iteration;
  Agent& a = agents_[i];
  // Only the sites within energy reach can be feasible, so only those are scored.
  const Vec2 p = r.pose[i].position();
  view.scenario.treasures_within(p, energy_reach_m(view.scenario, i, r.energy_pct[i]), a.near);
  evaluate_treasure_list(view.scenario, view.planner, i, p, r.energy_pct[i], 0.0, a.near,
                         a.options);
  if (r.carrying[i].valid()) give_up_claim(i, now);  // picked up: the task is done
  a.bidding = !r.carrying[i].valid() && r.task[i].kind != Task::Kind::kCharge;
  // The fixed threshold, checked only by an available robot (it finishes a task it holds).
  const bool available = a.bidding && r.task[i].kind == Task::Kind::kNone;
  const bool low = r.energy_pct[i] < def.policy.cbaa_low_battery_pct;
  const bool stuck = best_option(a.options) < 0 &&
                     r.energy_pct[i] < def.policy.cbaa_charge_target_pct - kCbaaTopUpMarginPct;
  // The nearest station in service (station status is known to all, docs/paper-map.md); with
  // every station out the robot carries on.
  const StationId s =
      available && (low || stuck) ? nearest_in_service(view, r.pose[i].position()) : StationId{};
  if (s.valid()) {
    give_up_claim(i, now);
    commands[i] = Command::charge(s, def.policy.cbaa_charge_target_pct);
    a.bidding = false;
    ++recharges_;
    return;
  }
  if (!a.bidding || !a.claim.valid()) return;
  CbaaEntry* e = find_entry(a.list, site_of(a.claim));
  if (e != nullptr && e->winner == static_cast<std::int32_t>(i)) {
    e->stamp = now;  // confirm the bid, so others keep trusting it
    a.changed = true;
  }
}

bool CbaaPolicy::bundle_phase(std::size_t i, std::int64_t now) {
  Agent& a = agents_[i];
  if (!a.bidding) return false;
  const auto id = static_cast<std::int32_t>(i);
  const TreasureId before = a.claim;
  if (a.claim.valid()) {
    const CbaaEntry* e = find_entry(a.list, site_of(a.claim));
    if (e == nullptr || e->winner != id) {
      a.claim = TreasureId{};  // outbid: release and bid again
      ++claim_changes_;
    }
  }
  if (a.claim.valid()) return a.claim != before;
  // Both lists ascend by site, so one walk pairs each option with the entry for its site.
  allowed_.assign(a.options.size(), 0);
  auto held_it = a.list.cbegin();
  for (std::size_t m = 0; m < a.options.size(); ++m) {
    const std::int32_t j = a.near[m];
    while (held_it != a.list.cend() && held_it->treasure < j) ++held_it;
    const CbaaEntry& e =
        held_it != a.list.cend() && held_it->treasure == j ? held_it->entry : kNoEntry;
    allowed_[m] = outbids(a.options[m].utility, id, e, now) ? 1 : 0;
  }
  const std::int64_t best = best_option(a.options, allowed_);
  if (best < 0) return a.claim != before;
  const auto m = static_cast<std::size_t>(best);
  CbaaEntry& e = entry_for(a.list, a.near[m]);
  e = CbaaEntry{e.epoch, a.options[m].utility, now, id, 0};
  a.claim = a.options[m].treasure;
  a.changed = true;
  ++claim_changes_;
  return a.claim != before;
}

void CbaaPolicy::consensus_round(const PolicyView& view) {
  // An agent sends its list when it changed since it last sent it.
  const std::int64_t now = view.world.iteration;
  network_.exchange_round(
      view.graph, view.world.robots.alive,
      [&](std::size_t k, std::vector<CbaaHeldEntry>& out) {
        Agent& a = agents_[k];
        if (!a.changed) return;
        a.changed = false;
        a.sent_claim = a.claim;
        out.insert(out.end(), a.list.begin(), a.list.end());
      },
      [&](std::size_t to, std::span<const CbaaHeldEntry> entries) { deliver(to, entries, now); });
}

void CbaaPolicy::deliver(std::size_t to, std::span<const CbaaHeldEntry> entries, std::int64_t now) {
  Agent& receiver = agents_[to];
  const bool keep_shortest = record_horizon_hops_ > 0;
  // Both lists ascend by site: merge the entries the receiver holds in place, collect the rest.
  additions_.clear();
  auto mine = receiver.list.begin();
  for (const CbaaHeldEntry& theirs : entries) {
    while (mine != receiver.list.end() && mine->treasure < theirs.treasure) ++mine;
    if (mine != receiver.list.end() && mine->treasure == theirs.treasure) {
      receiver.changed |= merge(mine->entry, theirs.entry, now, keep_shortest);
      continue;
    }
    CbaaHeldEntry added{theirs.treasure, CbaaEntry{}};
    if (merge(added.entry, theirs.entry, now, keep_shortest)) additions_.push_back(added);
  }
  if (additions_.empty()) return;
  receiver.changed = true;
  merged_.clear();
  std::merge(receiver.list.begin(), receiver.list.end(), additions_.begin(), additions_.end(),
             std::back_inserter(merged_), [](const CbaaHeldEntry& a, const CbaaHeldEntry& b) {
               return a.treasure < b.treasure;
             });
  receiver.list.swap(merged_);
}

void CbaaPolicy::decide(const PolicyView& view, std::vector<Command>& commands) {
  const RobotColumns& r = view.world.robots;
  const std::size_t n = r.size();
  const std::int64_t now = view.world.iteration;
  if (record_horizon_hops_ > 0) forget_before(now - kCbaaForgetIterations);
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.alive[i]) continue;
    start_iteration(view, i, commands);
    agents_[i].changed = true;  // each iteration opens with every list sent once
    const TreasureId before = agents_[i].claim;
    bundle_phase(i, now);
    if (agents_[i].claim != before && view.graph.neighbors_of(i).empty()) ++self_assignments_;
  }
  for (std::int64_t round = 0; round < view.scenario.def().comms.rounds_per_iteration; ++round) {
    consensus_round(view);
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i)
      if (r.alive[i]) changed |= bundle_phase(i, now);
    if (changed) ++auction_rounds_;
  }
  // A robot acts on a claim only once its neighbours have been sent it: a bid made after the
  // last round would otherwise take a site its previous winner still drives to.
  for (std::size_t i = 0; i < n; ++i) {
    const Agent& a = agents_[i];
    if (!r.alive[i] || !a.bidding || commands[i].kind != Command::Kind::kKeep) continue;
    const Task& task = r.task[i];
    const bool holds_world_claim = task.kind == Task::Kind::kTreasure;
    const TreasureId claim = a.claim == a.sent_claim ? a.claim : TreasureId{};
    if (claim.valid() && !(holds_world_claim && task.treasure == claim))
      commands[i] = Command::fetch(claim);
    else if (!claim.valid() && holds_world_claim)
      commands[i] = Command::release();
  }
}

PolicyCounters CbaaPolicy::counters() const {
  return {{"messages_sent", static_cast<double>(network_.messages_sent())},
          {"message_bytes", static_cast<double>(network_.bytes_sent())},
          {"messages_dropped", static_cast<double>(network_.messages_dropped())},
          {"exchange_rounds", static_cast<double>(network_.rounds())},
          {"auction_rounds", static_cast<double>(auction_rounds_)},
          {"claim_changes", static_cast<double>(claim_changes_)},
          {"self_assignments", static_cast<double>(self_assignments_)},
          {"recharges", static_cast<double>(recharges_)}};
}

}  // namespace endure
