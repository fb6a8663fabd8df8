// A distributed policy written outside endure: "nearest-free". Each robot's agent takes the
// nearest treasure site that no robot it has heard from lately claims, gives way when it hears
// of a closer claimant, and goes to the nearest station to charge full at policy.min_energy_pct.
// It reads only its AgentView: its own robot, the static scenario and the records it heard.
//
// Usage: custom_policy [SCENARIO.toml] [SEED] [KEY=VALUE ...]
//   (default: the built-in paper scenario, seed 1; KEY=VALUE as endure run --set, e.g.
//   safety.energy_sufficiency=true)
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <endure/io/scenario_toml.hpp>
#include <endure/metrics/run.hpp>
#include <endure/policy/agent.hpp>
#include <endure/scenario/scenario.hpp>

namespace {

using endure::Command;

/// Records older than this many iterations are not trusted: their writer may have moved on.
constexpr std::int64_t kFreshIterations = 30;

class NearestFreeAgent final : public endure::Agent {
 public:
  Command decide(const endure::AgentView& view, endure::RobotRecord& broadcast) override {
    const endure::OwnRobot& me = view.own;
    const endure::ScenarioDef& def = view.scenario.def();
    const endure::Vec2 here = me.pose.position();
    const bool charging = me.task.kind == endure::Task::Kind::kCharge;
    const bool fetching = me.task.kind == endure::Task::Kind::kTreasure && !me.carrying.valid();
    Command command;  // kKeep: carry on

    // Low battery and not carrying: charge full at the nearest station.
    if (!charging && !me.carrying.valid() && me.energy_pct <= def.policy.min_energy_pct) {
      claim_ = endure::TreasureId{};
      command = Command::charge(view.scenario.nearest_station(here), 100.0);
    } else if (fetching && claim_ == me.task.treasure && outbid(view, claim_, bid_)) {
      // A robot closer to my site claims it too: give way and pick again next iteration.
      claim_ = endure::TreasureId{};
      command = Command::release();
    } else if (me.task.kind == endure::Task::Kind::kNone) {
      // Idle: the nearest site nobody I heard of lately claims.
      claim_ = endure::TreasureId{};
      double best_m = 0.0;
      for (std::size_t j = 0; j < def.sites.treasures.size(); ++j) {
        const endure::TreasureId site{j};
        const double d_m = endure::distance(here, def.sites.treasures[j].position_m);
        if ((!claim_.valid() || d_m < best_m) && !outbid(view, site, -d_m)) {
          claim_ = site;
          best_m = d_m;
        }
      }
      if (claim_.valid()) {
        bid_ = -best_m;
        command = Command::fetch(claim_);
      }
    }
    if (me.carrying.valid()) claim_ = endure::TreasureId{};  // picked up: the site is free again
    broadcast.claim = claim_;
    broadcast.bid_utility = bid_;
    ++decisions_;
    return command;
  }

  endure::PolicyCounters counters() const override {
    return {{"agent_decisions", static_cast<double>(decisions_)}};
  }

 private:
  /// Whether a fresh record of another robot claims `site` with a better bid (ties: lower id).
  static bool outbid(const endure::AgentView& view, endure::TreasureId site, double bid) {
    for (const endure::HeardRecord& e : view.heard) {
      const endure::RobotRecord& r = e.record;
      if (static_cast<std::size_t>(e.about) == view.self || r.claim != site) continue;
      if (r.stamp < view.iteration - kFreshIterations) continue;
      if (r.bid_utility > bid ||
          (r.bid_utility == bid && static_cast<std::size_t>(e.about) < view.self))
        return true;
    }
    return false;
  }

  endure::TreasureId claim_;
  double bid_ = 0.0;
  std::int64_t decisions_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  try {
    endure::register_agent_policy({"nearest-free",
                                   "nearest unclaimed treasure by gossip, charge full when low",
                                   endure::PolicyKind::kDistributed,
                                   {"policy.min_energy_pct"}},
                                  [](const endure::PolicySetup&, std::size_t) {
                                    return std::make_unique<NearestFreeAgent>();
                                  });

    endure::ScenarioDef def =
        argc > 1 ? endure::load_scenario_file(argv[1]) : endure::paper_scenario_def();
    endure::apply_overrides(def, std::vector<std::string>(argv + std::min(argc, 3), argv + argc));
    def.policy.name = "nearest-free";  // validate() now knows the name
    const endure::Scenario scenario = endure::make_scenario(def, argc > 1 ? argv[1] : "");
    const std::uint64_t seed = argc > 2 ? std::stoull(argv[2]) : 1;
    const endure::RunSummary summary = endure::run_simulation(scenario, {"", seed, -1});

    std::cout << "policy " << summary.policy << ", scenario " << summary.scenario << ", seed "
              << seed << "\n";
    for (const char* key :
         {"treasures_delivered", "treasure_value_delivered", "deaths", "energy_deaths",
          "sufficiency_overrides", "messages_sent", "agent_decisions"})
      std::cout << key << " " << summary.at(key) << "\n";
    std::cout << "world_hash " << summary.world_hash << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "custom_policy: " << e.what() << "\n";
    return 2;
  }
}
