#include "pats/sim/joint_trajectory.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

JointLimits twoJoints() { return {{"a", "b"}, {-1.0, -2.0}, {1.0, 2.0}, {1.0, 1.0}}; }

JointTrajectory simple() {
  JointTrajectory t;
  t.joint_names = {"b", "a"};
  t.points.push_back({{0.5, 0.2}, {}, 1.0});
  t.points.push_back({{1.0, 0.4}, {}, 2.0});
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
  expectBad(t);  // first point at t = 0 away from the current position
}

}  // namespace
}  // namespace pats::sim
