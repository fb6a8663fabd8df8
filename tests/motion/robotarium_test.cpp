#include "endure/motion/robotarium.hpp"

#include <gtest/gtest.h>

#include <random>

#include <cmath>
#include <vector>

namespace endure {

namespace {
const RobotariumProfile kV1 = robotarium_v1();
const RobotariumProfile kV2 = robotarium_v2();
constexpr double kTight = 1e-15;
}  // namespace

TEST(Threshold, UnclippedCommandSurvivesTheRoundTrip) {
  // Wheels 31.25*(0.2 -+ 0.105*0.5) = 4.609375 and 7.890625 rad/s: inside the limit.
  const Twist u{0.1, 0.5};
  EXPECT_FALSE(exceeds_wheel_limits(u, kV1));
  const WheelSpeeds w = unicycle_to_wheels(u, kV1);
  EXPECT_NEAR(w.left_radps, 4.609375, kTight * 10);
  EXPECT_NEAR(w.right_radps, 7.890625, kTight * 10);
  const Twist t = threshold_twist(u, kV1);
  EXPECT_NEAR(t.v, 0.1, kTight);
  EXPECT_NEAR(t.omega, 0.5, kTight);
}

TEST(Threshold, BothWheelsClippedCapsLinearSpeedAt02) {
  const Twist t = threshold_twist({0.3, 0.0}, kV1);  // both wheels 18.75 rad/s
  EXPECT_TRUE(exceeds_wheel_limits({0.3, 0.0}, kV1));
  EXPECT_NEAR(t.v, 0.2, kTight);
  EXPECT_EQ(t.omega, 0.0);
  const Twist back = threshold_twist({-0.3, 0.0}, kV2);
  EXPECT_NEAR(back.v, -0.2, kTight);
}

TEST(Threshold, OneWheelClippedChangesCurvature) {
  // v1: left 31.25*(0.3-0.105) = 6.09375, right 31.25*0.405 = 12.65625 -> 12.5.
  const Twist t = threshold_twist({0.15, 1.0}, kV1);
  EXPECT_NEAR(t.v, 0.008 * (6.09375 + 12.5), 1e-14);
  EXPECT_NEAR(t.omega, (0.016 / 0.105) * (12.5 - 6.09375), 1e-14);
  // A clip, not a common rescale: the turning radius v/omega is not kept.
  EXPECT_GT(std::abs(t.omega / t.v - 1.0 / 0.15), 0.05);
}

TEST(Threshold, PureRotationLimitDependsOnBaseLength) {
  const Twist t1 = threshold_twist({0.0, 10.0}, kV1);
  const Twist t2 = threshold_twist({0.0, -10.0}, kV2);
  EXPECT_NEAR(t1.omega, 3.8095238095238, 1e-12);   // 2*12.5*0.016/0.105
  EXPECT_NEAR(t2.omega, -3.6363636363636, 1e-12);  // 2*12.5*0.016/0.11
  EXPECT_EQ(t1.v, 0.0);
}

TEST(StepUnicycles, ForwardEulerUsesTheOldHeading) {
  std::vector<Pose> poses{{0.0, 0.0, 0.0}, {1.0, 1.0, kPi / 2}};
  const std::vector<Twist> cmds{{0.1, 1.0}, {0.1, 0.0}};
  step_unicycles(poses, cmds, kV1);
  EXPECT_NEAR(poses[0].x, 0.0033, kTight);
  EXPECT_EQ(poses[0].y, 0.0);  // heading before the step was 0
  EXPECT_NEAR(poses[0].theta, 0.033, kTight);
  EXPECT_NEAR(poses[1].x, 1.0, kTight);
  EXPECT_NEAR(poses[1].y, 1.0033, kTight);
}

// Given the old poses' headings, the step moves with them and leaves the new poses' in their
// place, bit for bit what heading_of() gives, and the same poses as computing them itself.
TEST(StepUnicycles, GivenHeadingsAreUpdatedToTheNewPoses) {
  std::vector<Pose> poses{{0.0, 0.0, 0.3}, {1.0, 1.0, kPi - 0.01}, {-0.5, 0.2, -2.0}};
  std::vector<Pose> reference = poses;
  const std::vector<Twist> cmds{{0.1, 1.0}, {0.05, 2.0}, {0.0, -3.0}};
  std::vector<Heading> headings;
  compute_headings(poses, headings);
  for (int step = 0; step < 3; ++step) {
    step_unicycles(poses, cmds, kV2, headings);
    step_unicycles(reference, cmds, kV2);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      EXPECT_EQ(poses[i].x, reference[i].x);
      EXPECT_EQ(poses[i].y, reference[i].y);
      EXPECT_EQ(poses[i].theta, reference[i].theta);
      EXPECT_EQ(headings[i].cos, std::cos(poses[i].theta));
      EXPECT_EQ(headings[i].sin, std::sin(poses[i].theta));
    }
  }
}

