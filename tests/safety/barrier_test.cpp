#include "endure/safety/barrier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "endure/core/geometry.hpp"

namespace endure {
namespace {

// Test-side Robotarium pieces: SI position controller (§7), si_to_uni dynamics (§6), Euler step.
Vec2 si_controller(Vec2 position, Vec2 goal) {
  Vec2 dxi = goal - position;
  const double speed = norm(dxi);
  if (speed > 0.15) dxi = (0.15 / speed) * dxi;
  return dxi;
}

Twist si_to_uni(Vec2 dxi, const Pose& p) {
  const double f = std::cos(p.theta) * dxi.x + std::sin(p.theta) * dxi.y;
  const double q = -std::sin(p.theta) * dxi.x + std::cos(p.theta) * dxi.y;
  return Twist{f, kPi * std::atan2(q, f) / (kPi / 2.0)};
}

void euler_step(Pose& p, Twist u, double dt_s) {
  p.x += dt_s * u.v * std::cos(p.theta);
  p.y += dt_s * u.v * std::sin(p.theta);
  p.theta = wrap_angle(p.theta + dt_s * u.omega);
}

Vec2 si_point(const Pose& p, double d) {
  return {p.x + d * std::cos(p.theta), p.y + d * std::sin(p.theta)};
}

// Drives every robot to its goal with the SI controller for `steps`, optionally through the
// barrier, and calls `check(poses)` after every step.
template <typename Check>
BarrierStats drive(std::vector<Pose>& poses, const std::vector<Vec2>& goals, int steps,
                   UnicycleBarrier* barrier, Check check) {
  BarrierStats stats;
  std::vector<Twist> twists(poses.size());
  for (int step = 0; step < steps; ++step) {
    for (size_t i = 0; i < poses.size(); ++i)
      twists[i] = si_to_uni(si_controller(poses[i].position(), goals[i]), poses[i]);
    if (barrier != nullptr) barrier->filter(poses, twists, stats);
    for (size_t i = 0; i < poses.size(); ++i) euler_step(poses[i], twists[i], 0.033);
    check(poses);
  }
  return stats;
}

struct ProfileCase {
  const char* name;
  RobotariumProfile profile;
};

std::vector<ProfileCase> both_profiles() {
  return {{"v1", robotarium_v1()}, {"v2", robotarium_v2()}};
}

TEST(UnicycleBarrier, KeepsHeadOnPairApart) {
  for (const auto& [name, profile] : both_profiles()) {
    const double d = profile.barrier_projection_m;
    const double ds = profile.barrier_safety_radius_m;
    std::vector<Pose> poses = {{-0.6, 0.0, 0.0}, {0.6, 0.01, kPi}};
    const std::vector<Vec2> goals = {{0.6, 0.0}, {-0.6, 0.0}};
    UnicycleBarrier barrier(profile);
    double min_si = 1e9;
    const BarrierStats stats = drive(poses, goals, 600, &barrier, [&](const auto& p) {
      min_si = std::min(min_si, distance(si_point(p[0], d), si_point(p[1], d)));
    });
    EXPECT_GE(min_si, ds - 0.005) << name;
    EXPECT_EQ(stats.solves, 600) << name;
    EXPECT_EQ(stats.failures, 0) << name;
    EXPECT_GT(stats.active_rows, 0) << name;

    // Without the barrier the same commands drive them through each other.
    std::vector<Pose> free_poses = {{-0.6, 0.0, 0.0}, {0.6, 0.01, kPi}};
    double min_centre = 1e9;
    drive(free_poses, goals, 600, nullptr, [&](const auto& p) {
      min_centre = std::min(min_centre, distance(p[0].position(), p[1].position()));
    });
    EXPECT_LT(min_centre, profile.collision_diameter_m) << name;
  }
}

TEST(UnicycleBarrier, KeepsRobotsInsideBoundary) {
  for (const auto& [name, profile] : both_profiles()) {
    const double d = profile.barrier_projection_m;
    // Robot 0 drives at full speed into the +x wall, robot 1 into the +y wall, robot 2 into the
    // -x/-y corner; a lone robot would be unprotected, so there are three.
    std::vector<Pose> poses = {{1.2, 0.0, 0.0}, {0.0, 0.6, kPi / 2}, {-1.2, -0.6, -3 * kPi / 4}};
    UnicycleBarrier barrier(profile);
    BarrierStats stats;
    std::vector<Twist> twists(3);
    const double m = profile.boundary_margin_m;
    for (int step = 0; step < 300; ++step) {
      std::fill(twists.begin(), twists.end(), Twist{0.2, 0.0});
      ASSERT_TRUE(barrier.filter(poses, twists, stats)) << name;
      for (size_t i = 0; i < poses.size(); ++i) euler_step(poses[i], twists[i], 0.033);
      for (const Pose& p : poses) {
        const Vec2 s = si_point(p, d);
        EXPECT_LE(s.x, profile.boundary_x_max_m - m + 1e-3) << name;
        EXPECT_GE(s.x, profile.boundary_x_min_m + m - 1e-3) << name;
        EXPECT_LE(s.y, profile.boundary_y_max_m - m + 1e-3) << name;
        EXPECT_GE(s.y, profile.boundary_y_min_m + m - 1e-3) << name;
      }
    }
    // They creep up to the walls (the cubic rows slow them as h^3), not stopped far away.
    EXPECT_GT(si_point(poses[0], d).x, profile.boundary_x_max_m - m - 0.05) << name;
    EXPECT_GT(si_point(poses[1], d).y, profile.boundary_y_max_m - m - 0.05) << name;
  }
}

TEST(UnicycleBarrier, LeavesCommandsUntouchedWhenNoRowIsActive) {
  for (const auto& [name, profile] : both_profiles()) {
    const std::vector<Pose> poses = {
        {-1.0, -0.5, 0.3}, {0.0, 0.0, 1.0}, {1.0, 0.5, -2.0}, {-1.0, 0.5, 3.0}, {1.0, -0.5, 0.0}};
    const std::vector<Twist> input = {
        {0.1, 0.5}, {0.05, -1.0}, {0.12, 0.0}, {-0.08, 0.3}, {0.0, 2.0}};
    std::vector<Twist> twists = input;
    UnicycleBarrier barrier(profile);
    BarrierStats stats;
    ASSERT_TRUE(barrier.filter(poses, twists, stats)) << name;
    EXPECT_EQ(twists, input) << name;
    EXPECT_EQ(stats.solves, 1);
    EXPECT_EQ(stats.active_rows, 0);
  }
}

TEST(UnicycleBarrier, LoneRobotIsNotFiltered) {
  const std::vector<Pose> poses = {{1.59, 0.0, 0.0}};  // at the wall, driving into it
  std::vector<Twist> twists = {{0.2, 5.0}};
  UnicycleBarrier barrier(robotarium_v1());
  BarrierStats stats;
  EXPECT_TRUE(barrier.filter(poses, twists, stats));
  EXPECT_EQ(twists[0], (Twist{0.2, 5.0}));  // not even the omega clamp
  EXPECT_EQ(stats.solves, 0);
}

// Rebuilds the rows of robotarium-model.md §5 for three free robots and compares them with the
// barrier's QP, then checks that the answer satisfies the KKT conditions of that QP.
TEST(UnicycleBarrier, SolvesTheReferenceQpExactly) {
  for (const auto& [name, profile] : both_profiles()) {
    const double d = profile.barrier_projection_m;
    const std::vector<Pose> poses = {{0.0, 0.0, 0.0}, {0.22, 0.03, kPi}, {0.1, 0.2, -kPi / 2}};
    std::vector<Twist> twists = {{0.15, 0.4}, {0.15, -0.2}, {0.1, 0.0}};
    std::vector<double> u_hat;
    for (size_t i = 0; i < poses.size(); ++i) {
      const double c = std::cos(poses[i].theta), s = std::sin(poses[i].theta);
      u_hat.push_back(twists[i].v * c - d * twists[i].omega * s);
      u_hat.push_back(twists[i].v * s + d * twists[i].omega * c);
    }
    UnicycleBarrier barrier(profile);
    BarrierStats stats;
    ASSERT_TRUE(barrier.filter(poses, twists, stats)) << name;
    const DenseQp qp = barrier.last_qp();
    const bool v2 = profile.version == RobotariumVersion::kV2;
    ASSERT_EQ(qp.n, 6);
    ASSERT_EQ(qp.m, 3 + 12 + (v2 ? 24 : 0)) << name;

    // Expected rows, reference order: pairs (0,1), (0,2), (1,2); 4 boundary rows per robot;
    // v2: 8 octagon rows per robot.
    std::vector<std::vector<double>> rows;
    std::vector<double> bounds;
    const double ds = profile.barrier_safety_radius_m, gamma = profile.barrier_gain;
    for (int i = 0; i < 3; ++i) {
      for (int j = i + 1; j < 3; ++j) {
        const Vec2 diff = si_point(poses[i], d) - si_point(poses[j], d);
        std::vector<double> row(6, 0.0);
        row[2 * i] = -2 * diff.x, row[2 * i + 1] = -2 * diff.y;
        row[2 * j] = 2 * diff.x, row[2 * j + 1] = 2 * diff.y;
        rows.push_back(row);
        bounds.push_back(gamma * std::pow(norm_sq(diff) - ds * ds, 3));
      }
    }
    const double k = profile.boundary_gain, m = profile.boundary_margin_m;
    for (int i = 0; i < 3; ++i) {
      const Vec2 p = si_point(poses[i], d);
      const double limits[4] = {std::pow(profile.boundary_y_max_m - m - p.y, 3),
                                std::pow(p.y - profile.boundary_y_min_m - m, 3),
                                std::pow(profile.boundary_x_max_m - m - p.x, 3),
                                std::pow(p.x - profile.boundary_x_min_m - m, 3)};
      const int index[4] = {2 * i + 1, 2 * i + 1, 2 * i, 2 * i};
      for (int r = 0; r < 4; ++r) {
        std::vector<double> row(6, 0.0);
        row[index[r]] = r % 2 == 0 ? 1.0 : -1.0;
        rows.push_back(row);
        bounds.push_back(k * limits[r]);
      }
    }
    if (v2) {
      for (int i = 0; i < 3; ++i) {
        for (int r = 0; r < 8; ++r) {
          std::vector<double> row(6, 0.0);
          row[2 * i] = std::cos(r * kPi / 4);
          row[2 * i + 1] = std::sin(r * kPi / 4);
          rows.push_back(row);
          bounds.push_back(0.2 * std::cos(kPi / 8));
        }
      }
    }
    for (int r = 0; r < qp.m; ++r) {
      for (int c = 0; c < 6; ++c) EXPECT_NEAR(qp.a[r * 6 + c], rows[r][c], 1e-15) << r;
      EXPECT_NEAR(qp.b[r], bounds[r], 1e-12 * (1 + std::abs(bounds[r]))) << r;
    }
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(qp.g[c], -u_hat[c], 1e-15);

    // KKT of min 0.5|u|^2 - u_hat'u s.t. A u <= b at the returned u.
    const auto u = barrier.last_solution();
    const auto active = barrier.solver().active_set();
    const auto lambda = barrier.solver().multipliers();
    ASSERT_FALSE(active.empty()) << name << ": the state was meant to make rows bind";
    std::vector<double> grad(6);
    for (int c = 0; c < 6; ++c) grad[c] = u[c] - u_hat[c];
    for (size_t a = 0; a < active.size(); ++a) {
      EXPECT_GE(lambda[a], 0.0);
      for (int c = 0; c < 6; ++c) grad[c] += lambda[a] * rows[active[a]][c];
    }
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(grad[c], 0.0, 1e-12) << name;
    for (int r = 0; r < qp.m; ++r) {
      double au = 0.0;
      for (int c = 0; c < 6; ++c) au += rows[r][c] * u[c];
      EXPECT_LE(au, bounds[r] + 1e-12) << name << " row " << r;
      const bool is_active = std::find(active.begin(), active.end(), r) != active.end();
      if (is_active) {
        EXPECT_NEAR(au, bounds[r], 1e-12) << name << " row " << r;
      }
    }
    // The unicycle commands are u mapped back (v1 would clamp omega, not reached here).
    for (int i = 0; i < 3; ++i) {
      const double c = std::cos(poses[i].theta), s = std::sin(poses[i].theta);
      EXPECT_NEAR(twists[i].v, c * u[2 * i] + s * u[2 * i + 1], 1e-15);
      EXPECT_NEAR(twists[i].omega, (-s * u[2 * i] + c * u[2 * i + 1]) / d, 1e-13);
    }
  }
}

TEST(UnicycleBarrier, V1PrescalesWhereV2UsesOctagon) {
  // Two far-apart robots, robot 0 asked for 0.4 m/s straight ahead (SI speed 0.4).
  const std::vector<Pose> poses = {{0.0, 0.0, 0.0}, {-1.0, 0.5, 0.0}};
  std::vector<Twist> v1_twists = {{0.4, 0.0}, {0.0, 0.0}};
  std::vector<Twist> v2_twists = v1_twists;
  BarrierStats stats;
  UnicycleBarrier v1(robotarium_v1());
  UnicycleBarrier v2(robotarium_v2());
  ASSERT_TRUE(v1.filter(poses, v1_twists, stats));
  ASSERT_TRUE(v2.filter(poses, v2_twists, stats));
  EXPECT_NEAR(v1_twists[0].v, 0.2, 1e-15);  // scaled to the magnitude limit before the QP
  EXPECT_EQ(v1.last_qp().m, 1 + 4 * 2);     // no octagon rows
  EXPECT_NEAR(v2_twists[0].v, 0.2 * std::cos(kPi / 8), 1e-15);  // projected on the +x facet
  EXPECT_EQ(v2.last_qp().m, 1 + 12 * 2);
  for (const auto& t : {v1_twists[0], v2_twists[0]}) EXPECT_NEAR(t.omega, 0.0, 1e-12);
}

TEST(UnicycleBarrier, V1ClampsOmegaV2DoesNot) {
  // Pure rotation at 3.5 rad/s: SI speed 3.5 d (0.175 in v1, 0.105 in v2), inside both limits.
  const std::vector<Pose> poses = {{0.0, 0.0, 0.0}, {-1.0, 0.5, 0.0}};
  std::vector<Twist> v1_twists = {{0.0, 3.5}, {0.0, 0.0}};
  std::vector<Twist> v2_twists = v1_twists;
  BarrierStats stats;
  ASSERT_TRUE(UnicycleBarrier(robotarium_v1()).filter(poses, v1_twists, stats));
  ASSERT_TRUE(UnicycleBarrier(robotarium_v2()).filter(poses, v2_twists, stats));
  EXPECT_EQ(v1_twists[0].omega, kPi);
  EXPECT_EQ(v2_twists[0].omega, 3.5);
}

// Robot 0's SI point is past the +x margin (wall row: move left) and a fixed robot overlaps it
// from the left (pair row: move right): the QP is infeasible in both profiles.
std::vector<Pose> infeasible_state(const RobotariumProfile& profile) {
  const double d = profile.barrier_projection_m;
  return {{1.55 - d, 0.0, 0.0}, {1.45 - d, 0.0, 0.0}, {-1.0, 0.0, 0.0}};
}

TEST(UnicycleBarrier, V1UsesLastIterateWhenQpFails) {
  const RobotariumProfile profile = robotarium_v1();
  const std::vector<Pose> poses = infeasible_state(profile);
  std::vector<Twist> twists = {{0.1, 0.0}, {0.1, 0.0}, {0.1, 0.5}};
  const std::vector<std::uint8_t> fixed = {0, 1, 0};
  UnicycleBarrier barrier(profile);
  BarrierStats stats;
  EXPECT_FALSE(barrier.filter(poses, twists, stats, {.fixed = fixed}));
  EXPECT_EQ(stats.solves, 1);
  EXPECT_EQ(stats.failures, 1);
  EXPECT_EQ(twists[1], Twist{});  // fixed
  // Robot 2 is in no binding row: the last iterate keeps its command.
  EXPECT_NEAR(twists[2].v, 0.1, 1e-15);
  EXPECT_NEAR(twists[2].omega, 0.5, 1e-13);
  EXPECT_NE(twists[0], Twist{});
}

TEST(UnicycleBarrier, V2StopsEveryRobotWhenQpFails) {
  const RobotariumProfile profile = robotarium_v2();
  const std::vector<Pose> poses = infeasible_state(profile);
  std::vector<Twist> twists = {{0.1, 0.0}, {0.1, 0.0}, {0.1, 0.5}};
  const std::vector<std::uint8_t> fixed = {0, 1, 0};
  UnicycleBarrier barrier(profile);
  BarrierStats stats;
  EXPECT_FALSE(barrier.filter(poses, twists, stats, {.fixed = fixed}));
  EXPECT_EQ(stats.failures, 1);
  for (const Twist& t : twists) EXPECT_EQ(t, Twist{});
}

TEST(UnicycleBarrier, FixedRobotsDoNotMoveAndAreAvoided) {
  for (const auto& [name, profile] : both_profiles()) {
    const double d = profile.barrier_projection_m;
    std::vector<Pose> poses = {{-0.6, 0.0, 0.0}, {0.0, 0.02, 0.0}, {0.8, 0.6, 0.0}};
    const Pose parked = poses[1];
    const std::vector<Vec2> goals = {{0.6, 0.0}, {-0.6, 0.0}, {0.8, -0.6}};
    const std::vector<std::uint8_t> fixed = {0, 1, 0};
    UnicycleBarrier barrier(profile);
    BarrierStats stats;
    std::vector<Twist> twists(3);
    double min_si = 1e9;
    for (int step = 0; step < 400; ++step) {
      for (size_t i = 0; i < 3; ++i)
        twists[i] = si_to_uni(si_controller(poses[i].position(), goals[i]), poses[i]);
      ASSERT_TRUE(barrier.filter(poses, twists, stats, {.fixed = fixed})) << name;
      EXPECT_EQ(twists[1], Twist{}) << name;
      for (size_t i = 0; i < 3; ++i) euler_step(poses[i], twists[i], 0.033);
      min_si = std::min(min_si, distance(si_point(poses[0], d), si_point(poses[1], d)));
    }
    EXPECT_EQ(poses[1], parked) << name;
    EXPECT_GE(min_si, profile.barrier_safety_radius_m - 0.005) << name;
    EXPECT_LT(distance(poses[2].position(), goals[2]), 0.05) << name;  // others carry on
  }
}

TEST(UnicycleBarrier, ObstacleRowsKeepRobotOutOfDiscAndPolygon) {
  ObstaclesDef disc;
  disc.discs.push_back({{0.0, 0.0}, 0.2});
  disc.clearance_m = 0.1;
  ObstaclesDef square;
  square.polygons.push_back({{{-0.2, -0.2}, {0.2, -0.2}, {0.2, 0.2}, {-0.2, 0.2}}});
  square.clearance_m = 0.1;
  for (const auto& [name, profile] : both_profiles()) {
    const double d = profile.barrier_projection_m;
    for (const bool use_disc : {true, false}) {
      const ObstaclesDef& obstacles = use_disc ? disc : square;
      // Robot 0 is aimed through the obstacle; robot 1 idles far away (N >= 2 for the barrier).
      std::vector<Pose> poses = {{-0.8, 0.03, 0.0}, {-1.3, 0.8, 0.0}};
      const std::vector<Vec2> goals = {{0.8, 0.03}, {-1.3, 0.8}};
      UnicycleBarrier barrier(profile, obstacles);
      double min_clear = 1e9;
      const BarrierStats stats = drive(poses, goals, 600, &barrier, [&](const auto& p) {
        const Vec2 s = si_point(p[0], d);
        const double clear = use_disc ? distance(s, {0.0, 0.0}) - 0.2
                                      : distance_to_polygon(s, square.polygons[0].vertices_m);
        min_clear = std::min(min_clear, clear);
      });
      EXPECT_GE(min_clear, 0.1 - 0.005) << name << (use_disc ? " disc" : " square");
      EXPECT_EQ(stats.failures, 0);
      EXPECT_GT(stats.active_rows, 0);
      // Without obstacle rows the same run goes straight through.
      UnicycleBarrier blind(profile);
      std::vector<Pose> blind_poses = {{-0.8, 0.03, 0.0}, {-1.3, 0.8, 0.0}};
      double blind_clear = 1e9;
      drive(blind_poses, goals, 600, &blind, [&](const auto& p) {
        blind_clear = std::min(blind_clear, distance(p[0].position(), {0.0, 0.0}));
      });
      EXPECT_LT(blind_clear, 0.1) << name;
    }
  }
}

}  // namespace
}  // namespace endure
