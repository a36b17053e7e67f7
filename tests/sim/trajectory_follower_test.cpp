#include "pats/sim/trajectory_follower.hpp"

#include <gtest/gtest.h>

namespace pats::sim {
namespace {

constexpr double kStart = 10.0;

JointTrajectory oneJoint(bool with_velocities) {
  JointTrajectory t;
  t.joint_names = {"a"};
  t.points.push_back({{1.0}, with_velocities ? std::vector<double>{0.0} : std::vector<double>{}, 2.0, {}});
  return t;
}

TEST(TrajectoryFollower, LinearInterpolationFromTheCurrentPosition) {
  TrajectoryFollower follower;
  follower.start(oneJoint(false), {0.0}, kStart, {});
  ASSERT_TRUE(follower.active());
  const auto mid = follower.setpoint(kStart + 0.5);
  EXPECT_DOUBLE_EQ(mid.positions[0], 0.25);
  EXPECT_DOUBLE_EQ(mid.velocities[0], 0.5);
  const auto after = follower.setpoint(kStart + 5.0);
  EXPECT_DOUBLE_EQ(after.positions[0], 1.0);
  EXPECT_DOUBLE_EQ(after.velocities[0], 0.0);
}

TEST(TrajectoryFollower, HermiteInterpolationIsSmoothAtRest) {
  TrajectoryFollower follower;
  follower.start(oneJoint(true), {0.0}, kStart, {});
  const auto mid = follower.setpoint(kStart + 1.0);
  EXPECT_NEAR(mid.positions[0], 0.5, 1e-12);
  EXPECT_NEAR(mid.velocities[0], 0.75, 1e-12);  // 1.5 · Δq / T at the middle of a rest-to-rest cubic
  EXPECT_NEAR(follower.setpoint(kStart).velocities[0], 0.0, 1e-12);
}

TEST(TrajectoryFollower, SucceedsAbortsAndStops) {
  TrajectoryTolerances tolerances;
  tolerances.path_rad = 0.1;
  tolerances.goal_rad = 0.01;
  tolerances.goal_time_s = 0.5;
  TrajectoryFollower follower;
  follower.start(oneJoint(false), {0.0}, kStart, tolerances);
  follower.update(kStart + 1.0, {0.5});
  EXPECT_TRUE(follower.active());
  follower.update(kStart + 2.0, {0.995});
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kSucceeded);

  follower.start(oneJoint(false), {0.0}, kStart, tolerances);
  follower.update(kStart + 1.0, {0.2});  // 0.3 rad behind
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kAborted);
  EXPECT_NEAR(follower.result().max_path_error_rad, 0.3, 1e-12);

  follower.start(oneJoint(false), {0.0}, kStart, tolerances);
  follower.update(kStart + 2.2, {0.95});
  EXPECT_TRUE(follower.active());  // still within the goal time
  follower.update(kStart + 2.6, {0.95});
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kAborted);

  follower.start(oneJoint(false), {0.0}, kStart, tolerances);
  follower.stop({0.3});
  EXPECT_EQ(follower.result().status, TrajectoryStatus::kStopped);
  EXPECT_FALSE(follower.active());
}

}  // namespace
}  // namespace pats::sim