TEST(StepUnicycles, HeadingWrapsAcrossPi) {
  std::vector<Pose> poses{{0, 0, kPi - 0.01}, {0, 0, -kPi + 0.01}};
  const std::vector<Twist> cmds{{0.0, 1.0}, {0.0, -1.0}};
  step_unicycles(poses, cmds, kV2);
  EXPECT_NEAR(poses[0].theta, -kPi + 0.023, 1e-12);
  EXPECT_NEAR(poses[1].theta, kPi - 0.023, 1e-12);
}

TEST(StepUnicycles, EachVersionKeepsItsOwnRoundingOrder) {
  // v1 computes x + (dt*cos th)*v, V2 x + (dt*v)*cos th. Find inputs where the two orders round
  // differently, and check that each version matches its own order bit for bit.
  int differing = 0;
  for (int i = 1; i <= 200; ++i) {
    const double th = 0.0137 * i - 1.3;
    const Twist u = threshold_twist({0.0011 * i, 0.0}, kV1);
    const Twist u2 = threshold_twist({0.0011 * i, 0.0}, kV2);
    std::vector<Pose> a{{0.0, -0.2, th}};
    std::vector<Pose> b = a;
    const std::vector<Twist> cmd{{0.0011 * i, 0.0}};
    step_unicycles(a, cmd, kV1);
    step_unicycles(b, cmd, kV2);
    EXPECT_EQ(a[0].x, 0.0 + (0.033 * std::cos(th)) * u.v);
    EXPECT_EQ(b[0].x, 0.0 + (0.033 * u2.v) * std::cos(th));
    const double v1_order = 0.0 + (0.033 * std::cos(th)) * u2.v;
    if (v1_order != b[0].x) ++differing;
  }
  EXPECT_GT(differing, 0) << "the test inputs never tell the two orders apart";
}

TEST(SiPositionController, ProportionalWithMagnitudeCap) {
  const Vec2 near = si_position_controller({0, 0}, {0.1, 0.05}, kV1);
  EXPECT_NEAR(near.x, 0.1, kTight);
  EXPECT_NEAR(near.y, 0.05, kTight);
  const Vec2 near2 = si_position_controller({0, 0}, {0.1, 0.05}, kV2);  // gains 0.8
  EXPECT_NEAR(near2.x, 0.08, kTight);
  EXPECT_NEAR(near2.y, 0.04, kTight);
  const Vec2 far = si_position_controller({0, 0}, {0.3, 0.4}, kV1);  // norm 0.5 -> 0.15
  EXPECT_NEAR(far.x, 0.09, kTight);
  EXPECT_NEAR(far.y, 0.12, kTight);
  const Vec2 far2 = si_position_controller({1, 1}, {-2, 1}, kV2);
  EXPECT_NEAR(far2.x, -0.15, kTight);
  EXPECT_EQ(far2.y, 0.0);
}

TEST(SiToUniDynamics, HeadingErrorMapsToOmegaLimit) {
  const Twist ahead = si_to_uni_dynamics({0.1, 0.0}, 0.0, kV1);
  EXPECT_NEAR(ahead.v, 0.1, kTight);
  EXPECT_EQ(ahead.omega, 0.0);
  const Twist left = si_to_uni_dynamics({0.0, 0.1}, 0.0, kV2);  // 90 deg error -> w_lim = pi
  EXPECT_NEAR(left.v, 0.0, kTight);
  EXPECT_NEAR(left.omega, kPi, 1e-12);
  const Twist right = si_to_uni_dynamics({0.1, 0.0}, kPi / 2, kV1);
  EXPECT_NEAR(right.omega, -kPi, 1e-12);
  // Nearly behind: up to 2*w_lim, uncapped (the wheel clip handles it later).
  const Twist behind = si_to_uni_dynamics({-0.1, 1e-6}, 0.0, kV1);
  EXPECT_NEAR(behind.v, -0.1, kTight);
  EXPECT_NEAR(behind.omega, 2 * kPi, 1e-3);
}

