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
//   - a confirmation stamp: the winner re-stamps its bid every kCbaaConfirmEveryIterations
//     (10) iterations, robots staggered; a bid unconfirmed for kCbaaStaleIterations (30) counts
//     as no bid, so a dead or cut-off winner does not block a site. (Re-stamping every iteration
//     made every list change in every round; every 10 keeps a live winner's bid at most 9
//     iterations plus its hops old, and the suite's results within noise: docs/performance.md.)
//     A cut-off robot therefore assigns itself; on reconnection the merge keeps one winner and
//     the loser re-bids.
// Lists travel over the message network (comms/message_network.hpp: one hop per round, loss,
// delay, horizon), comms.rounds_per_iteration rounds per iteration: every agent sends its
// list to each neighbour in an iteration's first round, and in later rounds only if it changed.
//
// Changes only. An agent sends only the entries that changed since it last sent
// (CbaaSends::kChanges), and the lists end the same as with whole ones. On a lossless, undelayed
// network a neighbour has merged every entry the agent sent it before, and merging an entry e
// again changes nothing as long as the receiver's own entry for that site only moved up the
// merge's order since it merged e: a newer epoch, a fresher stamp of the same winner, a higher
// held bid (or its own bid, which outbids). What breaks that, and what is then sent whole:
//   - a new neighbour (or the agent's first iteration) never heard the list: the agent sends its
//     whole list in the iteration's first round;
//   - time: an entry that goes stale (or is forgotten, with a horizon) falls below bids it had
//     beaten, so every agent sends its entry for that site in that iteration;
//   - a winner whose entries carry two bids in one epoch (it bid again after being outbid, at
//     its new utility): an entry between the two bids beats one version but not the other if the
//     newer stamp has the lower bid or both have the same stamp, so every agent sends its entry
//     for that site while the older bid can still be held (kCbaaStaleIterations);
//   - loss or delay: whole lists always.
// The agents share these per-site marks (CbaaSendPlan). tests/policy/cbaa_test.cpp runs both
// ways side by side and compares every list after every iteration.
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

// The held entry of `list` for `treasure`, or null if it holds none.
CbaaHeldEntry* find_entry(std::vector<CbaaHeldEntry>& list, std::int32_t treasure) {
  const auto it = std::lower_bound(list.begin(), list.end(), treasure, site_before);
  return it != list.end() && it->treasure == treasure ? &*it : nullptr;
}

