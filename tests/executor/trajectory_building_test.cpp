#include "pats/executor/trajectory_building.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace pats::executor {
namespace {

TEST(TrajectoryBuilding, ArmStateByNameInModelOrder) {
  JointStateReading js;
  js.names = {"finger", "j2", "j1"};
  js.positions = {0.04, 2.0, 1.0};
  js.velocities = {0.0, 0.2, 0.1};
  const auto state = armStateFromJointState(js, {"j1", "j2"});
  ASSERT_TRUE(state.has_value());
  EXPECT_DOUBLE_EQ(state->positions[0], 1.0);
  EXPECT_DOUBLE_EQ(state->positions[1], 2.0);
  EXPECT_DOUBLE_EQ(state->velocities[0], 0.1);
  EXPECT_FALSE(armStateFromJointState(js, {"j1", "j9"}).has_value());
  js.positions = {0.0, std::nan(""), 1.0};
  EXPECT_FALSE(armStateFromJointState(js, {"j1", "j2"}).has_value());
  js.positions = {0.0};
  EXPECT_FALSE(armStateFromJointState(js, {"j1"}).has_value());
}

TEST(TrajectoryBuilding, ArrivalNeedsPositionAndRest) {
  ArmState s;
  s.positions = Eigen::Vector2d(1.0, 2.0);
  s.velocities = Eigen::Vector2d(0.0, 0.0);
  const ArrivalTolerance tol;
  EXPECT_TRUE(hasArrived(s, Eigen::Vector2d(1.01, 2.0), tol));
  EXPECT_FALSE(hasArrived(s, Eigen::Vector2d(1.1, 2.0), tol));
  s.velocities[1] = 0.5;
  EXPECT_FALSE(hasArrived(s, Eigen::Vector2d(1.0, 2.0), tol));
  EXPECT_FALSE(hasArrived(s, Eigen::Vector3d(1.0, 2.0, 0.0), tol));
  EXPECT_TRUE(std::isinf(maxJointDistance(Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero())));
}

}  // namespace
}  // namespace pats::executor