TEST(ClfUnicyclePositionController, GainsTimesDistance) {
  const Twist ahead = clf_unicycle_position_controller({0, 0, 0}, {1, 0}, kV1);
  EXPECT_NEAR(ahead.v, 0.8, kTight);
  EXPECT_EQ(ahead.omega, 0.0);
  const Twist side = clf_unicycle_position_controller({0, 0, 0}, {0, 0.5}, kV1);
  EXPECT_NEAR(side.v, 0.0, 1e-15);
  EXPECT_NEAR(side.omega, 1.5, kTight);  // 3 * 0.5 * sin(pi/2)
  const Twist turn = clf_unicycle_position_controller({0, 0, kPi / 2}, {2, 0}, kV1);
  EXPECT_NEAR(turn.omega, -6.0, 1e-12);
}

TEST(UniPositionController, ControlsTheLookAheadPoint) {
  // Look-ahead point (0.03, 0): goal 0.47 m ahead -> capped to 0.15 m/s straight on.
  const Twist ahead = uni_position_controller({0, 0, 0}, {0.5, 0}, kV2);
  EXPECT_NEAR(ahead.v, 0.15, kTight);
  EXPECT_NEAR(ahead.omega, 0.0, kTight);
  // Goal 0.1 m to the left of the point: SI (0, 0.08) -> omega = 0.08 / 0.03.
  const Twist left = uni_position_controller({0, 0, 0}, {0.03, 0.1}, kV2);
  EXPECT_NEAR(left.v, 0.0, kTight);
  EXPECT_NEAR(left.omega, 0.08 / 0.03, 1e-12);
}

TEST(SiUniMapping, RoundTripsInBothVersions) {
  for (const RobotariumVersion version : {RobotariumVersion::kV1, RobotariumVersion::kV2}) {
    for (double th = -3.0; th <= 3.0; th += 0.7) {
      const Twist u{0.13, -1.7};
      const Vec2 xi = uni_to_si_velocity(u, th, 0.05);
      const Twist back = si_to_uni_mapping(xi, th, 0.05, 0.0, version);
      EXPECT_NEAR(back.v, u.v, 1e-14);
      EXPECT_NEAR(back.omega, u.omega, 1e-12);
    }
  }
  const Pose p{0.5, -0.25, kPi / 2};
  const Vec2 point = uni_to_si_state(p, 0.05);
  EXPECT_NEAR(point.x, 0.5, kTight);
  EXPECT_NEAR(point.y, -0.2, kTight);
}

TEST(SiUniMapping, V1ClampsOmegaV2DoesNot) {
  const Vec2 sideways{0.0, 0.2};  // 0.2 / 0.05 = 4 rad/s
  EXPECT_NEAR(si_to_uni_mapping(sideways, 0.0, 0.05, kPi).omega, kPi, kTight);
  EXPECT_NEAR(si_to_uni_mapping(-sideways, 0.0, 0.05, kPi).omega, -kPi, kTight);
  EXPECT_NEAR(si_to_uni_mapping(sideways, 0.0, 0.05, 0.0, RobotariumVersion::kV2).omega, 4.0,
              1e-12);
}

TEST(AtPosition, ToleranceIsInclusive) {
  EXPECT_TRUE(at_position({0.02, 0.0}, {0.0, 0.0}, 0.02));
  EXPECT_FALSE(at_position({0.0201, 0.0}, {0.0, 0.0}, 0.02));
  EXPECT_TRUE(at_position({1.0, 1.0}, {1.03, 1.03}, kV2.at_position_tolerance_m));
}

TEST(CountViolations, CollisionCircleSitsAheadOfTheAxle) {
  ViolationCounts c;
  // Facing each other 0.18 m apart: circle centres 0.13 m apart <= 0.135.
  const std::vector<Pose> facing{{0, 0, 0}, {0.18, 0, kPi}};
  const std::vector<Twist> still(2);
  count_violations(facing, still, kV1, c);
  EXPECT_EQ(c.collision_pairs, 1);
  EXPECT_EQ(c.collision_steps, 1);
  EXPECT_NEAR(c.min_distance_m, 0.13, 1e-12);
  // Same centres, facing away: 0.23 m, no collision.
  ViolationCounts away;
  count_violations(std::vector<Pose>{{0, 0, kPi}, {0.18, 0, 0}}, still, kV1, away);
  EXPECT_EQ(away.collision_pairs, 0);
  EXPECT_EQ(away.collision_steps, 0);
}

