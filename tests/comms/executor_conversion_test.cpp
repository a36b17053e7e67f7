// The executor ↔ wire conversions of pats::comms_executor: requests and commands taken off
// the wire with their reject codes, camera clouds and the camera pose, trajectories, plans and
// status put on it, and the vocabulary mapping.
#include "pats/comms/executor_conversion.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/image_conversion.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/pose_conversion.hpp"

namespace pats::comms {
namespace {

using namespace std::chrono_literals;
namespace ex = executor;

constexpr int kW = 16;
constexpr int kH = 12;

Message<msg::GraspRequest> graspRequest(Clock::time_point now) {
  Message<msg::GraspRequest> r;
  assignString(r->request_id_, "42");
  r->expiry_ = toTimeMsg(now + 10s);
  r->snapshot_stamp_.sec_ = 1000;
  r->snapshot_stamp_.nanosec_ = 5;
  r->pixel_u_ = 5;
  r->pixel_v_ = 6;
  cv::Mat mask(kH, kW, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(4, 4, 4, 4)).setTo(255);
  auto image = toImageMsg(mask, encoding::kMono8, now, "camera_optical");
  r->mask_ = *image;
  *image = msg::Image{};  // ownership moved into the request
  return r;
}

motion::Trajectory twoJointTrajectory() {
  motion::Trajectory t;
  t.times = {0.0, 0.5, 1.25};
  t.positions = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(0.3, -0.4)};
  t.velocities = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.2, -0.3), Eigen::Vector2d(0.0, 0.0)};
  t.accelerations = {Eigen::Vector2d(0.1, 0.1), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-0.1, 0.1)};
  return t;
}

TEST(TrajectoryBuilding, JointTrajectoryLeavesOutTheStartAndKeepsTiming) {
  const auto msg = toJointTrajectory(twoJointTrajectory(), {"j1", "j2"}, Clock::now(), "base");
  ASSERT_EQ(msg->points_._length, 2U);
  EXPECT_EQ(viewStrings(msg->joint_names_), (std::vector<std::string>{"j1", "j2"}));
  const auto& last = msg->points_._buffer[1];
  EXPECT_EQ(last.time_from_start_.sec_, 1);
  EXPECT_EQ(last.time_from_start_.nanosec_, 250000000U);
  const auto positions = viewSequence(last.positions_);
  ASSERT_EQ(positions.size(), 2U);
  EXPECT_DOUBLE_EQ(positions[1], -0.4);
  EXPECT_EQ(viewSequence(msg->points_._buffer[0].velocities_)[1], -0.3);
  EXPECT_EQ(viewSequence(msg->points_._buffer[1].accelerations_).size(), 2U);
}

TEST(TrajectoryBuilding, EmptyIsStopAndWrongSizesThrow) {
  EXPECT_EQ(stopTrajectory(Clock::now(), "base")->points_._length, 0U);
  EXPECT_EQ(toJointTrajectory({}, {"j1"}, Clock::now(), "base")->points_._length, 0U);
  EXPECT_THROW((void)toJointTrajectory(twoJointTrajectory(), {"j1", "j2", "j3"}, Clock::now(), "base"),
               std::invalid_argument);
}

TEST(RequestIntake, CopiesAValidGraspRequest) {
  const auto now = Clock::now();
  auto r = graspRequest(now);
  const ex::GraspRequest job = takeGraspRequest(*r, now);
  ASSERT_FALSE(job.invalid.has_value()) << job.invalid->reason;
  EXPECT_EQ(job.id, "42");
  EXPECT_EQ(job.snapshotNs, 1000LL * 1000000000LL + 5);
  EXPECT_EQ(job.pixel.u, 5);
  EXPECT_EQ(job.mask.width, kW);
  EXPECT_EQ(job.mask.count(), 16U);
}

