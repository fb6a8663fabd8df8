// The energy budget (`endure analyze --json`) as one JSON object; infinities are null.
#pragma once

#include <string>

#include "endure/energy/budget.hpp"

namespace endure {

/// Pretty-printed when `indent` >= 0. Keys are EnergyBudget's and RobotBudget's field names.
std::string energy_budget_to_json(const EnergyBudget& budget, int indent = 2);

}  // namespace endure
