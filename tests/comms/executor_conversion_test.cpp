// The executor ↔ wire conversions of pats::comms_executor: requests, commands and heartbeats
// taken off the wire (station and command ids kept, the time-to-live turned into a deadline on
// the receiver's clock, reject codes), camera clouds and the camera pose, trajectories, plans
// and status put on it, and the vocabulary mapping.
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
constexpr ex::StationId kStation = 0xc0ffee0123456789ULL;

Message<msg::GraspRequest> graspRequest(Clock::time_point now) {
  Message<msg::GraspRequest> r;
  // Stamped by a station whose clock is an hour off: only the time-to-live counts.
  setHeader(r->header_, now - 1h, "camera_optical");
  r->station_id_ = kStation;
  assignString(r->request_id_, "42");
  r->time_to_live_ = toDurationMsg(10s);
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
  EXPECT_EQ(job.station, kStation);
  EXPECT_EQ(job.id, "42");
  EXPECT_EQ(job.expiry, now + 10s);
  EXPECT_EQ(job.snapshotNs, 1000LL * 1000000000LL + 5);
  EXPECT_EQ(job.pixel.u, 5);
  EXPECT_EQ(job.mask.width, kW);
  EXPECT_EQ(job.mask.count(), 16U);
}

TEST(RequestIntake, TimeToLiveBecomesADeadlineOnTheReceiversClock) {
  // The same sample taken at two receipt times: each deadline is its receipt + TTL, whatever
  // the header says.
  const auto now = Clock::now();
  auto r = graspRequest(now);
  r->time_to_live_ = toDurationMsg(2500ms);
  EXPECT_EQ(takeGraspRequest(*r, now).expiry, now + 2500ms);
  EXPECT_EQ(takeGraspRequest(*r, now + 1h).expiry, now + 1h + 2500ms);
  r->time_to_live_ = msg::Duration{0, 1};  // the smallest valid one
  const auto tiny = takeGraspRequest(*r, now);
  EXPECT_FALSE(tiny.invalid.has_value());
  EXPECT_EQ(tiny.expiry, now + 1ns);

  Message<msg::PlaceRequest> p;
  p->station_id_ = kStation;
  assignString(p->request_id_, "43");
  assignString(p->grasp_request_id_, "42");
  p->time_to_live_ = toDurationMsg(7s);
  p->snapshot_stamp_ = msg::Time{1000, 7};
  p->pixel_u_ = 3;
  p->pixel_v_ = 4;
  const ex::PlaceRequest place = takePlaceRequest(*p, now + 5min);
  ASSERT_FALSE(place.invalid.has_value()) << place.invalid->reason;
  EXPECT_EQ(place.station, kStation);
  EXPECT_EQ(place.id, "43");
  EXPECT_EQ(place.graspRequestId, "42");
  EXPECT_EQ(place.expiry, now + 5min + 7s);
  EXPECT_EQ(place.snapshotNs, 1000LL * 1000000000LL + 7);
  EXPECT_EQ(place.pixel.u, 3);
  EXPECT_EQ(place.pixel.v, 4);
}