TEST(RequestIntake, RejectCodesOfMalformedAndExpiredRequests) {
  const auto now = Clock::now();
  {
    auto r = graspRequest(now);
    r->expiry_ = toTimeMsg(now - 1s);
    const auto job = takeGraspRequest(*r, now);
    ASSERT_TRUE(job.invalid.has_value());
    EXPECT_EQ(job.invalid->code, ex::RejectCode::kExpired);
  }
  {
    auto r = graspRequest(now);
    std::fill(r->mask_.data_._buffer, r->mask_.data_._buffer + r->mask_.data_._length, 0);
    const auto job = takeGraspRequest(*r, now);
    ASSERT_TRUE(job.invalid.has_value());
    EXPECT_EQ(job.invalid->code, ex::RejectCode::kInvalid);
    EXPECT_FALSE(job.invalid->reason.empty());
  }
  {
    auto r = graspRequest(now);
    r->pixel_u_ = kW;  // outside
    EXPECT_EQ(takeGraspRequest(*r, now).invalid->code, ex::RejectCode::kInvalid);
  }
  {
    auto r = graspRequest(now);
    assignString(r->mask_.encoding_, "rgb8");
    EXPECT_EQ(takeGraspRequest(*r, now).invalid->code, ex::RejectCode::kInvalid);
  }
  {
    auto r = graspRequest(now);
    r->mask_.data_._length = 7;  // shorter than step × height
    EXPECT_EQ(takeGraspRequest(*r, now).invalid->code, ex::RejectCode::kInvalid);
  }
  {
    Message<msg::PlaceRequest> p;
    p->expiry_ = toTimeMsg(now + 1s);  // but no id
    EXPECT_EQ(takePlaceRequest(*p, now).invalid->code, ex::RejectCode::kInvalid);
    assignString(p->request_id_, "7");
    EXPECT_FALSE(takePlaceRequest(*p, now).invalid.has_value());
    EXPECT_EQ(takePlaceRequest(*p, now + 2s).invalid->code, ex::RejectCode::kExpired);
  }
}

TEST(RequestIntake, ProposalCarriesPoseApproachAndTrajectory) {
  ex::Proposal content;
  content.requestId = "9";
  content.kind = ex::PlanKind::kGrasp;
  content.pose.translation() = Eigen::Vector3d(0.5, 0.1, 0.2);
  content.approachType = ex::ApproachType::kSide;
  content.width = 0.05;
  content.approach = Eigen::Vector3d(2.0, 0.0, 0.0);
  content.approachDistance = 0.12;
  content.transit.times = {0.0, 1.0};
  content.transit.positions = {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)};
  content.jointNames = {"a", "b"};
  const auto now = Clock::now();
  content.expiry = now + 5s;
  const auto plan = toPlanMsg(content, now);
  EXPECT_TRUE(plan->accepted_);
  EXPECT_EQ(plan->reject_code_, pats_msgs_msg_dds__Plan_Constants_REJECT_NONE_);
  EXPECT_EQ(viewString(plan->request_id_), "9");
  EXPECT_EQ(viewString(plan->header_.frame_id_), "base");
  EXPECT_DOUBLE_EQ(plan->approach_.x_, 1.0);
  EXPECT_TRUE(toIsometry(plan->pose_).isApprox(content.pose));
  EXPECT_EQ(plan->trajectory_.points_._length, 1U);  // the t = 0 start is left out
  EXPECT_EQ(plan->trajectory_.joint_names_._length, 2U);
}

TEST(CameraCloud, StampsAreExactNanoseconds) {
  msg::Time t{};
  t.sec_ = 1765000000;
  t.nanosec_ = 123456789;
  EXPECT_EQ(stampNanoseconds(t), 1765000000123456789LL);
}

TEST(CameraCloud, ConvertsAPointCloud2AndRejectsAMalformedOne) {
  std::vector<float> xyz;  // point (u, v) at (u, v, 1), rgb v · 1000 + u
  std::vector<std::uint32_t> rgb;
  for (int i = 0; i < 12; ++i) {
    xyz.insert(xyz.end(), {static_cast<float>(i % 4), static_cast<float>(i / 4), 1.0F});
    rgb.push_back(static_cast<std::uint32_t>(i / 4 * 1000 + i % 4));
  }
  xyz[3] = std::nanf("");
  const CloudView view{4, 3, xyz, rgb};
  const auto stamp = Clock::now();
  auto message = toPointCloud2(view, stamp, "camera_optical");
  const auto cloud = toCameraCloud(*message);
  EXPECT_EQ(cloud->frameId, "camera_optical");
  EXPECT_EQ(cloud->stampNs, stampNanoseconds(message->header_.stamp_));
  EXPECT_EQ(cloud->cloud.width, 4);
  EXPECT_EQ(cloud->cloud.height, 3);
  EXPECT_FALSE(cloud->cloud.points[1].allFinite());
  EXPECT_FLOAT_EQ(cloud->cloud.points[6].x(), 2.0F);
  EXPECT_EQ(cloud->cloud.rgb[6], 1002U);
  message->data_._length = 10;  // truncated
  EXPECT_THROW((void)toCameraCloud(*message), MessageError);
}

