// DriverLink's one-driver binding and its gripper command ids. A second robot or simulator on
// the executor's DDS domain (two test runs with one domain id on a host) used to interleave its
// states with ours: one open-hand sample of a fresh simulator during a lift read as "the object
// slipped out of the hand". The states here are fed directly, as the port would with the
// writer's publication handle; the link's commands go to an in-memory port.
#include "pats/executor/driver_link.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "fake_executor_port.hpp"

namespace pats::executor {
namespace {

GripperReading gripperState(double width, bool grasped, const std::string& id) {
  GripperReading m;
  m.width = width;
  m.grasped = grasped;
  m.moving = false;
  m.lastRequestId = id;
  m.lastResult = GripperResult::kSucceeded;
  return m;
}

JointStateReading jointState(double j1, double j2) {
  JointStateReading m;
  m.names = {"j1", "j2"};
  m.positions = {j1, j2};
  return m;
}

class DriverLinkTest : public ::testing::Test {
 protected:
  testing::FakeExecutorPort port_;
  DriverLink link_{port_, {"j1", "j2"}};
};

TEST_F(DriverLinkTest, AStateOfASecondGripperWriterIsIgnoredAndReported) {
  const std::string grasp = link_.sendGripper(GripperMode::kStop, 0.0, 0.0, 0.0);
  link_.onGripperState(gripperState(0.06, true, grasp), 11);
  EXPECT_FALSE(link_.driverConflict().has_value());
  // A fresh simulator elsewhere on the domain: hand open, nothing held.
  link_.onGripperState(gripperState(0.08, false, ""), 22);
  ASSERT_TRUE(link_.gripper().has_value());
  EXPECT_TRUE(link_.gripper()->grasped);
  EXPECT_DOUBLE_EQ(link_.gripper()->width, 0.06);
  const auto conflict = link_.driverConflict();
  ASSERT_TRUE(conflict.has_value());
  EXPECT_NE(conflict->find("/gripper/state"), std::string::npos) << *conflict;
  // Our own driver keeps being heard.
  link_.onGripperState(gripperState(0.059, true, grasp), 11);
  EXPECT_DOUBLE_EQ(link_.gripper()->width, 0.059);
}

TEST_F(DriverLinkTest, AJointStateOfASecondWriterIsIgnored) {
  link_.onJointState(jointState(0.1, 0.2), 5);
  link_.onJointState(jointState(1.0, 2.0), 6);
  ASSERT_TRUE(link_.arm().has_value());
  EXPECT_DOUBLE_EQ(link_.arm()->positions[0], 0.1);
  ASSERT_TRUE(link_.driverConflict().has_value());
  EXPECT_NE(link_.driverConflict()->find("/joint_states"), std::string::npos);
}

TEST_F(DriverLinkTest, ARestartedDriverIsFollowedOnceTheOldOneFellSilent) {
  link_.onGripperState(gripperState(0.06, true, ""), 1);
  std::this_thread::sleep_for(kDriverSilence + std::chrono::milliseconds(100));
  link_.onGripperState(gripperState(0.08, false, ""), 2);
  EXPECT_DOUBLE_EQ(link_.gripper()->width, 0.08);
  EXPECT_FALSE(link_.driverConflict().has_value());
}

TEST_F(DriverLinkTest, AGripperStopIsSentEvenWhenTheArmStopFails) {
  port_.failTrajectorySends(true);
  try {
    link_.stopAll();
    ADD_FAILURE() << "the failed arm stop was not reported";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "arm stop not sent: trajectory writer failed");
  }
  const auto sent = port_.sent();
  EXPECT_TRUE(sent.trajectories.empty());
  ASSERT_EQ(sent.gripperCommands.size(), 1U);
  EXPECT_EQ(sent.gripperCommands[0].mode, GripperMode::kStop);
}

TEST_F(DriverLinkTest, StopAllSendsTheEmptyTrajectoryAndAGripperStop) {
  link_.stopAll();
  const auto sent = port_.sent();
  ASSERT_EQ(sent.trajectories.size(), 1U);
  EXPECT_TRUE(sent.trajectories[0].trajectory.positions.empty());
  EXPECT_EQ(sent.trajectories[0].jointNames, (std::vector<std::string>{"j1", "j2"}));
  ASSERT_EQ(sent.gripperCommands.size(), 1U);
  EXPECT_EQ(sent.gripperCommands[0].mode, GripperMode::kStop);
  EXPECT_TRUE(link_.sentGripperCommand(sent.gripperCommands[0].requestId));
}

TEST_F(DriverLinkTest, KnowsWhichGripperCommandsItSent) {
  const std::string id = link_.sendGripper(GripperMode::kStop, 0.0, 0.0, 0.0);
  EXPECT_TRUE(link_.sentGripperCommand(id));
  EXPECT_FALSE(link_.sentGripperCommand(""));
  EXPECT_FALSE(link_.sentGripperCommand("executor-1-1"));  // another executor's
  EXPECT_FALSE(link_.sentGripperCommand(id + "0"));        // not sent yet
  EXPECT_FALSE(link_.sentGripperCommand(id + "x"));
  EXPECT_FALSE(link_.sentGripperCommand(id.substr(0, id.rfind('-') + 1) + "99999999999999999999999"));
}

}  // namespace
}  // namespace pats::executor
