#include "endure/sim/trace.hpp"

#include <cstdio>
#include <span>

#include "endure/core/assert.hpp"
#include "endure/motion/robotarium.hpp"
#include "endure/safety/barrier.hpp"

namespace endure {

namespace {

// What the user's script computes before the barrier, with the library defaults (§6, §7).
Twist nominal_command(const Pose& pose, Vec2 goal, TraceController controller,
                      const RobotariumProfile& profile) {
  if (controller == TraceController::kSiPosition) {
    const Vec2 dxi = si_position_controller(pose.position(), goal, profile);
    return si_to_uni_dynamics(dxi, pose.theta, profile);
  }
  if (profile.version == RobotariumVersion::kV1) {
    return clf_unicycle_position_controller(pose, goal, profile);
  }
  return uni_position_controller(pose, goal, profile);
}

void compute_commands(std::span<const Pose> poses, std::span<const Vec2> goals,
                      TraceController controller, const RobotariumProfile& profile,
                      std::span<Twist> commands) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    commands[i] = nominal_command(poses[i], goals[i], controller, profile);
  }
}

void write_rows(std::int64_t iteration, std::span<const Pose> poses, std::ostream& csv) {
  char line[128];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    // %.17g round-trips every double, so a text diff is a bitwise comparison.
    const int n =
        std::snprintf(line, sizeof line, "%lld,%zu,%.17g,%.17g,%.17g\n",
                      static_cast<long long>(iteration), i, poses[i].x, poses[i].y, poses[i].theta);
    csv.write(line, n);
  }
}

}  // namespace

void run_trace(const TraceInput& input, std::ostream& csv) {
  ENDURE_ASSERT(input.initial_poses.size() == input.goals.size(), "one goal per robot");
  const RobotariumProfile& profile = input.profile;
  std::vector<Pose> poses = input.initial_poses;
  std::vector<Twist> commands(poses.size());
  // The exact fast path: the reference's optimum, at a cost that grows with the team, not its
  // cube (oversized clusters are solved robot by robot, safety/barrier.hpp).
  UnicycleBarrier barrier(profile, {}, BarrierOptions{true, false});
  BarrierStats stats;
  const bool filtered = input.barrier == TraceBarrier::kUnicycleWithBoundary;
  csv << "iteration,robot,x,y,theta\n";
  for (std::int64_t k = 1; k <= input.iterations; ++k) {
    compute_commands(poses, input.goals, input.controller, profile, commands);
    // A failed QP is an expected outcome: the profile's failure rule already shaped the commands.
    if (filtered) barrier.filter(poses, commands, stats);
    step_unicycles(poses, commands, profile);
    write_rows(k, poses, csv);
  }
}

}  // namespace endure