TEST(CameraCloud, CameraPoseFromTfStatic) {
  Message<msg::TFMessage> tf;
  allocateStructSequence(tf->transforms_, 2);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-0.7, 0.0, 1.2);
  auto& other = tf->transforms_._buffer[0];
  assignString(other.header_.frame_id_, "base");
  assignString(other.child_frame_id_, "table");
  other.transform_ = toTransformMsg(Eigen::Isometry3d::Identity());
  auto& camera = tf->transforms_._buffer[1];
  assignString(camera.header_.frame_id_, "base");
  assignString(camera.child_frame_id_, "camera_optical");
  camera.transform_ = toTransformMsg(pose);
  const auto found = cameraPoseFromTf(*tf, "camera_optical");
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(found->isApprox(pose));
  EXPECT_FALSE(cameraPoseFromTf(*tf, "somewhere_else").has_value());
  camera.transform_.rotation_.w_ = std::nan("");
  EXPECT_THROW((void)cameraPoseFromTf(*tf, "camera_optical"), MessageError);
}

TEST(ExecutorConversion, VocabularyMapsToThePatsMsgsConstants) {
  EXPECT_EQ(toWire(ex::PlanKind::kPlace), pats_msgs_msg_dds__Plan_Constants_KIND_PLACE_);
  EXPECT_EQ(toWire(ex::ApproachType::kSide), pats_msgs_msg_dds__Plan_Constants_APPROACH_SIDE_);
  for (const ex::RejectCode code : {ex::RejectCode::kNone, ex::RejectCode::kExpired, ex::RejectCode::kUnknownRequest,
                                    ex::RejectCode::kNoSnapshot, ex::RejectCode::kInvalid, ex::RejectCode::kNoGrasp,
                                    ex::RejectCode::kNoPath, ex::RejectCode::kBusy, ex::RejectCode::kQueueFull}) {
    EXPECT_EQ(rejectCodeFromWire(toWire(code)), code) << ex::toString(code);
  }
  EXPECT_EQ(toWire(ex::RejectCode::kBusy), pats_msgs_msg_dds__Plan_Constants_REJECT_BUSY_);
  EXPECT_EQ(toWire(ex::RejectCode::kQueueFull), 8);
  EXPECT_EQ(rejectCodeFromWire(200), ex::RejectCode::kInvalid);
  EXPECT_EQ(toWire(ex::ExecutorState::kAwaitingConfirmation),
            pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_AWAITING_CONFIRMATION_);
  EXPECT_EQ(toWire(ex::Result::kCancelled), pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_CANCELLED_);
  EXPECT_EQ(toWire(ex::GripperMode::kGrasp), pats_msgs_msg_dds__GripperCommand_Constants_MODE_GRASP_);
  EXPECT_EQ(gripperResultFromWire(pats_msgs_msg_dds__GripperState_Constants_RESULT_REJECTED_),
            ex::GripperResult::kRejected);
  EXPECT_EQ(toWire(ex::Phase::kRetreating), protocol::kRetreatingPhase);
  EXPECT_TRUE(toWire(ex::Phase::kNone).empty());
}

TEST(ExecutorConversion, CommandsTakeTheirActionAndRefusal) {
  const auto now = Clock::now();
  Message<msg::Command> c;
  assignString(c->request_id_, "5");
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
  c->expiry_ = toTimeMsg(now + 1s);
  ex::Command taken = takeCommand(*c, now);
  EXPECT_EQ(taken.requestId, "5");
  EXPECT_EQ(taken.action, ex::CommandAction::kConfirm);
  EXPECT_FALSE(taken.invalid.has_value());
  taken = takeCommand(*c, now + 2s);
  ASSERT_TRUE(taken.invalid.has_value());
  EXPECT_EQ(taken.invalid->code, ex::RejectCode::kExpired);
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;  // a STOP never expires
  taken = takeCommand(*c, now + 2s);
  EXPECT_EQ(taken.action, ex::CommandAction::kStop);
  EXPECT_FALSE(taken.invalid.has_value());
  c->action_ = 9;
  taken = takeCommand(*c, now);
  EXPECT_EQ(taken.action, ex::CommandAction::kCancel);
  ASSERT_TRUE(taken.invalid.has_value());
  EXPECT_NE(taken.invalid->reason.find("unknown command action 9"), std::string::npos);
}

