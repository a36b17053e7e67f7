#include "pats/sim/joint_trajectory.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

JointLimits twoJoints() { return {{"a", "b"}, {-1.0, -2.0}, {1.0, 2.0}, {1.0, 1.0}, {}, false}; }

JointTrajectory simple() {
  JointTrajectory t;
  t.joint_names = {"b", "a"};
  t.points.push_back({{0.5, 0.2}, {}, 1.0, {}});
  t.points.push_back({{1.0, 0.4}, {}, 2.0, {}});
  return t;
}

TEST(JointTrajectory, ReordersColumnsToTheLimitsOrder) {
  const auto out = normalizeTrajectory(simple(), twoJoints(), {0.0, 0.0});
  ASSERT_EQ(out.points.size(), 2U);
  EXPECT_EQ(out.joint_names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(out.points[0].positions, (std::vector<double>{0.2, 0.5}));
  EXPECT_EQ(out.points[1].positions, (std::vector<double>{0.4, 1.0}));
  EXPECT_DOUBLE_EQ(out.points[1].time_from_start, 2.0);
}

TEST(JointTrajectory, RejectsBadInput) {
  const auto limits = twoJoints();
  const std::vector<double> here{0.0, 0.0};
  auto expectBad = [&](JointTrajectory t) { EXPECT_THROW(normalizeTrajectory(t, limits, here), SimError); };
  auto t = simple();
  t.points.clear();
  expectBad(t);
  t = simple();
  t.joint_names = {"a"};
  expectBad(t);  // wrong joint count
  t = simple();
  t.joint_names = {"a", "a"};
  expectBad(t);  // repeated
  t = simple();
  t.joint_names = {"a", "c"};
  expectBad(t);  // unknown
  t = simple();
  t.points[0].positions = {0.1};
  expectBad(t);  // wrong number of positions
  t = simple();
  t.points[1].positions[0] = std::numeric_limits<double>::quiet_NaN();
  expectBad(t);
  t = simple();
  t.points[1].time_from_start = 1.0;
  expectBad(t);  // not increasing
  t = simple();
  t.points[0].time_from_start = -1.0;
  expectBad(t);
  t = simple();
  t.points[1].positions = {2.5, 0.4};
  expectBad(t);  // b above its upper limit 2
  t = simple();
  t.points[0].time_from_start = 0.1;
  expectBad(t);  // b would move 0.5 rad in 0.1 s, limit 1 rad/s
  t = simple();
  t.points[0].velocities = {0.0, 0.0};
  expectBad(t);  // velocities on some points only
  t = simple();
  t.points[0].time_from_start = 0.0;
  t.points[1].time_from_start = 0.001;
  expectBad(t);  // from the point at t = 0 (skipped) to the next: 0.5 rad in 1 ms
}

TEST(JointTrajectory, KeepsThePointsToComeAndChecksTheSegmentFromTheJunction) {
  const auto limits = twoJoints();
  // A point at t = 0 has passed when the trajectory takes over: skipped, whatever it holds.
  auto t = simple();
  t.points.insert(t.points.begin(), {{0.3, 0.1}, {}, 0.0, {}});
  auto out = normalizeTrajectory(t, limits, {0.0, 0.0});
  ASSERT_EQ(out.points.size(), 2U);
  EXPECT_DOUBLE_EQ(out.points[0].time_from_start, 1.0);
  // Joined 1.5 s into the trajectory at (a, b) = (0.3, 0.9): only the point at 2 s is to come,
  // and the segment to it starts at the junction.
  out = normalizeTrajectory(simple(), limits, TrajectoryJunction{{0.3, 0.9}, {0.0, 0.0}, 1.5});
  ASSERT_EQ(out.points.size(), 1U);
  EXPECT_EQ(out.points[0].positions, (std::vector<double>{0.4, 1.0}));
  // From a junction 0.6 rad away from b's next point, 0.5 s before it: 1.2 rad/s, too fast.
  EXPECT_THROW(normalizeTrajectory(simple(), limits, TrajectoryJunction{{0.3, 0.4}, {}, 1.5}),
               SimError);
  // Every point passed.
  try {
    normalizeTrajectory(simple(), limits, TrajectoryJunction{{0.0, 0.0}, {}, 2.0});
    ADD_FAILURE() << "a trajectory whose points have all passed was accepted";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("every point has passed"), std::string::npos) << e.what();
  }
}

