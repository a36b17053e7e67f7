#include "sim_driver.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/message.hpp"
#include "pats/comms/messages.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/pose_conversion.hpp"
#include "pats/comms/qos.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/time_conversion.hpp"
#include "pats/comms/writer.hpp"

namespace pats::sim {
namespace {

using namespace std::chrono_literals;
using comms::msg::GripperCommand;
using comms::msg::GripperState;
constexpr dds_domainid_t kTestDomain = 90;   // private to this suite (one id per test case:
constexpr dds_domainid_t kTfTestDomain = 91;   // CTest runs the cases in parallel)
constexpr auto kMatchTimeout = 10s;
constexpr auto kSampleTimeout = 5s;

template <class T>
std::optional<comms::Message<T>> latest(comms::Reader<T>& reader, std::chrono::nanoseconds wait) {
  auto first = reader.take(wait);
  if (!first) return first;
  auto rest = reader.takeAll();
  if (rest.empty()) return first;
  return std::move(rest.back());
}

// Waits for a gripper state reporting `request_id` with a final result.
std::optional<std::uint8_t> resultOf(comms::Reader<GripperState>& reader, const std::string& request_id) {
  const auto deadline = std::chrono::steady_clock::now() + kSampleTimeout;
  while (std::chrono::steady_clock::now() < deadline) {
    auto state = reader.take(1s);
    if (!state) continue;
    if (comms::viewString((*state)->last_request_id_) == request_id &&
        (*state)->last_result_ != pats_msgs_msg_dds__GripperState_Constants_RESULT_NONE_) {
      return (*state)->last_result_;
    }
  }
  return std::nullopt;
}

comms::Message<GripperCommand> gripperCommand(const std::string& id, std::uint8_t mode, comms::Clock::time_point expiry) {
  comms::Message<GripperCommand> command;
  comms::assignString(command->request_id_, id);
  command->mode_ = mode;
  command->width_ = 0.08;
  command->speed_ = 0.1;
  command->force_ = 30.0;
  command->expiry_ = comms::toTimeMsg(expiry);
  comms::setHeader(command->header_, comms::Clock::now(), "");
  return command;
}

TEST(SimDriver, BehavesLikeARobotOnTheDriverTopics) {
  comms::useLoopbackConfigUnlessUserSet();
  auto sim = Simulator::loadScene("cabinet1");
  const comms::Participant robot(kTestDomain);
  const comms::Participant client(kTestDomain);
  const comms::TopicCatalog topics;
  SimDriverOptions options;
  options.camera_rate_hz = 2.0;
  SimDriver driver(*sim, robot, topics, options);

  comms::Reader<comms::msg::JointState> joints(client, topics.jointStates(), comms::sensorQos());
  comms::Reader<comms::msg::Image> images(client, topics.colorImage(), comms::sensorQos());
  comms::Reader<comms::msg::CameraInfo> infos(client, topics.colorCameraInfo(), comms::latchedQos());
  comms::Reader<comms::msg::PointCloud2> clouds(client, topics.depthPoints(), comms::sensorQos());
  comms::Reader<GripperState> gripper(client, topics.gripperState(), comms::reliableQos());
  comms::Writer<comms::msg::JointTrajectory> arm(client, topics.armTrajectory(), comms::reliableQos());
  comms::Writer<GripperCommand> gripper_commands(client, topics.gripperCommand(), comms::commandQos());

  std::thread physics([&] { driver.run(); });
  ASSERT_TRUE(joints.waitForWriters(1, kMatchTimeout));
  ASSERT_TRUE(arm.waitForReaders(1, kMatchTimeout));
  ASSERT_TRUE(gripper_commands.waitForReaders(1, kMatchTimeout));

  auto state = latest(joints, kSampleTimeout);
  ASSERT_TRUE(state.has_value());
  const auto names = comms::viewStrings((*state)->name_);
  ASSERT_EQ(names.size(), 9U);
  EXPECT_EQ(names[0], "panda_joint1");
  const double q1 = comms::viewSequence((*state)->position_)[0];

  auto image = images.take(kSampleTimeout);
  ASSERT_TRUE(image.has_value());
  EXPECT_EQ((*image)->width_, 640U);
  EXPECT_EQ((*image)->height_, 480U);
  EXPECT_EQ(comms::viewString((*image)->encoding_), "rgb8");
  auto info = infos.take(kSampleTimeout);
  ASSERT_TRUE(info.has_value());
  EXPECT_NEAR((*info)->k_[0], 525.0, 0.5);
  EXPECT_EQ(comms::viewString((*info)->header_.frame_id_), "camera_color_optical_frame");
  auto cloud = clouds.take(kSampleTimeout);
  ASSERT_TRUE(cloud.has_value());
  const auto points = comms::fromPointCloud2(**cloud);
  EXPECT_EQ(points.width * points.height, 640U * 480U);

  // A one-second move of joint 1, then the same joints hold.
  comms::Message<comms::msg::JointTrajectory> trajectory;
  const auto arm_names = sim->armJointNames();
  comms::assignStrings(trajectory->joint_names_, arm_names);
  comms::allocateStructSequence(trajectory->points_, 1);
  auto positions = comms::viewSequence((*state)->position_);
  std::vector<double> goal(positions.begin(), positions.begin() + 7);
  goal[0] = q1 - 0.3;
  comms::assignSequence(trajectory->points_._buffer[0].positions_, std::span<const double>(goal));
  trajectory->points_._buffer[0].time_from_start_ = comms::toDurationMsg(1s);
  arm.write(*trajectory);
  // Wait for the joint state at the goal (the move takes 1 s of simulated time), not a fixed time.
  constexpr double kGoalTolerance = 0.02;  // rad
  constexpr auto kMoveDeadline = 30s;
  const auto moveDeadline = std::chrono::steady_clock::now() + kMoveDeadline;
  double reached = q1;
  while (std::chrono::steady_clock::now() < moveDeadline &&
         std::abs(reached - goal[0]) >= kGoalTolerance) {
    state = latest(joints, kSampleTimeout);
    ASSERT_TRUE(state.has_value());
    reached = comms::viewSequence((*state)->position_)[0];
  }
  EXPECT_NEAR(reached, goal[0], kGoalTolerance);

  // A grasp on nothing fails, an expired command is rejected, a move succeeds.
  gripper_commands.write(*gripperCommand("grasp-1", pats_msgs_msg_dds__GripperCommand_Constants_MODE_GRASP_,
                                         comms::Clock::now() + 10s));
  EXPECT_EQ(resultOf(gripper, "grasp-1"), pats_msgs_msg_dds__GripperState_Constants_RESULT_FAILED_);
  gripper_commands.write(*gripperCommand("late-1", pats_msgs_msg_dds__GripperCommand_Constants_MODE_MOVE_,
                                         comms::Clock::now() - 1s));
  EXPECT_EQ(resultOf(gripper, "late-1"), pats_msgs_msg_dds__GripperState_Constants_RESULT_REJECTED_);
  gripper_commands.write(*gripperCommand("open-1", pats_msgs_msg_dds__GripperCommand_Constants_MODE_MOVE_,
                                         comms::Clock::now() + 10s));
  EXPECT_EQ(resultOf(gripper, "open-1"), pats_msgs_msg_dds__GripperState_Constants_RESULT_SUCCEEDED_);
  // Open and holding nothing: no grip force (the grasped case: Grasp.AClosedHandOnAnObjectLiftsIt).
  auto open = latest(gripper, kSampleTimeout);
  ASSERT_TRUE(open.has_value());
  EXPECT_LT((*open)->force_, 0.5);
  EXPECT_GT((*open)->width_, 0.07);

  driver.requestStop();
  physics.join();
}

TEST(SimDriver, PublishesTheCameraPoseOnTfStaticToALateJoiner) {
  comms::useLoopbackConfigUnlessUserSet();
  auto sim = Simulator::loadScene("tabletop");
  const comms::Participant robot(kTfTestDomain);
  const comms::TopicCatalog topics;
  SimDriver driver(*sim, robot, topics, SimDriverOptions{});
  // The driver has published already; this participant and reader join afterwards.
  const comms::Participant client(kTfTestDomain);
  comms::Reader<comms::msg::TFMessage> tf(client, topics.tfStatic(), comms::latchedQos());
  auto message = tf.take(kMatchTimeout);
  ASSERT_TRUE(message.has_value());
  const auto transforms = comms::viewSequence((*message)->transforms_);
  ASSERT_EQ(transforms.size(), 1U);
  EXPECT_EQ(comms::viewString(transforms[0].header_.frame_id_), "base");
  EXPECT_EQ(comms::viewString(transforms[0].child_frame_id_), "camera_color_optical_frame");
  const Eigen::Isometry3d received = comms::toIsometry(transforms[0].transform_);
  const Eigen::Isometry3d truth = sim->cameraInfo().base_from_camera;
  EXPECT_LT((received.translation() - truth.translation()).norm(), 1e-6);
  EXPECT_TRUE(received.linear().isApprox(truth.linear(), 1e-6));
  // A camera point maps to the same base point through either transform.
  const Eigen::Vector3d point(0.1, -0.05, 1.2);
  EXPECT_LT((received * point - truth * point).norm(), 1e-6);
}

}  // namespace
}  // namespace pats::sim