TEST(CountViolations, CountsPairsPerStepAndAccumulates) {
  const std::vector<Pose> cluster{{0, 0, 0}, {0.05, 0, 0}, {0, 0.05, 0}, {1, 0.5, 0}};
  const std::vector<Twist> still(4);
  ViolationCounts c;
  count_violations(cluster, still, kV2, c);
  count_violations(cluster, still, kV2, c);
  EXPECT_EQ(c.collision_pairs, 6);  // 3 close pairs, twice
  EXPECT_EQ(c.collision_steps, 2);
  EXPECT_EQ(c.boundary_steps, 0);
  EXPECT_EQ(c.actuator_steps, 0);
}

TEST(CountViolations, BoundaryIsStrictOnTheRobotCentre) {
  ViolationCounts c;
  const std::vector<Twist> still(3);
  count_violations(std::vector<Pose>{{1.6, 0, 0}, {0, -1.0, 0}, {-1.6, 1.0, 0}}, still, kV1, c);
  EXPECT_EQ(c.boundary_steps, 0);
  count_violations(std::vector<Pose>{{1.6000001, 0, 0}, {0, -1.01, 0}, {0, 0, 0}}, still, kV1, c);
  EXPECT_EQ(c.boundary_steps, 1);        // V2: one per step
  EXPECT_EQ(c.boundary_robot_steps, 2);  // v1: per robot
}

TEST(CountViolations, ActuatorUsesUnthresholdedCommandsAndSkipsIgnoredRobots) {
  const std::vector<Pose> poses{{0, 0, 0}, {0.05, 0, 0}};
  const std::vector<Twist> cmds{{0.3, 0.0}, {0.1, 0.0}};
  ViolationCounts c;
  count_violations(poses, cmds, kV1, c);
  EXPECT_EQ(c.actuator_steps, 1);
  const std::vector<std::uint8_t> dead{1, 0};
  count_violations(poses, cmds, kV1, c, {.fixed = dead});
  EXPECT_EQ(c.actuator_steps, 1);   // the dead robot's command is not checked
  EXPECT_EQ(c.collision_pairs, 2);  // but it is still a body
}

}  // namespace endure

namespace endure {
namespace {

// Large teams go through the neighbour grid, or take their pairs from the step's near pairs when
// those reach far enough; the counts and the running minimum must be the plain pair loop's
// exactly, on dense and on sparse teams (where the first step finds no pair within the grid's
// first reach and falls back, and the near pairs never reach the closest pair).
TEST(CountViolations, LargeTeamsCountExactlyAsThePlainPairLoop) {
  std::mt19937_64 rng(9);
  for (const double half_width_m : {1.5, 40.0}) {
    std::uniform_real_distribution<double> coord(-half_width_m, half_width_m), turn(-kPi, kPi);
    std::vector<Pose> poses(150);
    for (Pose& p : poses) p = {coord(rng), coord(rng) * 0.6, turn(rng)};
    const std::vector<Twist> still(poses.size());
    ViolationCounts grid_counts, near_counts, plain;
    ViolationScratch scratch, near_scratch;
    NearPairs near;
    SpatialGrid near_grid;
    for (int step = 0; step < 5; ++step) {
      count_violations(poses, still, kV2, grid_counts, scratch);
      find_near_pairs(poses, 1.0, near_grid, near);
      count_violations(poses, still, kV2, near_counts, near_scratch, {.near = &near});
      // The plain loop, as the Robotarium's _validate does it.
      std::int64_t close = 0;
      for (std::size_t i = 0; i < poses.size(); ++i)
        for (std::size_t j = i + 1; j < poses.size(); ++j) {
          const double off = kV2.collision_offset_m;
          const double dx = (poses[i].x + off * std::cos(poses[i].theta)) -
                            (poses[j].x + off * std::cos(poses[j].theta));
          const double dy = (poses[i].y + off * std::sin(poses[i].theta)) -
                            (poses[j].y + off * std::sin(poses[j].theta));
          const double d = std::sqrt(dx * dx + dy * dy);
          plain.min_distance_m = std::min(plain.min_distance_m, d);
          if (d <= kV2.collision_diameter_m) ++close;
        }
      plain.collision_pairs += close;
      ASSERT_EQ(grid_counts.collision_pairs, plain.collision_pairs) << half_width_m;
      ASSERT_EQ(grid_counts.min_distance_m, plain.min_distance_m) << half_width_m;
      ASSERT_EQ(near_counts.collision_pairs, plain.collision_pairs) << half_width_m;
      ASSERT_EQ(near_counts.min_distance_m, plain.min_distance_m) << half_width_m;
      for (Pose& p : poses) p.x += 0.01 * coord(rng) / half_width_m;  // move a little
    }
    EXPECT_GT(grid_counts.collision_pairs + (half_width_m > 10 ? 1 : 0), 0);
  }
}

}  // namespace
}  // namespace endure