TEST(RequestIntake, RejectCodesOfMalformedAndExpiredRequests) {
  const auto now = Clock::now();
  {
    auto r = graspRequest(now);
    r->time_to_live_ = toDurationMsg(-1s);
    const auto job = takeGraspRequest(*r, now);
    ASSERT_TRUE(job.invalid.has_value());
    EXPECT_EQ(job.invalid->code, ex::RejectCode::kExpired);
    EXPECT_EQ(job.invalid->reason, "request expired 1000 ms before it was sent");
    EXPECT_EQ(job.station, kStation);  // kept, so the rejection reaches its station
  }
  {
    auto r = graspRequest(now);
    r->time_to_live_ = msg::Duration{0, 0};
    const auto job = takeGraspRequest(*r, now);
    ASSERT_TRUE(job.invalid.has_value());
    EXPECT_EQ(job.invalid->code, ex::RejectCode::kExpired);
    EXPECT_EQ(job.invalid->reason, "request has no time-to-live");
  }
  {
    auto r = graspRequest(now);
    r->station_id_ = common::kNoStation;
    const auto job = takeGraspRequest(*r, now);
    ASSERT_TRUE(job.invalid.has_value());
    EXPECT_EQ(job.invalid->code, ex::RejectCode::kInvalid);
    EXPECT_NE(job.invalid->reason.find("station id is 0"), std::string::npos)
        << job.invalid->reason;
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
    p->station_id_ = kStation;
    p->time_to_live_ = toDurationMsg(1s);  // but no id
    EXPECT_EQ(takePlaceRequest(*p, now).invalid->code, ex::RejectCode::kInvalid);
    assignString(p->request_id_, "7");
    EXPECT_FALSE(takePlaceRequest(*p, now).invalid.has_value());
    p->time_to_live_ = toDurationMsg(-2s);
    EXPECT_EQ(takePlaceRequest(*p, now).invalid->code, ex::RejectCode::kExpired);
    p->time_to_live_ = toDurationMsg(1s);
    p->station_id_ = common::kNoStation;
    EXPECT_EQ(takePlaceRequest(*p, now).invalid->code, ex::RejectCode::kInvalid);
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
  content.station = kStation;
  const auto now = Clock::now();
  content.expiry = now + 5s;
  const auto plan = toPlanMsg(content, now);
  EXPECT_EQ(plan->station_id_, kStation);
  EXPECT_EQ(toDuration(plan->confirm_within_), 5s);
  EXPECT_TRUE(plan->accepted_);
  EXPECT_EQ(plan->reject_code_, pats_msgs_msg_dds__Plan_Constants_REJECT_NONE_);
  EXPECT_EQ(viewString(plan->request_id_), "9");
  EXPECT_EQ(viewString(plan->header_.frame_id_), "base");
  EXPECT_DOUBLE_EQ(plan->approach_.x_, 1.0);
  EXPECT_TRUE(toIsometry(plan->pose_).isApprox(content.pose));
  EXPECT_EQ(plan->trajectory_.points_._length, 1U);  // the t = 0 start is left out
  EXPECT_EQ(plan->trajectory_.joint_names_._length, 2U);
  // A plan whose confirmation window has already closed says so (0), never a negative window.
  EXPECT_EQ(toDuration(toPlanMsg(content, now + 6s)->confirm_within_), 0s);
  EXPECT_EQ(toDuration(toPlanMsg(content, now + 4s)->confirm_within_), 1s);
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
  for (const ex::RejectCode code :
       {ex::RejectCode::kNone, ex::RejectCode::kExpired, ex::RejectCode::kUnknownRequest,
        ex::RejectCode::kNoSnapshot, ex::RejectCode::kInvalid, ex::RejectCode::kNoGrasp,
        ex::RejectCode::kNoPath, ex::RejectCode::kBusy, ex::RejectCode::kQueueFull,
        ex::RejectCode::kWrongStation, ex::RejectCode::kLatched, ex::RejectCode::kStaleState,
        ex::RejectCode::kHandFull, ex::RejectCode::kHandEmpty}) {
    EXPECT_EQ(rejectCodeFromWire(toWire(code)), code) << ex::toString(code);
  }
  EXPECT_EQ(toWire(ex::RejectCode::kBusy), pats_msgs_msg_dds__Plan_Constants_REJECT_BUSY_);
  EXPECT_EQ(toWire(ex::RejectCode::kQueueFull), 8);
  EXPECT_EQ(toWire(ex::RejectCode::kWrongStation), 9);
  EXPECT_EQ(toWire(ex::RejectCode::kLatched), 10);
  EXPECT_EQ(toWire(ex::RejectCode::kStaleState), 11);
  EXPECT_EQ(toWire(ex::RejectCode::kHandFull), 12);
  EXPECT_EQ(toWire(ex::RejectCode::kHandEmpty), 13);
  EXPECT_EQ(toWire(ex::Latch::kNone), pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_);
  EXPECT_EQ(toWire(ex::Latch::kStop), pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STOP_);
  EXPECT_EQ(toWire(ex::Latch::kStationLost),
            pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STATION_LOST_);
  EXPECT_EQ(toWire(ex::Latch::kFault), pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_FAULT_);
  EXPECT_EQ(toWire(ex::Latch::kStop), 1);
  EXPECT_EQ(toWire(ex::Latch::kFault), 3);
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

TEST(ExecutorConversion, CommandsTakeTheirActionIdsDeadlineAndRefusal) {
  const auto now = Clock::now();
  Message<msg::Command> c;
  setHeader(c->header_, now + 1h, "");  // the sender's clock does not matter
  c->station_id_ = kStation;
  c->command_id_ = 0x1234567890ULL;
  assignString(c->request_id_, "5");
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
  c->time_to_live_ = toDurationMsg(1s);
  ex::Command taken = takeCommand(*c, now);
  EXPECT_EQ(taken.station, kStation);
  EXPECT_EQ(taken.commandId, 0x1234567890ULL);
  EXPECT_EQ(taken.requestId, "5");
  EXPECT_EQ(taken.action, ex::CommandAction::kConfirm);
  EXPECT_EQ(taken.expiry, now + 1s);
  EXPECT_FALSE(taken.invalid.has_value());
  EXPECT_EQ(takeCommand(*c, now + 2s).expiry, now + 3s);  // from receipt, on the receiver's clock
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_;
  EXPECT_EQ(takeCommand(*c, now).action, ex::CommandAction::kCancel);
  EXPECT_FALSE(takeCommand(*c, now).invalid.has_value());

  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
  c->time_to_live_ = toDurationMsg(-1s);
  taken = takeCommand(*c, now);
  ASSERT_TRUE(taken.invalid.has_value());
  EXPECT_EQ(taken.invalid->code, ex::RejectCode::kExpired);
  EXPECT_EQ(taken.invalid->reason, "request expired 1000 ms before it was sent");
  c->time_to_live_ = toDurationMsg(1s);
  c->station_id_ = common::kNoStation;
  taken = takeCommand(*c, now);
  ASSERT_TRUE(taken.invalid.has_value());
  EXPECT_EQ(taken.invalid->code, ex::RejectCode::kInvalid);

  // STOP and RESUME: no request id, no time-to-live, and still valid; their ids are kept.
  Message<msg::Command> stop;
  stop->station_id_ = kStation;
  stop->command_id_ = 8;
  stop->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;
  taken = takeCommand(*stop, now);
  EXPECT_EQ(taken.action, ex::CommandAction::kStop);
  EXPECT_EQ(taken.station, kStation);
  EXPECT_EQ(taken.commandId, 8u);
  EXPECT_FALSE(taken.invalid.has_value());
  stop->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_;
  stop->command_id_ = 9;
  taken = takeCommand(*stop, now);
  EXPECT_EQ(taken.action, ex::CommandAction::kResume);
  EXPECT_EQ(taken.commandId, 9u);
  EXPECT_FALSE(taken.invalid.has_value());

  c->station_id_ = kStation;
  c->action_ = 9;
  taken = takeCommand(*c, now);
  EXPECT_EQ(taken.action, ex::CommandAction::kCancel);
  ASSERT_TRUE(taken.invalid.has_value());
  EXPECT_NE(taken.invalid->reason.find("unknown command action 9"), std::string::npos);
}

TEST(ExecutorConversion, HeartbeatKeepsStationSequenceAndName) {
  Message<msg::StationHeartbeat> beat;
  setHeader(beat->header_, Clock::now(), "");
  beat->station_id_ = kStation;
  beat->sequence_ = 0xfffffffffffffffeULL;
  assignString(beat->station_name_, "bench-2:4711");
  const ex::StationBeat taken = takeHeartbeat(*beat);
  EXPECT_EQ(taken.station, kStation);
  EXPECT_EQ(taken.sequence, 0xfffffffffffffffeULL);
  EXPECT_EQ(taken.name, "bench-2:4711");
}

TEST(ExecutorConversion, StatusRejectionAndGripperCommandOnTheWire) {
  const auto now = Clock::now();
  ex::StatusValue v;
  v.state = ex::ExecutorState::kExecuting;
  v.phase = ex::Phase::kLifting;
  v.progress = 0.5F;
  v.ownerStation = kStation;
  v.currentRequestId = "3";
  v.holding = true;
  v.lastStation = 0x0123456789abcdefULL;
  v.lastResult = ex::Result::kSucceeded;
  v.lastRequestId = "2";
  v.latch = ex::Latch::kStop;
  v.latchStation = 0xfedcba9876543210ULL;
  v.latchCommand = 77;
  v.queueLength = 5;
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
  EXPECT_EQ(status->owner_station_id_, kStation);
  EXPECT_EQ(status->last_station_id_, 0x0123456789abcdefULL);
  EXPECT_EQ(status->latch_, pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STOP_);
  EXPECT_EQ(status->latch_station_id_, 0xfedcba9876543210ULL);
  EXPECT_EQ(status->latch_command_id_, 77u);
  EXPECT_EQ(status->queue_length_, 5u);
  v.latch = ex::Latch::kStationLost;
  EXPECT_EQ(toStatusMsg(v, now)->latch_,
            pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STATION_LOST_);
  const auto idle = toStatusMsg(ex::StatusValue{}, now);
  EXPECT_EQ(idle->owner_station_id_, common::kNoStation);
  EXPECT_EQ(idle->latch_, pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_);
  EXPECT_EQ(idle->latch_command_id_, 0u);
  EXPECT_EQ(idle->queue_length_, 0u);

  const auto plan = toRejectionMsg(kStation, "8", ex::PlanKind::kPlace,
                                   {ex::RejectCode::kNoSnapshot, "no cloud"}, now);
  EXPECT_EQ(plan->station_id_, kStation);
  EXPECT_EQ(viewString(plan->request_id_), "8");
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
  g->force_ = 31.5;
  assignString(g->last_request_id_, "executor-1-2");
  g->last_result_ = pats_msgs_msg_dds__GripperState_Constants_RESULT_SUCCEEDED_;
  const ex::GripperReading hand = toGripperReading(*g);
  EXPECT_DOUBLE_EQ(hand.width, 0.03);
  EXPECT_TRUE(hand.grasped);
  EXPECT_DOUBLE_EQ(hand.force, 31.5);
  EXPECT_EQ(hand.lastRequestId, "executor-1-2");
  EXPECT_EQ(hand.lastResult, ex::GripperResult::kSucceeded);
}

}  // namespace
}  // namespace pats::comms
