#include "pats/executor/trajectory_building.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pats::executor {
namespace {

motion::Trajectory twoJointTrajectory() {
  motion::Trajectory t;
  t.times = {0.0, 0.5, 1.25};
  t.positions = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(0.3, -0.4)};
  t.velocities = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.2, -0.3), Eigen::Vector2d(0.0, 0.0)};
  t.accelerations = {Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-0.1, 0.1)};
  return t;
}

TEST(TrajectoryBuilding, JointTrajectoryLeavesOutTheStartAndKeepsTiming) {
  const auto msg = toJointTrajectory(twoJointTrajectory(), {"j1", "j2"}, comms::Clock::now(), "base");
  ASSERT_EQ(msg->points_._length, 2U);
  EXPECT_EQ(comms::viewStrings(msg->joint_names_), (std::vector<std::string>{"j1", "j2"}));
  const auto& last = msg->points_._buffer[1];
  EXPECT_EQ(last.time_from_start_.sec_, 1);
  EXPECT_EQ(last.time_from_start_.nanosec_, 250000000U);
  const auto positions = comms::viewSequence(last.positions_);
  ASSERT_EQ(positions.size(), 2U);
  EXPECT_DOUBLE_EQ(positions[1], -0.4);
  EXPECT_EQ(comms::viewSequence(msg->points_._buffer[0].velocities_)[1], -0.3);
  EXPECT_EQ(comms::viewSequence(msg->points_._buffer[1].accelerations_).size(), 2U);
}

TEST(TrajectoryBuilding, EmptyIsStopAndWrongSizesThrow) {
  EXPECT_EQ(stopTrajectory(comms::Clock::now(), "base")->points_._length, 0U);
  EXPECT_EQ(toJointTrajectory({}, {"j1"}, comms::Clock::now(), "base")->points_._length, 0U);
  EXPECT_THROW((void)toJointTrajectory(twoJointTrajectory(), {"j1", "j2", "j3"}, comms::Clock::now(), "base"),
               std::invalid_argument);
}

TEST(TrajectoryBuilding, ArmStateByNameInModelOrder) {
  comms::Message<comms::msg::JointState> js;
  const std::vector<std::string> names = {"finger", "j2", "j1"};
  comms::assignStrings(js->name_, names);
  const std::vector<double> pos = {0.04, 2.0, 1.0};
  const std::vector<double> vel = {0.0, 0.2, 0.1};
  comms::assignSequence(js->position_, std::span<const double>(pos));
  comms::assignSequence(js->velocity_, std::span<const double>(vel));
  const auto state = armStateFromJointState(*js, {"j1", "j2"});
  ASSERT_TRUE(state.has_value());
  EXPECT_DOUBLE_EQ(state->positions[0], 1.0);
  EXPECT_DOUBLE_EQ(state->positions[1], 2.0);
  EXPECT_DOUBLE_EQ(state->velocities[0], 0.1);
  EXPECT_FALSE(armStateFromJointState(*js, {"j1", "j9"}).has_value());
  const std::vector<double> nan = {0.0, std::nan(""), 1.0};
  comms::assignSequence(js->position_, std::span<const double>(nan));
  EXPECT_FALSE(armStateFromJointState(*js, {"j1", "j2"}).has_value());
  const std::vector<double> short_positions = {0.0};
  comms::assignSequence(js->position_, std::span<const double>(short_positions));
  EXPECT_FALSE(armStateFromJointState(*js, {"j1"}).has_value());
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
