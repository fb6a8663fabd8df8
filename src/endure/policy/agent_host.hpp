// AgentHost: the one host of distributed policies. It owns one agent per robot and the message
// network between them, builds each agent's AgentView from its own robot's columns, and runs an
// iteration in three phases:
//   begin:  every alive agent decides what it can on what it heard before (a charge, a bid);
//   rounds: comms.rounds_per_iteration exchange rounds; after each, every alive agent may
//           re-bid on what reached it (the auction);
//   finish: every alive agent turns its standing bid into a command, and may override it.
// What only the world can count (messages, rounds in which some bid changed, and whatever a
// policy adds through observe()) is counted here, outside the agents.
//
// An agent type A provides:
//   using Item = ...;                          what its messages carry (comms/message_network.hpp)
//   Command begin(const AgentView&);
//   void collect(std::vector<Item>& out);      what it sends this round (may append nothing)
//   void receive(std::span<const Item>);       one message that reached it
//   bool rebid(const AgentView&);              after a round: true if its bid changed
//   Command finish(const AgentView&, Command begun);
//   void add_counters(PolicyCounters&) const;  adds its own counters
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "endure/comms/comm_graph.hpp"
#include "endure/comms/message_network.hpp"
#include "endure/motion/model.hpp"
#include "endure/policy/agent.hpp"
#include "endure/world/world_state.hpp"

namespace endure {

/// Robot i as it senses itself, from its own columns of the world.
inline OwnRobot own_robot(const WorldState& world, std::size_t i) {
  const RobotColumns& r = world.robots;
  const Task& task = r.task[i];
  const bool holds_pad = task.kind == Task::Kind::kCharge && task.station.valid() &&
                         world.stations[task.station.index()].occupant == RobotId{i};
  return OwnRobot{r.pose[i], r.energy_pct[i], r.state[i],         task,     r.carrying[i],
                  r.bin[i],  r.detour[i],     r.detour_goal_m[i], holds_pad};
}

/// Robot i's view: `own` (own_robot() of it), the static model, its neighbours in the graph and
/// the stations' status report `stations_in_service`.
inline AgentView make_agent_view(const PolicyView& view, std::size_t i, const OwnRobot& own,
                                 std::span<const std::uint8_t> stations_in_service) {
  return AgentView{i,  view.world.iteration,       view.scenario,      view.planner, own,
                   {}, view.graph.neighbors_of(i), stations_in_service};
}

template <class A>
class AgentHost : public Policy {
 public:
  /// `make(i)` builds robot i's agent.
  template <class Make>
  AgentHost(std::string name, const Model& model, std::uint64_t seed, Make&& make)
      : name_(std::move(name)),
        network_(model.scenario().robot_count(), model.def().comms, seed),
        rounds_per_iteration_(model.def().comms.rounds_per_iteration) {
    agents_.reserve(model.scenario().robot_count());
    for (std::size_t i = 0; i < model.scenario().robot_count(); ++i) agents_.push_back(make(i));
  }

  std::string_view name() const override { return name_; }

  void decide(const PolicyView& view, std::vector<Command>& commands) final {
    const RobotColumns& r = view.world.robots;
    in_service_.resize(view.world.stations.size());
    for (std::size_t s = 0; s < in_service_.size(); ++s)
      in_service_[s] = view.world.stations[s].in_service ? 1 : 0;
    own_.resize(agents_.size());
    for (std::size_t i = 0; i < agents_.size(); ++i)
      if (r.alive[i]) own_[i] = own_robot(view.world, i);
    for (std::size_t i = 0; i < agents_.size(); ++i)
      if (r.alive[i]) commands[i] = agents_[i].begin(agent_view(view, i));
    for (std::int64_t round = 0; round < rounds_per_iteration_; ++round) {
      const std::span<const std::uint8_t> busy = busy_agents();
      const auto may_act = [&](std::size_t i) { return busy.empty() || busy[i] != 0; };
      network_.exchange_round(
          view.graph, r.alive,
          [&](std::size_t k, std::vector<typename A::Item>& out) {
            if (may_act(k)) agents_[k].collect(out);
          },
          [&](std::size_t to, std::span<const typename A::Item> m) { agents_[to].receive(m); });
      bool changed = false;
      for (std::size_t i = 0; i < agents_.size(); ++i)
        if (r.alive[i] && may_act(i)) changed = agents_[i].rebid(agent_view(view, i)) || changed;
      if (changed) ++auction_rounds_;
    }
    for (std::size_t i = 0; i < agents_.size(); ++i)
      if (r.alive[i]) commands[i] = agents_[i].finish(agent_view(view, i), commands[i]);
    observe(view, commands);
  }

  PolicyCounters counters() const override {
    PolicyCounters total{{"messages_sent", static_cast<double>(network_.messages_sent())},
                         {"message_bytes", static_cast<double>(network_.bytes_sent())},
                         {"messages_dropped", static_cast<double>(network_.messages_dropped())},
                         {"exchange_rounds", static_cast<double>(network_.rounds())},
                         {"auction_rounds", static_cast<double>(auction_rounds_)}};
    for (const A& agent : agents_) agent.add_counters(total);
    add_world_counters(total);
    return total;
  }

  /// Robot i's agent (for tests and recordings).
  const A& agent(std::size_t i) const { return agents_[i]; }

 protected:
  /// After the agents decided: a policy's world-side bookkeeping (metrics only).
  virtual void observe(const PolicyView& /*view*/, const std::vector<Command>& /*commands*/) {}
  virtual void add_world_counters(PolicyCounters& /*total*/) const {}
  /// Per robot, 0 where its agent would neither send nor re-bid in the coming round (so the host
  /// need not visit it: one dense array instead of every agent's memory), or empty for all.
  virtual std::span<const std::uint8_t> busy_agents() const { return {}; }

 private:
  AgentView agent_view(const PolicyView& view, std::size_t i) const {
    return make_agent_view(view, i, own_[i], in_service_);
  }

  std::string name_;
  MessageNetwork<typename A::Item> network_;
  std::vector<A> agents_;
  std::int64_t rounds_per_iteration_;
  std::int64_t auction_rounds_ = 0;
  std::vector<std::uint8_t> in_service_;  ///< this iteration's station status report
  std::vector<OwnRobot> own_;             ///< this iteration's robots as they sense themselves
};

}  // namespace endure
