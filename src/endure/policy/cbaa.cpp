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
// Messages go only along the communication graph's edges, one hop per round,
// comms.rounds_per_iteration rounds per iteration: every agent sends its list to each
// neighbour in an iteration's first round, and in later rounds only if its list changed. A list
// sent in round r arrives after comms.delay_rounds more rounds (possibly in a later iteration),
// as in comms/gossip.hpp; a receiver that died meanwhile gets nothing.
#include "endure/policy/cbaa.hpp"

#include "endure/comms/comm_graph.hpp"
#include "endure/motion/path_planner.hpp"
#include "endure/scenario/scenario.hpp"
#include "endure/world/transitions.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

namespace {

// True if the entry holds a winner who confirmed the bid recently.
bool held(const CbaaEntry& e, std::int64_t now) {
  return e.winner >= 0 && now - e.stamp <= kCbaaStaleIterations;
}

// True if a bid of `bid` by robot `id` beats entry e (CBAA: c_ij > y_j, ties to the lower id).
bool outbids(double bid, std::int32_t id, const CbaaEntry& e, std::int64_t now) {
  return !held(e, now) || bid > e.bid || (bid == e.bid && id < e.winner);
}

// Max-consensus of one entry with a neighbour's: returns true if `mine` changed.
bool merge(CbaaEntry& mine, const CbaaEntry& theirs, std::int64_t now) {
  if (theirs.epoch != mine.epoch) {
    if (theirs.epoch < mine.epoch) return false;
    mine = theirs;  // a newer auction of this site supersedes older bids
    return true;
  }
  if (theirs.winner == mine.winner) {
    if (theirs.stamp <= mine.stamp) return false;
    mine = theirs;  // a fresher confirmation (or a newer bid) of the same winner
    return true;
  }
  if (!held(theirs, now) || !outbids(theirs.bid, theirs.winner, mine, now)) return false;
  mine = theirs;
  return true;
}

}  // namespace

CbaaPolicy::CbaaPolicy(const Scenario& scenario, std::uint64_t seed)
    : inbox_(scenario.robot_count()),
      drop_probability_(scenario.def().comms.drop_probability),
      delay_rounds_(scenario.def().comms.delay_rounds) {
  const std::size_t n = scenario.robot_count();
  agents_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Agent& a = agents_.emplace_back(Rng(seed, RngPurpose::kMessageDrop, n + i));
    a.table.assign(scenario.def().sites.treasures.size(), CbaaEntry{});
  }
}

