// `endure trace`: a Robotarium script replayed step for step, for conformance against the Python
// simulator (docs/robotarium-conformance.md, robotarium-model.md §3, §6, §7, §11).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "endure/core/vec2.hpp"
#include "endure/motion/robotarium_profile.hpp"
#include "endure/scenario/scenario_def.hpp"

namespace endure {

/// The nominal controller a trace runs, with the profile's library defaults (§7): the
/// scenario's Controller.
using TraceController = Controller;

/// The safety filter between controller and `step()` (§5).
enum class TraceBarrier {
  kNone,                 ///< "none": commands go straight to the simulator
  kUnicycleWithBoundary  ///< "unicycle_with_boundary": the unicycle barrier with the arena box
};

/// A parsed trace input (io/trace_input.hpp reads it from JSON). One fixed goal per robot.
struct TraceInput {
  std::string profile_name = "v1";  ///< "v1" or "v2"
  RobotariumProfile profile = robotarium_v1();
  std::int64_t iterations = 0;  ///< K: number of `step()` calls
  TraceController controller = TraceController::kSiPosition;
  TraceBarrier barrier = TraceBarrier::kNone;
  std::vector<Pose> initial_poses;  ///< [x, y, theta] per robot (m, m, rad)
  std::vector<Vec2> goals;          ///< [x, y] per robot (m)
};

/// Runs the trace and writes CSV: header `iteration,robot,x,y,theta`, then one row per robot
/// after each of the K steps (iteration 1..K, robot 0-based), every number as %.17g.
void run_trace(const TraceInput& input, std::ostream& csv);

}  // namespace endure
