// StepEvents: what happened in one iteration, for metrics and recordings. Expected outcomes
// (a robot running dry, a failed QP) are events, never exceptions (design.md, errors).
#pragma once

#include <cstdint>
#include <vector>

#include "endure/core/ids.hpp"

namespace endure {

struct Delivery {
  RobotId robot;
  TreasureId treasure;
  BinId bin;
  double value = 0.0;
};

struct StepEvents {
  std::vector<RobotId> deaths;
  std::vector<RobotId> failures;  ///< deaths injected by faults (also listed in deaths)
  std::vector<RobotId> pickups;
  std::vector<Delivery> deliveries;
  std::vector<RobotId> charge_starts;
  std::vector<RobotId> charge_ends;
  std::int64_t barrier_failures = 0;

  void clear() {
    deaths.clear();
    failures.clear();
    pickups.clear();
    deliveries.clear();
    charge_starts.clear();
    charge_ends.clear();
    barrier_failures = 0;
  }
};

}  // namespace endure