// The held entry of `list` for `treasure`, inserted (the default entry) if missing.
CbaaHeldEntry& entry_for(std::vector<CbaaHeldEntry>& list, std::int32_t treasure) {
  const auto it = std::lower_bound(list.begin(), list.end(), treasure, site_before);
  if (it != list.end() && it->treasure == treasure) return *it;
  return *list.insert(it, CbaaHeldEntry{treasure, 0, CbaaEntry{}});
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

// True if an entry's change from `a` to `b` can change a bundle phase's outcome (which sites it
// outbids, whether it still wins its claim): a stamp or hop count alone cannot.
bool moves_bids(const CbaaEntry& a, const CbaaEntry& b, std::int64_t now) {
  return a.winner != b.winner || a.bid != b.bid || held(a, now) != held(b, now);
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

namespace {

// Scratch of receive() (no allocation per call; one thread-local lookup per
// call, not per access).
struct Scratch {
  std::vector<CbaaHeldEntry> additions;  // entries new to a receiver
  std::vector<CbaaHeldEntry> merged;     // a receiver's list with the additions
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// The nearest station in service by the stations' own report (docs/paper-map.md); invalid
// with every station out.
StationId nearest_in_service(const AgentView& view, Vec2 p) {
  const auto& stations = view.scenario.def().sites.stations;
  StationId best;
  for (std::size_t k = 0; k < stations.size(); ++k)
    if (view.stations_in_service[k] &&
        (!best.valid() ||
         norm_sq(stations[k].position_m - p) < norm_sq(stations[best.index()].position_m - p)))
      best = StationId{k};
  return best;
}

}  // namespace

CbaaPolicy::CbaaPolicy(const Model& model, std::uint64_t seed, CbaaSends sends)
    : CbaaPolicy(model, seed,
                 std::make_unique<CbaaSendPlan>(
                     model.scenario().robot_count(), model.def().sites.treasures.size(),
                     sends == CbaaSends::kChanges && model.def().comms.drop_probability == 0.0 &&
                         model.def().comms.delay_rounds == 0)) {}

CbaaPolicy::CbaaPolicy(const Model& model, std::uint64_t seed, std::unique_ptr<CbaaSendPlan> plan)
    : AgentHost("cbaa", model, seed,
                [bound = site_utility_bound(model.scenario()), shared = plan.get()](std::size_t i) {
                  return CbaaAgent(i, bound, shared);
                }),
      plan_(std::move(plan)) {}

const CbaaEntry& CbaaAgent::belief(std::size_t j) const {
  const auto treasure = static_cast<std::int32_t>(j);
  const auto it = std::lower_bound(list_.begin(), list_.end(), treasure, site_before);
  return it != list_.end() && it->treasure == treasure ? it->entry : kNoEntry;
}

void CbaaAgent::give_up_claim(std::int64_t now) {
  if (!claim_.valid()) return;
  CbaaHeldEntry* held_entry = find_entry(list_, site_of(claim_));
  if (held_entry != nullptr && held_entry->entry.winner == static_cast<std::int32_t>(self_)) {
    CbaaEntry& e = held_entry->entry;
    e = CbaaEntry{e.epoch + 1, 0.0, now, -1, 0};  // auction the site afresh
    held_entry->unsent = 1;
    changed_ = true;
  }
  claim_ = TreasureId{};
  ++claim_changes_;
}

Command CbaaAgent::begin(const AgentView& view) {
  const ScenarioDef& def = view.scenario.def();
  const OwnRobot& own = view.own;
  const std::int64_t now = view.iteration;
  now_ = now;
  keep_shortest_ = def.comms.record_horizon_hops > 0;
  plan_first_send(view);
  if (def.comms.record_horizon_hops > 0)
    std::erase_if(list_, [&](const CbaaHeldEntry& e) {
      if (e.entry.stamp >= now - kCbaaForgetIterations) return false;
      send_site(e.treasure, now);  // what its neighbours hold of the site may count again
      return true;
    });
  Command command;
  // Only the sites within energy reach can be feasible; they are scored nearest first, as far
  // as a question needs (NearestSites).
  const Vec2 p = own.pose.position();
  sites_.start(view.scenario, view.planner, self_, p, own.energy_pct, 0.0, bound_);
  if (own.carrying.valid()) give_up_claim(now);  // picked up: the task is done
  bidding_ = !own.carrying.valid() && own.task.kind != Task::Kind::kCharge;
  // The fixed threshold, checked only by an available robot (it finishes a task it holds).
  const bool available = bidding_ && own.task.kind == Task::Kind::kNone;
  const bool low = own.energy_pct < def.policy.cbaa_low_battery_pct;
  const auto stuck = [&] {
    return own.energy_pct < def.policy.cbaa_charge_target_pct - kCbaaTopUpMarginPct &&
           !sites_.any_feasible();
  };
  // With every station out the robot carries on.
  const StationId s = available && (low || stuck()) ? nearest_in_service(view, p) : StationId{};
  if (s.valid()) {
    give_up_claim(now);
    command = Command::charge(s, def.policy.cbaa_charge_target_pct);
    bidding_ = false;
    ++recharges_;
  } else if (bidding_ && claim_.valid() &&
             (now + static_cast<std::int64_t>(self_)) % kCbaaConfirmEveryIterations == 0) {
    CbaaHeldEntry* held_entry = find_entry(list_, site_of(claim_));
    if (held_entry != nullptr && held_entry->entry.winner == static_cast<std::int32_t>(self_)) {
      held_entry->entry.stamp = now;  // confirm the bid, so others keep trusting it
      held_entry->unsent = 1;
      changed_ = true;
      if (!own_bids_.empty() && own_bids_.back().site == site_of(claim_))
        own_bids_.back().last_stamp = now;
    }
  }
  changed_ = true;  // each iteration opens with every list sent once
  const TreasureId before = claim_;
  bundle_phase(now);
  rescore_ = false;
  mark_busy();
  if (claim_ != before && view.neighbours.empty()) ++self_assignments_;
  return command;
}

bool CbaaAgent::bundle_phase(std::int64_t now) {
  if (!bidding_) return false;
  const auto id = static_cast<std::int32_t>(self_);
  const TreasureId before = claim_;
  if (claim_.valid()) {
    const CbaaHeldEntry* e = find_entry(list_, site_of(claim_));
    if (e == nullptr || e->entry.winner != id) {
      claim_ = TreasureId{};  // outbid: release and bid again
      ++claim_changes_;
    }
  }
  if (claim_.valid()) return claim_ != before;
  // Its best site where its bid beats the winning bid it holds (nearest first, NearestSites).
  const TreasureOption* best = sites_.best([&](const TreasureOption& o) {
    return outbids(o.utility, id, belief(o.treasure.index()), now);
  });
  if (best == nullptr) return claim_ != before;
  CbaaHeldEntry& held_entry = entry_for(list_, site_of(best->treasure));
  CbaaEntry& e = held_entry.entry;
  note_own_bid(held_entry.treasure, e.epoch, best->utility, now);
  e = CbaaEntry{e.epoch, best->utility, now, id, 0};
  held_entry.unsent = 1;
  claim_ = best->treasure;
  changed_ = true;
  ++claim_changes_;
  return claim_ != before;
}

void CbaaAgent::note_own_bid(std::int32_t site, std::int64_t epoch, double bid, std::int64_t now) {
  // Its older bids count as held by others while confirmed within kCbaaStaleIterations.
  std::erase_if(own_bids_,
                [&](const OwnBid& b) { return now - b.last_stamp > kCbaaStaleIterations; });
  for (const OwnBid& b : own_bids_)
    if (b.site == site && b.epoch == epoch &&
        (b.bid > bid || (b.bid != bid && b.last_stamp == now)))
      send_site(site, b.last_stamp + kCbaaStaleIterations);
  own_bids_.push_back({site, epoch, bid, now});
}

void CbaaAgent::send_site(std::int32_t site, std::int64_t until) {
  std::int64_t& mark = plan_->send_site_until[static_cast<std::size_t>(site)];
  mark = std::max(mark, until);
}

void CbaaAgent::plan_first_send(const AgentView& view) {
  const std::int64_t now = view.iteration;
  if (!plan_->changes_only) return;
  // A neighbour it did not have in the last iteration (or a gap, or more neighbours than it
  // kept) gets the whole list.
  const std::span<const std::int32_t> kept(neighbours_.data(),
                                           static_cast<std::size_t>(std::max(neighbour_count_, 0)));
  whole_list_next_ =
      last_begin_ != now - 1 || neighbour_count_ < 0 ||
      !std::includes(kept.begin(), kept.end(), view.neighbours.begin(), view.neighbours.end());
  neighbour_count_ = -1;
  if (view.neighbours.size() <= neighbours_.size()) {
    std::copy(view.neighbours.begin(), view.neighbours.end(), neighbours_.begin());
    neighbour_count_ = static_cast<std::int32_t>(view.neighbours.size());
  }
  // A bid held in the last iteration and stale now may have hidden bids that count again.
  for (const CbaaHeldEntry& e : list_)
    if (e.entry.winner >= 0 && last_begin_ - e.entry.stamp <= kCbaaStaleIterations &&
        now - e.entry.stamp > kCbaaStaleIterations)
      send_site(e.treasure, now);
  last_begin_ = now;
}

void CbaaAgent::collect(std::vector<CbaaHeldEntry>& out) {
  if (!changed_) return;
  changed_ = false;
  mark_busy();
  sent_claim_ = claim_;
  const bool whole = whole_list_next_ || !plan_->changes_only;
  whole_list_next_ = false;
  if (whole) {
    for (CbaaHeldEntry& e : list_) e.unsent = 0;
    out.insert(out.end(), list_.begin(), list_.end());
    return;
  }
  const std::vector<std::int64_t>& send_until = plan_->send_site_until;
  for (CbaaHeldEntry& e : list_)
    if (e.unsent || send_until[static_cast<std::size_t>(e.treasure)] >= now_) {
      e.unsent = 0;
      out.push_back(e);
    }
}

void CbaaAgent::receive(std::span<const CbaaHeldEntry> entries) {
  // Both lists ascend by site: merge the entries it holds in place, collect the rest.
  std::vector<CbaaHeldEntry>& additions = scratch().additions;
  std::vector<CbaaHeldEntry>& merged = scratch().merged;
  additions.clear();
  auto mine = list_.begin();
  for (const CbaaHeldEntry& theirs : entries) {
    while (mine != list_.end() && mine->treasure < theirs.treasure) ++mine;
    if (mine != list_.end() && mine->treasure == theirs.treasure) {
      const CbaaEntry before = mine->entry;
      if (merge(mine->entry, theirs.entry, now_, keep_shortest_)) {
        mine->unsent = 1;
        changed_ = true;
        rescore_ = rescore_ || moves_bids(before, mine->entry, now_);
      }
      continue;
    }
    CbaaHeldEntry added{theirs.treasure, 1, CbaaEntry{}};
    if (merge(added.entry, theirs.entry, now_, keep_shortest_)) additions.push_back(added);
  }
  if (additions.empty()) return mark_busy();
  changed_ = true;
  rescore_ = true;
  mark_busy();
  merged.clear();
  std::merge(
      list_.begin(), list_.end(), additions.begin(), additions.end(), std::back_inserter(merged),
      [](const CbaaHeldEntry& a, const CbaaHeldEntry& b) { return a.treasure < b.treasure; });
  list_.swap(merged);
}

Command CbaaAgent::finish(const AgentView& view, Command begun) {
  // A robot acts on a claim only once its neighbours have been sent it: a bid made after the
  // last round would otherwise take a site its previous winner still drives to.
  if (!bidding_ || begun.kind != Command::Kind::kKeep) return begun;
  const Task& task = view.own.task;
  const bool holds_world_claim = task.kind == Task::Kind::kTreasure;
  const TreasureId claim = claim_ == sent_claim_ ? claim_ : TreasureId{};
  if (claim.valid() && !(holds_world_claim && task.treasure == claim)) return Command::fetch(claim);
  if (!claim.valid() && holds_world_claim) return Command::release();
  return begun;
}

void CbaaAgent::add_counters(PolicyCounters& total) const {
  total["claim_changes"] += static_cast<double>(claim_changes_);
  total["self_assignments"] += static_cast<double>(self_assignments_);
  total["recharges"] += static_cast<double>(recharges_);
}

}  // namespace endure