TEST(ExecutorConversion, StatusRejectionAndGripperCommandOnTheWire) {
  const auto now = Clock::now();
  ex::StatusValue v;
  v.state = ex::ExecutorState::kExecuting;
  v.phase = ex::Phase::kLifting;
  v.progress = 0.5F;
  v.currentRequestId = "3";
  v.holding = true;
  v.lastResult = ex::Result::kSucceeded;
  v.lastRequestId = "2";
  v.message = "lifting";
  const auto status = toStatusMsg(v, now);
  EXPECT_EQ(status->state_, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_EXECUTING_);
  EXPECT_EQ(viewString(status->phase_), "lifting");
  EXPECT_FLOAT_EQ(status->progress_, 0.5F);
  EXPECT_EQ(viewString(status->current_request_id_), "3");
  EXPECT_TRUE(status->holding_);
  EXPECT_EQ(status->last_result_, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_);
  EXPECT_EQ(viewString(status->last_request_id_), "2");
  EXPECT_EQ(viewString(status->header_.frame_id_), "base");

  const auto plan = toRejectionMsg("8", ex::PlanKind::kPlace, {ex::RejectCode::kNoSnapshot, "no cloud"}, now);
  EXPECT_FALSE(plan->accepted_);
  EXPECT_EQ(plan->kind_, pats_msgs_msg_dds__Plan_Constants_KIND_PLACE_);
  EXPECT_EQ(plan->reject_code_, pats_msgs_msg_dds__Plan_Constants_REJECT_NO_SNAPSHOT_);
  EXPECT_EQ(viewString(plan->reason_), "no cloud");

  ex::GripperCommand g;
  g.requestId = "executor-1-4";
  g.expiry = now + 5s;
  g.mode = ex::GripperMode::kMove;
  g.width = 0.07;
  g.speed = 0.1;
  const auto command = toGripperCommandMsg(g, now);
  EXPECT_EQ(viewString(command->request_id_), "executor-1-4");
  EXPECT_EQ(command->mode_, pats_msgs_msg_dds__GripperCommand_Constants_MODE_MOVE_);
  EXPECT_DOUBLE_EQ(command->width_, 0.07);
  EXPECT_EQ(toTimePoint(command->expiry_), std::chrono::time_point_cast<std::chrono::nanoseconds>(g.expiry));
}

TEST(ExecutorConversion, DriverStatesByNameAndGripperResult) {
  Message<msg::JointState> js;
  assignStrings(js->name_, std::vector<std::string>{"j2", "j1"});
  const std::vector<double> positions{2.0, 1.0};
  assignSequence(js->position_, std::span<const double>(positions));
  const ex::JointStateReading reading = toJointStateReading(*js);
  EXPECT_EQ(reading.names, (std::vector<std::string>{"j2", "j1"}));
  EXPECT_EQ(reading.positions, positions);
  EXPECT_TRUE(reading.velocities.empty());
  const auto arm = ex::armStateFromJointState(reading, {"j1", "j2"});
  ASSERT_TRUE(arm.has_value());
  EXPECT_DOUBLE_EQ(arm->positions[0], 1.0);

  Message<msg::GripperState> g;
  g->width_ = 0.03;
  g->grasped_ = true;
  assignString(g->last_request_id_, "executor-1-2");
  g->last_result_ = pats_msgs_msg_dds__GripperState_Constants_RESULT_SUCCEEDED_;
  const ex::GripperReading hand = toGripperReading(*g);
  EXPECT_DOUBLE_EQ(hand.width, 0.03);
  EXPECT_TRUE(hand.grasped);
  EXPECT_EQ(hand.lastRequestId, "executor-1-2");
  EXPECT_EQ(hand.lastResult, ex::GripperResult::kSucceeded);
}

}  // namespace
}  // namespace pats::comms
