#include "endure/policy/agent.hpp"

#include <stdexcept>
#include <utility>

#include "endure/comms/comm_graph.hpp"
#include "endure/motion/model.hpp"

namespace endure {

AgentPolicy::AgentPolicy(std::string name, const PolicySetup& setup, const AgentFactory& make_agent)
    : name_(std::move(name)),
      network_(setup.model.scenario().robot_count(), setup.model.scenario().def().comms,
               setup.seed),
      rounds_per_iteration_(setup.model.scenario().def().comms.rounds_per_iteration) {
  agents_.reserve(setup.model.scenario().robot_count());
  books_.reserve(setup.model.scenario().robot_count());
  for (std::size_t i = 0; i < setup.model.scenario().robot_count(); ++i) {
    books_.emplace_back(i);
    agents_.push_back(make_agent(setup, i));
    if (!agents_.back()) throw std::invalid_argument("policy " + name_ + ": factory made no agent");
  }
}

void AgentPolicy::decide(const PolicyView& view, std::vector<Command>& commands) {
  const RobotColumns& r = view.world.robots;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    if (!r.alive[i]) continue;
    const OwnRobot own{r.pose[i], r.energy_pct[i], r.state[i], r.task[i], r.carrying[i]};
    const AgentView agent_view{i,
                               view.world.iteration,
                               view.scenario,
                               view.planner,
                               own,
                               books_[i].records(),
                               view.graph.neighbors_of(i)};
    RobotRecord broadcast;
    broadcast.stamp = view.world.iteration;
    broadcast.position_m = own.pose.position();
    broadcast.energy_pct = own.energy_pct;
    broadcast.state = own.state;
    if (own.task.kind == Task::Kind::kCharge) {
      broadcast.station = own.task.station;
      broadcast.charge_to_pct = own.task.charge_to_pct;
    }
    commands[i] = agents_[i]->decide(agent_view, broadcast);
    books_[i].publish(broadcast);
  }
  for (std::int64_t round = 0; round < rounds_per_iteration_; ++round)
    network_.exchange_round(
        view.graph, r.alive,
        [&](std::size_t k, std::vector<SentRecord>& out) { books_[k].collect_fresh(out); },
        [&](std::size_t to, std::span<const SentRecord> m) { books_[to].learn(m); });
}

PolicyCounters AgentPolicy::counters() const {
  PolicyCounters total{{"messages_sent", static_cast<double>(network_.messages_sent())},
                       {"message_bytes", static_cast<double>(network_.bytes_sent())},
                       {"messages_dropped", static_cast<double>(network_.messages_dropped())},
                       {"exchange_rounds", static_cast<double>(network_.rounds())}};
  for (const auto& agent : agents_)
    for (const auto& [key, value] : agent->counters()) total[key] += value;
  return total;
}

void register_agent_policy(PolicyInfo info, AgentFactory make_agent) {
  if (!make_agent) throw std::invalid_argument("register_agent_policy: no agent factory");
  info.kind = PolicyKind::kDistributed;
  std::string name = info.name;
  register_policy(std::move(info), [name, make_agent](const PolicySetup& setup) {
    return std::make_unique<AgentPolicy>(name, setup, make_agent);
  });
}

}  // namespace endure
