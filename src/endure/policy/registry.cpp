#include <stdexcept>
#include <string>

#include "endure/policy/cbaa.hpp"
#include "endure/policy/centralized.hpp"
#include "endure/policy/energy_aware.hpp"
#include "endure/policy/greedy_baseline.hpp"
#include "endure/policy/policy.hpp"

namespace endure {

const std::vector<std::string>& policy_names() {
  static const std::vector<std::string> kNames{"energy-aware", "greedy", "cbaa", "centralized"};
  return kNames;
}

std::unique_ptr<Policy> make_policy(std::string_view name, const Scenario& scenario,
                                    std::uint64_t seed) {
  if (name == "energy-aware") return std::make_unique<EnergyAwarePolicy>(scenario, seed);
  if (name == "greedy") return std::make_unique<GreedyBaseline>(scenario);
  if (name == "cbaa") return std::make_unique<CbaaPolicy>(scenario, seed);
  if (name == "centralized") return std::make_unique<CentralizedPolicy>(scenario);
  throw std::invalid_argument("unknown policy: " + std::string(name));
}

}  // namespace endure