void CbaaPolicy::give_up_claim(std::size_t i, std::int64_t now) {
  Agent& a = agents_[i];
  if (!a.claim.valid()) return;
  CbaaEntry& e = a.table[a.claim.index()];
  if (e.winner == static_cast<std::int32_t>(i)) {
    e = CbaaEntry{e.epoch + 1, 0.0, -1, now};  // auction the site afresh
    a.changed = true;
  }
  a.claim = TreasureId{};
  ++claim_changes_;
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
  evaluate_treasures(view.scenario, view.planner, i, r.pose[i].position(), r.energy_pct[i], 0.0,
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
  if (!a.bidding) return;
  if (a.claim.valid()) {
    CbaaEntry& e = a.table[a.claim.index()];
    if (e.winner == static_cast<std::int32_t>(i)) {
      e.stamp = now;  // confirm the bid, so others keep trusting it
      a.changed = true;
    }
  }
}

bool CbaaPolicy::bundle_phase(std::size_t i, std::int64_t now) {
  Agent& a = agents_[i];
  if (!a.bidding) return false;
  const auto id = static_cast<std::int32_t>(i);
  const TreasureId before = a.claim;
  if (a.claim.valid() && a.table[a.claim.index()].winner != id) {
    a.claim = TreasureId{};  // outbid: release and bid again
    ++claim_changes_;
  }
  if (a.claim.valid()) return a.claim != before;
  std::vector<std::uint8_t> allowed(a.options.size(), 0);
  for (std::size_t j = 0; j < a.options.size(); ++j)
    allowed[j] = outbids(a.options[j].utility, id, a.table[j], now) ? 1 : 0;
  const std::int64_t best = best_option(a.options, allowed);
  if (best < 0) return a.claim != before;
  const auto j = static_cast<std::size_t>(best);
  a.table[j] = CbaaEntry{a.table[j].epoch, a.options[j].utility, id, now};
  a.claim = TreasureId{j};
  a.changed = true;
  ++claim_changes_;
  return a.claim != before;
}

void CbaaPolicy::consensus_round(const PolicyView& view) {
  const RobotColumns& r = view.world.robots;
  const std::size_t n = agents_.size();
  // Synchronous round: every sender's list as it stood at the start of the round.
  std::vector<std::uint8_t> sends(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (!r.alive[k] || !agents_[k].changed) continue;
    sends[k] = 1;
    inbox_[k] = agents_[k].table;
    agents_[k].changed = false;
  }
  const auto bytes = static_cast<std::int64_t>(agents_.empty() ? 0 : agents_[0].table.size()) *
                     CbaaEntry::kWireBytes;
  for (std::size_t k = 0; k < n; ++k) {
    if (!sends[k]) continue;
    for (std::int32_t to32 : view.graph.neighbors_of(k)) {
      const auto to = static_cast<std::size_t>(to32);
      if (!r.alive[to]) continue;
      ++messages_sent_;
      message_bytes_ += bytes;
      if (drop_probability_ > 0.0 && agents_[k].drop.bernoulli(drop_probability_)) {
        ++messages_dropped_;
        continue;
      }
      if (delay_rounds_ > 0)
        in_flight_.push_back({exchange_rounds_ + 1 + delay_rounds_, to32, inbox_[k]});
      else
        deliver(view, to, inbox_[k]);
    }
  }
  ++exchange_rounds_;
  // Delayed lists due this round, in the order they were sent.
  std::size_t keep = 0;
  for (std::size_t m = 0; m < in_flight_.size(); ++m) {
    InFlight& f = in_flight_[m];
    if (f.deliver_round <= exchange_rounds_)
      deliver(view, static_cast<std::size_t>(f.to), f.table);
    else if (keep++ != m)
      in_flight_[keep - 1] = std::move(f);
  }
  in_flight_.resize(keep);
}

void CbaaPolicy::deliver(const PolicyView& view, std::size_t to,
                         const std::vector<CbaaEntry>& table) {
  if (!view.world.robots.alive[to]) return;
  Agent& receiver = agents_[to];
  for (std::size_t j = 0; j < receiver.table.size(); ++j)
    receiver.changed |= merge(receiver.table[j], table[j], view.world.iteration);
}

void CbaaPolicy::decide(const PolicyView& view, std::vector<Command>& commands) {
  const RobotColumns& r = view.world.robots;
  const std::size_t n = r.size();
  const std::int64_t now = view.world.iteration;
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
  for (std::size_t i = 0; i < n; ++i) {
    const Agent& a = agents_[i];
    if (!r.alive[i] || !a.bidding || commands[i].kind != Command::Kind::kKeep) continue;
    const Task& task = r.task[i];
    const bool holds_world_claim = task.kind == Task::Kind::kTreasure;
    if (a.claim.valid() && !(holds_world_claim && task.treasure == a.claim))
      commands[i] = Command::fetch(a.claim);
    else if (!a.claim.valid() && holds_world_claim)
      commands[i] = Command::release();
  }
}

PolicyCounters CbaaPolicy::counters() const {
  return {{"messages_sent", static_cast<double>(messages_sent_)},
          {"message_bytes", static_cast<double>(message_bytes_)},
          {"messages_dropped", static_cast<double>(messages_dropped_)},
          {"exchange_rounds", static_cast<double>(exchange_rounds_)},
          {"auction_rounds", static_cast<double>(auction_rounds_)},
          {"claim_changes", static_cast<double>(claim_changes_)},
          {"self_assignments", static_cast<double>(self_assignments_)},
          {"recharges", static_cast<double>(recharges_)}};
}

}  // namespace endure
