#include "endure/policy/agent.hpp"

#include <stdexcept>
#include <utility>

#include "endure/policy/agent_host.hpp"

namespace endure {

namespace {

// An `Agent` with the record book of its robot: decides once per iteration, broadcasts its
// record, learns the records that reach it.
class RecordAgent {
 public:
  using Item = SentRecord;

  RecordAgent(std::unique_ptr<Agent> agent, std::size_t self)
      : agent_(std::move(agent)), book_(self) {}

  Command begin(AgentView view) {
    view.heard = book_.records();
    RobotRecord broadcast;
    broadcast.stamp = view.iteration;
    broadcast.position_m = view.own.pose.position();
    broadcast.energy_pct = view.own.energy_pct;
    broadcast.state = view.own.state;
    if (view.own.task.kind == Task::Kind::kCharge) {
      broadcast.station = view.own.task.station;
      broadcast.charge_to_pct = view.own.task.charge_to_pct;
    }
    const Command command = agent_->decide(view, broadcast);
    book_.publish(broadcast);
    return command;
  }
  void collect(std::vector<SentRecord>& out) { book_.collect_fresh(out); }
  void receive(std::span<const SentRecord> message) { book_.learn(message); }
  bool rebid(const AgentView&) { return false; }
  Command finish(const AgentView&, Command begun) { return begun; }
  void add_counters(PolicyCounters& total) const {
    for (const auto& [key, value] : agent_->counters()) total[key] += value;
  }

 private:
  std::unique_ptr<Agent> agent_;
  RecordBook book_;
};

}  // namespace

std::unique_ptr<Policy> make_agent_policy(std::string name, const PolicySetup& setup,
                                          const AgentFactory& make_agent) {
  return std::make_unique<AgentHost<RecordAgent>>(
      name, setup.model, setup.seed, [&](std::size_t i) {
        std::unique_ptr<Agent> agent = make_agent(setup, i);
        if (!agent) throw std::invalid_argument("policy " + name + ": factory made no agent");
        return RecordAgent(std::move(agent), i);
      });
}

void register_agent_policy(PolicyInfo info, AgentFactory make_agent) {
  if (!make_agent) throw std::invalid_argument("register_agent_policy: no agent factory");
  info.kind = PolicyKind::kDistributed;
  std::string name = info.name;
  register_policy(std::move(info), [name, make_agent](const PolicySetup& setup) {
    return make_agent_policy(name, setup, make_agent);
  });
}

}  // namespace endure