TEST(JointTrajectory, TheInterpolatedAccelerationStartsFromTheJunctionsVelocity) {
  JointLimits limits = twoJoints();
  limits.max_acceleration = {2.0, 2.0};
  limits.check_interpolated_acceleration = true;
  // a moving at 0.5 rad/s at the junction, keeping that speed for 0.1 s: no acceleration.
  JointTrajectory t;
  t.joint_names = {"a", "b"};
  t.points.push_back({{0.05, 0.0}, {0.5, 0.0}, 0.1, {}});
  EXPECT_NO_THROW(normalizeTrajectory(t, limits, TrajectoryJunction{{0.0, 0.0}, {0.5, 0.0}, 0.0}));
  // The same point from rest means 0 → 0.5 rad/s in 0.1 s: the segment starts at 10 rad/s².
  EXPECT_THROW(normalizeTrajectory(t, limits, TrajectoryJunction{{0.0, 0.0}, {0.0, 0.0}, 0.0}),
               SimError);
}

// Two joints limited to 1 rad/s and 2 rad/s².
JointLimits withAcceleration() {
  JointLimits limits = twoJoints();
  limits.max_acceleration = {2.0, 2.0};
  limits.check_interpolated_acceleration = true;
  return limits;
}

std::string rejection(const JointTrajectory& t, const JointLimits& limits) {
  try {
    normalizeTrajectory(t, limits, {0.0, 0.0});
  } catch (const SimError& e) {
    return e.what();
  }
  return "";
}

TEST(JointTrajectory, HermiteEndAccelerationsOfKnownSegments) {
  // From rest to rest over 1 s by 1 rad: a(t) = 6 − 12 t.
  const auto [start, end] = hermiteEndAccelerations(0.0, 0.0, 1.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(start, 6.0);
  EXPECT_DOUBLE_EQ(end, -6.0);
  // Constant velocity 1 rad/s: no acceleration anywhere.
  const auto [s2, e2] = hermiteEndAccelerations(0.0, 1.0, 2.0, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(s2, 0.0);
  EXPECT_DOUBLE_EQ(e2, 0.0);
  // Constant acceleration 2 rad/s² from rest: q = t², v = 2t, over 1 s.
  const auto [s3, e3] = hermiteEndAccelerations(0.0, 0.0, 1.0, 2.0, 1.0);
  EXPECT_DOUBLE_EQ(s3, 2.0);
  EXPECT_DOUBLE_EQ(e3, 2.0);
}

TEST(JointTrajectory, RefusesPointVelocitiesAndAccelerationsAboveTheLimits) {
  const auto limits = withAcceleration();
  // q = 0.25 t² up to 1 s (a = 0.5 rad/s², v = 0.5 t), within every limit.
  JointTrajectory t;
  t.joint_names = {"a", "b"};
  t.points.push_back({{0.0625, 0.0}, {0.25, 0.0}, 0.5, {0.5, 0.0}});
  t.points.push_back({{0.25, 0.0}, {0.5, 0.0}, 1.0, {0.5, 0.0}});
  EXPECT_EQ(rejection(t, limits), "");

  auto fast = t;
  fast.points[1].velocities[1] = 1.2;  // b at 1.2 rad/s, above 1 rad/s (+5 %)
  EXPECT_NE(rejection(fast, limits).find("point 1: b velocity 1.2 rad/s, above its limit 1"),
            std::string::npos)
      << rejection(fast, limits);

  auto hard = t;
  hard.points[0].accelerations[0] = -2.5;  // given acceleration above 2 rad/s²
  EXPECT_NE(rejection(hard, limits).find("point 0: a acceleration -2.5"), std::string::npos)
      << rejection(hard, limits);

  // A velocity jump the follower would have to make within one segment: from rest to 1 rad/s
  // in 0.1 s while moving 0.05 rad — the Hermite segment starts at 10 rad/s².
  JointTrajectory jump;
  jump.joint_names = {"a", "b"};
  jump.points.push_back({{0.05, 0.0}, {1.0, 0.0}, 0.1, {}});
  EXPECT_NE(rejection(jump, limits).find("point 0: a would accelerate at"), std::string::npos)
      << rejection(jump, limits);
  // Without acceleration limits only the velocities are checked; without the interpolation
  // check only the points' own values.
  EXPECT_EQ(rejection(jump, twoJoints()), "");
  JointLimits points_only = limits;
  points_only.check_interpolated_acceleration = false;
  EXPECT_EQ(rejection(jump, points_only), "");
  EXPECT_NE(rejection(hard, points_only).find("acceleration -2.5"), std::string::npos);

  auto wrong = t;
  wrong.points[1].accelerations = {0.1};
  EXPECT_NE(rejection(wrong, limits).find("1 accelerations for 2 joints"), std::string::npos);
  auto nan = t;
  nan.points[1].accelerations[1] = std::numeric_limits<double>::infinity();
  EXPECT_NE(rejection(nan, limits).find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace pats::sim
