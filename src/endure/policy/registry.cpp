// The policy table: one row per policy (name, description, kind, parameters, factory). The
// registry, validate() and the command line's help all read it; register_policy() appends to it.
#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <string>

#include "endure/motion/model.hpp"
#include "endure/policy/booking.hpp"
#include "endure/policy/cbaa.hpp"
#include "endure/policy/centralized.hpp"
#include "endure/policy/energy_aware.hpp"
#include "endure/policy/greedy_baseline.hpp"
#include "endure/policy/policy.hpp"
#include "endure/scenario/fields.hpp"

namespace endure {
namespace {

struct PolicyEntry {
  PolicyInfo info;
  PolicyFactory make;
};

std::vector<PolicyEntry> built_in_policies() {
  const auto k = PolicyKind::kDistributed;
  const auto w = PolicyKind::kWholeWorld;
  return {
      {{"energy-aware",
        "the paper's policy: recharge planner, utility auction over gossip, deadlock escape, "
        "connectivity maintenance",
        k,
        {"policy.value_weight", "policy.min_energy_pct", "policy.arrival_reserve_pct",
         "policy.recharge_planner", "policy.greedy_low_battery_pct", "policy.deadlock_avoidance",
         "policy.deadlock_distance_m", "policy.deadlock_time_s", "policy.deadlock_noise_rad",
         "policy.escape_time_s", "policy.connectivity_maintenance"}},
       [](const PolicySetup& s) { return std::make_unique<EnergyAwarePolicy>(s.model, s.seed); }},
      {{"greedy",
        "the paper's baseline: nearest free treasure, recharge at a fixed threshold",
        w,
        {"policy.greedy_low_battery_pct", "policy.greedy_charge_target_pct"}},
       [](const PolicySetup& s) { return std::make_unique<GreedyBaseline>(s.model.scenario()); }},
      {{"cbaa",
        "consensus-based auction (Choi et al. 2009) on the paper's utilities, fixed-threshold "
        "recharging",
        k,
        {"policy.value_weight", "policy.min_energy_pct", "policy.arrival_reserve_pct",
         "policy.cbaa_low_battery_pct", "policy.cbaa_charge_target_pct"}},
       [](const PolicySetup& s) { return std::make_unique<CbaaPolicy>(s.model, s.seed); }},
      {{"centralized",
        "energy-aware's rules on the true world state: Algorithm 1, optimal assignment "
        "(Hungarian), deadlock escapes, station schedule from the true bookings",
        w,
        {"policy.value_weight", "policy.min_energy_pct", "policy.arrival_reserve_pct",
         "policy.recharge_planner", "policy.greedy_low_battery_pct"}},
       [](const PolicySetup& s) { return std::make_unique<CentralizedPolicy>(s.model, s.seed); }},
      {{"booking",
        "beyond the paper: each task planned with the charge after it, stations booked as a "
        "shared schedule over gossip, value per unit of time and energy",
        k,
        {"policy.min_energy_pct", "policy.arrival_reserve_pct", "policy.deadlock_avoidance",
         "policy.deadlock_distance_m", "policy.deadlock_time_s", "policy.deadlock_noise_rad",
         "policy.escape_time_s", "policy.connectivity_maintenance"}},
       [](const PolicySetup& s) { return std::make_unique<BookingPolicy>(s.model, s.seed); }},
  };
}

/// The table and the lock that guards it: built-in rows first, registered rows appended.
struct PolicyTable {
  std::mutex mutex;
  std::vector<PolicyEntry> entries = built_in_policies();
};

PolicyTable& table() {
  static PolicyTable t;
  return t;
}

const PolicyEntry* find_locked(const PolicyTable& t, std::string_view name) {
  for (const PolicyEntry& e : t.entries)
    if (e.info.name == name) return &e;
  return nullptr;
}

/// Finds one key among the scalar keys of a ScenarioDef (fields.hpp).
struct KeyFinder {
  std::string_view wanted;
  bool found = false;
  template <class T>
  void field(std::string_view key, const T&) {
    found = found || key == wanted;
  }
  template <class E>
  void table_array(std::string_view, const std::vector<E>&) {}
};

bool is_scenario_key(std::string_view key) {
  const ScenarioDef def;
  KeyFinder finder{key};
  visit_fields(def, finder);
  return finder.found;
}

}  // namespace

std::string_view to_string(PolicyKind kind) {
  return kind == PolicyKind::kDistributed ? "distributed" : "whole-world";
}

void register_policy(PolicyInfo info, PolicyFactory factory) {
  if (info.name.empty()) throw std::invalid_argument("register_policy: empty policy name");
  if (!factory) throw std::invalid_argument("register_policy: no factory for " + info.name);
  for (const std::string& key : info.parameter_keys)
    if (!is_scenario_key(key))
      throw std::invalid_argument("register_policy: " + info.name + ": \"" + key +
                                  "\" is not a scenario key");
  PolicyTable& t = table();
  const std::lock_guard lock(t.mutex);
  if (find_locked(t, info.name))
    throw std::invalid_argument("register_policy: a policy named " + info.name +
                                " is already registered");
  t.entries.push_back({std::move(info), std::move(factory)});
}

std::vector<PolicyInfo> policy_table() {
  PolicyTable& t = table();
  const std::lock_guard lock(t.mutex);
  std::vector<PolicyInfo> rows;
  rows.reserve(t.entries.size());
  for (const PolicyEntry& e : t.entries) rows.push_back(e.info);
  return rows;
}

std::vector<std::string> policy_names() {
  std::vector<std::string> names;
  for (PolicyInfo& row : policy_table()) names.push_back(std::move(row.name));
  return names;
}

bool is_policy_name(std::string_view name) {
  PolicyTable& t = table();
  const std::lock_guard lock(t.mutex);
  return find_locked(t, name) != nullptr;
}

std::unique_ptr<Policy> make_policy(std::string_view name, const Model& model, std::uint64_t seed) {
  PolicyFactory make;
  {
    PolicyTable& t = table();
    const std::lock_guard lock(t.mutex);
    const PolicyEntry* e = find_locked(t, name);
    if (!e) throw std::invalid_argument("unknown policy: " + std::string(name));
    make = e->make;
  }
  std::unique_ptr<Policy> policy = make(PolicySetup{model, seed});
  if (!policy) throw std::invalid_argument("policy " + std::string(name) + ": factory made none");
  return policy;
}

}  // namespace endure
