// The session ↔ wire mapping without DDS: round trips, the phase and latch vocabulary, station
// ids and time-to-live on what a station sends, the status as one station reads it, malformed
// input.
#include "pats/comms/session_conversion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/image_conversion.hpp"
#include "pats/comms/request_validation.hpp"

namespace pats::comms {
namespace {

using session::Phase;

constexpr common::StationId kStation = 0xa5a5a5a5deadbeefULL;
constexpr common::StationId kOtherStation = 0x00000000deadbeefULL;  // the same low 32 bits

TEST(SessionConversionTest, TimeRoundTrips) {
  for (const session::TimeNs t : {session::TimeNs{0}, session::TimeNs{1'234'567'891},
                                  session::TimeNs{1'765'000'000'123'456'789}}) {
    EXPECT_EQ(timeNsFromMsg(timeNsToMsg(t)), t);
  }
  EXPECT_EQ(timeNsToMsg(2'500'000'000).sec_, 2);
  EXPECT_EQ(timeNsToMsg(2'500'000'000).nanosec_, 500'000'000u);
}

TEST(SessionConversionTest, EveryPhaseHasItsProtocolName) {
  const std::pair<Phase, std::string_view> expected[] = {
      {Phase::kIdle, ""},
      {Phase::kPlanning, protocol::kPlanningPhase},
      {Phase::kApproaching, protocol::kApproachingPhase},
      {Phase::kGrasping, protocol::kGraspingPhase},
      {Phase::kLifting, protocol::kLiftingPhase},
      {Phase::kHolding, protocol::kHoldingPhase},
      {Phase::kPlacing, protocol::kPlacingPhase},
      {Phase::kReleasing, protocol::kReleasingPhase},
      {Phase::kRetreating, protocol::kRetreatingPhase},
      {Phase::kDone, protocol::kDonePhase},
      {Phase::kStopped, protocol::kStoppedPhase},
      {Phase::kFailed, protocol::kFailedPhase}};
  for (const auto& [phase, wire] : expected) {
    EXPECT_EQ(phaseToWire(phase), wire);
    EXPECT_EQ(phaseFromWire(wire), phase) << wire;
  }
  EXPECT_FALSE(phaseFromWire("Approaching").has_value());
  EXPECT_FALSE(phaseFromWire("idle").has_value());
}

TEST(SessionConversionTest, OutcomesRoundTrip) {
  for (const auto o : {session::Outcome::kSucceeded, session::Outcome::kFailed,
                       session::Outcome::kCancelled, session::Outcome::kStopped,
                       session::Outcome::kRejected}) {
    EXPECT_EQ(outcomeFromWire(outcomeToWire(o)), o);
  }
  EXPECT_FALSE(outcomeFromWire(pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_NONE_));
  EXPECT_FALSE(outcomeFromWire(77));
}

TEST(SessionConversionTest, GraspAndPlaceRequestsRoundTrip) {
  session::GraspRequest g;
  g.id = (std::uint64_t{3} << 48) | 12;
  g.snapshotStamp = 1'700'000'000'000'000'001;
  g.expiry = 1'700'000'005'000'000'000;
  g.pixel = {4, 1};
  g.mask = cv::Mat1b(3, 6, uchar{0});
  g.mask(1, 4) = 255;
  const auto wire = toGraspRequestMsg(g, 1'700'000'000'100'000'000, kStation);
  EXPECT_EQ(viewString(wire->header_.frame_id_), protocol::kCameraOpticalFrame);
  EXPECT_EQ(timeNsFromMsg(wire->header_.stamp_), 1'700'000'000'100'000'000);
  EXPECT_EQ(wire->station_id_, kStation);
  // The time-to-live is what is left at sending, on the station's clock: 4.9 s.
  EXPECT_EQ(wire->time_to_live_.sec_, 4);
  EXPECT_EQ(wire->time_to_live_.nanosec_, 900'000'000u);
  const session::GraspRequest back = fromGraspRequestMsg(*wire);
  EXPECT_EQ(back.id, g.id);
  EXPECT_EQ(back.snapshotStamp, g.snapshotStamp);
  EXPECT_EQ(back.expiry, g.expiry);
  EXPECT_EQ(back.pixel, g.pixel);
  EXPECT_EQ(cv::countNonZero(back.mask != g.mask), 0);

  session::PlaceRequest p{99, g.id, 5, 6, {7, 8}};
  const auto placeWire = toPlaceRequestMsg(p, 1, kStation);
  EXPECT_EQ(placeWire->station_id_, kStation);
  EXPECT_EQ(toDuration(placeWire->time_to_live_).count(), 5);  // expiry 6 − sent 1
  const session::PlaceRequest pb = fromPlaceRequestMsg(*placeWire);
  EXPECT_EQ(pb.id, 99u);
  EXPECT_EQ(pb.graspId, g.id);
  EXPECT_EQ(pb.snapshotStamp, 5);
  EXPECT_EQ(pb.expiry, 6);
  EXPECT_EQ(pb.pixel, cv::Point(7, 8));
  p.graspId = session::kNoRequest;
  EXPECT_TRUE(viewString(toPlaceRequestMsg(p, 1, kStation)->grasp_request_id_).empty());
  p.pixel = {-1, 0};
  EXPECT_THROW(toPlaceRequestMsg(p, 1, kStation), MessageError);
}

TEST(SessionConversionTest, ARequestAlreadyExpiredGoesOutWithANegativeTimeToLive) {
  session::GraspRequest g;
  g.id = 4;
  g.expiry = 1'000'000'000;
  g.pixel = {0, 0};
  g.mask = cv::Mat1b(1, 1, uchar{255});
  const auto wire = toGraspRequestMsg(g, 3'500'000'000, kStation);
  EXPECT_EQ(toDuration(wire->time_to_live_).count(), -2'500'000'000);
  EXPECT_EQ(wire->time_to_live_.sec_, -3);  // builtin Duration: nanosec stays positive
  EXPECT_EQ(wire->time_to_live_.nanosec_, 500'000'000u);
  EXPECT_EQ(fromGraspRequestMsg(*wire).expiry, g.expiry);
  EXPECT_EQ(checkGraspRequest(*wire)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  // Expired 136 years minus 10 s ago (2^32 s): still refused, never 10 s to live.
  g.expiry = 3'500'000'000 - (std::int64_t{1} << 32) * 1'000'000'000 + 10'000'000'000;
  const auto ancient = toGraspRequestMsg(g, 3'500'000'000, kStation);
  EXPECT_LT(toDuration(ancient->time_to_live_).count(), 0);
  ASSERT_TRUE(checkGraspRequest(*ancient).has_value());
  EXPECT_EQ(checkGraspRequest(*ancient)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
}

TEST(SessionConversionTest, CommandsCarryStationCommandIdAndTimeToLive) {
  constexpr std::uint8_t kConfirm = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
  constexpr std::uint8_t kCancel = pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_;
  constexpr std::uint8_t kStop = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;
  constexpr std::uint8_t kResume = pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_;
  const auto confirm = toCommandMsg(kConfirm, 12, 2'000'000'000, 5'000'000'000, kStation, 41);
  EXPECT_EQ(confirm->action_, kConfirm);
  EXPECT_EQ(confirm->station_id_, kStation);
  EXPECT_EQ(confirm->command_id_, 41u);
  EXPECT_EQ(viewString(confirm->request_id_), "12");
  EXPECT_EQ(timeNsFromMsg(confirm->header_.stamp_), 2'000'000'000);
  EXPECT_EQ(confirm->time_to_live_.sec_, 5);
  EXPECT_EQ(confirm->time_to_live_.nanosec_, 0u);
  const auto cancel = toCommandMsg(kCancel, 12, 0, 250'000'000, kStation, 42);
  EXPECT_EQ(cancel->action_, kCancel);
  EXPECT_EQ(cancel->command_id_, 42u);
  EXPECT_EQ(toDuration(cancel->time_to_live_).count(), 250'000'000);
  for (const std::uint8_t action : {kStop, kResume}) {
    // No request and no time-to-live, even when given: STOP always acts, RESUME is about no
    // request. Station and command id still go out (a STOP's id is echoed by the latch).
    const auto c = toCommandMsg(action, 12, 0, 5'000'000'000, kStation, 43);
    EXPECT_EQ(c->action_, action);
    EXPECT_EQ(c->station_id_, kStation);
    EXPECT_EQ(c->command_id_, 43u);
    EXPECT_TRUE(viewString(c->request_id_).empty());
    EXPECT_EQ(toDuration(c->time_to_live_).count(), 0);
  }
}

TEST(SessionConversionTest, BadRequestsAreRefused) {
  session::GraspRequest g;
  g.id = 1;
  g.pixel = {0, 0};
  EXPECT_THROW(toGraspRequestMsg(g, 0, kStation), MessageError);  // no mask
  g.mask = cv::Mat1b(2, 2, uchar{255});
  g.pixel = {2, 0};
  EXPECT_THROW(toGraspRequestMsg(g, 0, kStation), MessageError);  // pixel outside
  g.pixel = {1, 1};
  g.id = session::kNoRequest;
  EXPECT_THROW(toGraspRequestMsg(g, 0, kStation), MessageError);
  EXPECT_THROW(toCommandMsg(pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_,
                            session::kNoRequest, 0, 1, kStation, 1),
               MessageError);
  EXPECT_THROW(toCommandMsg(9, 3, 0, 1, kStation, 1), MessageError);
  auto foreign = toGraspRequestMsg({5, 0, 0, {0, 0}, cv::Mat1b(1, 1, uchar{255})}, 0, kStation);
  assignString(foreign->request_id_, "client-b:5");
  EXPECT_THROW(fromGraspRequestMsg(*foreign), MessageError);
}

session::Proposal sideGrasp() {
  session::Proposal p;
  p.requestId = 17;
  p.kind = session::RequestKind::kGrasp;
  p.feasible = true;
  p.graspType = session::GraspType::kSide;
  p.gripperWidth = 0.031;
  p.pose.position = {0.5, -0.2, 0.3};
  p.pose.orientation = {0.5, 0.5, 0.5, 0.5};
  p.approach = {0, 1, 0};
  p.approachLength = 0.08;
  return p;
}

TEST(SessionConversionTest, PlanRoundTripsToProposal) {
  const session::Proposal p = sideGrasp();
  const auto wire = toPlanMsg(p, 10, kStation);
  EXPECT_EQ(viewString(wire->header_.frame_id_), protocol::kBaseFrame);
  EXPECT_EQ(wire->station_id_, kStation);
  const session::Proposal back = toProposal(*wire);
  EXPECT_EQ(back.requestId, 17u);
  EXPECT_EQ(back.kind, session::RequestKind::kGrasp);
  EXPECT_TRUE(back.feasible);
  EXPECT_EQ(back.graspType, session::GraspType::kSide);
  EXPECT_DOUBLE_EQ(back.gripperWidth, 0.031);
  EXPECT_EQ(back.pose.position, p.pose.position);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(back.pose.orientation[i], 0.5);
  EXPECT_EQ(back.approach, p.approach);
  EXPECT_DOUBLE_EQ(back.approachLength, 0.08);
  EXPECT_EQ(back.planningTime, 0.0);
}

TEST(SessionConversionTest, RejectionNeedsNoGeometry) {
  session::Proposal r;
  r.requestId = 4;
  r.kind = session::RequestKind::kPlace;
  r.feasible = false;
  r.reason = "no free space";
  auto wire = toPlanMsg(r, 0, kStation);
  wire->pose_.orientation_ = msg::Quaternion{0, 0, 0, 0};
  const session::Proposal back = toProposal(*wire);
  EXPECT_FALSE(back.feasible);
  EXPECT_EQ(back.kind, session::RequestKind::kPlace);
  EXPECT_EQ(back.reason, "no free space");
}

TEST(SessionConversionTest, MalformedPlansThrow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expectThrows = [](auto mutate) {
    auto wire = toPlanMsg(sideGrasp(), 0, kStation);
    mutate(*wire);
    EXPECT_THROW(toProposal(*wire), MessageError);
  };
  expectThrows([&](msg::Plan& m) { m.pose_.position_.x_ = nan; });
  expectThrows([&](msg::Plan& m) { m.pose_.orientation_.w_ = nan; });
  expectThrows([](msg::Plan& m) { m.pose_.orientation_ = msg::Quaternion{0, 0, 0, 0}; });
  expectThrows([](msg::Plan& m) { m.pose_.orientation_ = msg::Quaternion{0, 0, 0, 2}; });
  expectThrows([&](msg::Plan& m) { m.width_ = nan; });
  expectThrows([](msg::Plan& m) { m.width_ = -0.01; });
  expectThrows([&](msg::Plan& m) { m.approach_.z_ = std::numeric_limits<double>::infinity(); });
  expectThrows([](msg::Plan& m) { m.approach_distance_ = -1; });
  expectThrows([](msg::Plan& m) { m.kind_ = 7; });
  expectThrows([](msg::Plan& m) { assignString(m.request_id_, "abc"); });
}

TEST(SessionConversionTest, StatusMapping) {
  session::RobotStatus s{23, Phase::kLifting, 0.75, true, "lifting", 1'000};
  s.queueLength = 3;
  const auto wire = toStatusMsg(s,
                                session::RobotResult{22, session::RequestKind::kGrasp,
                                                     session::Outcome::kCancelled, false, ""},
                                kStation);
  EXPECT_EQ(wire->state_, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_EXECUTING_);
  EXPECT_EQ(wire->owner_station_id_, kStation);
  EXPECT_EQ(wire->last_station_id_, kStation);
  EXPECT_EQ(viewString(wire->last_request_id_), "22");
  EXPECT_EQ(wire->last_result_, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_CANCELLED_);
  EXPECT_EQ(wire->latch_, pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_);
  EXPECT_EQ(wire->latch_station_id_, common::kNoStation);
  EXPECT_EQ(wire->queue_length_, 3u);
  const session::RobotStatus back = toRobotStatus(*wire, kStation);
  EXPECT_EQ(back.requestId, 23u);
  EXPECT_FALSE(back.busyForAnotherStation);
  EXPECT_EQ(back.phase, Phase::kLifting);
  EXPECT_DOUBLE_EQ(back.progress, 0.75);
  EXPECT_TRUE(back.holding);
  EXPECT_EQ(back.message, "lifting");
  EXPECT_EQ(back.stamp, 1'000);
  EXPECT_EQ(back.latch, session::Latch::kNone);
  EXPECT_FALSE(back.latchedByThisStation);
  EXPECT_FALSE(back.stopAcknowledged);
  EXPECT_EQ(back.queueLength, 3u);

  // The same status read by another station: the robot is busy, but not with its request.
  const session::RobotStatus other = toRobotStatus(*wire, kOtherStation);
  EXPECT_EQ(other.requestId, session::kNoRequest);
  EXPECT_TRUE(other.busyForAnotherStation);
  EXPECT_EQ(other.phase, Phase::kLifting);
  EXPECT_TRUE(other.holding);
  EXPECT_EQ(other.queueLength, 3u);

  auto stopped = toStatusMsg(session::RobotStatus{}, std::nullopt, kStation);
  EXPECT_EQ(stopped->owner_station_id_, common::kNoStation);  // idle: nobody owns it
  EXPECT_EQ(stopped->last_station_id_, common::kNoStation);
  EXPECT_FALSE(toRobotStatus(*stopped, kStation).busyForAnotherStation);
  EXPECT_FALSE(toRobotStatus(*stopped, kOtherStation).busyForAnotherStation);
  stopped->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_STOPPED_;
  EXPECT_EQ(toRobotStatus(*stopped, kStation).phase, Phase::kStopped);
  stopped->progress_ = 3.0f;
  EXPECT_DOUBLE_EQ(toRobotStatus(*stopped, kStation).progress, 1.0);
  stopped->owner_station_id_ = kStation;
  assignString(stopped->current_request_id_, "someone-else");
  EXPECT_EQ(toRobotStatus(*stopped, kStation).requestId, session::kNoRequest);
  stopped->progress_ = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(toRobotStatus(*stopped, kStation), MessageError);
  stopped->progress_ = 0;
  assignString(stopped->phase_, "teleporting");
  EXPECT_THROW(toRobotStatus(*stopped, kStation), MessageError);
}

TEST(SessionConversionTest, LatchAsEachStationReadsIt) {
  auto wire = toStatusMsg(session::RobotStatus{}, std::nullopt, kStation);
  wire->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_STOPPED_;
  wire->latch_ = pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STOP_;
  wire->latch_station_id_ = kStation;
  wire->latch_command_id_ = 7;
  const session::RobotStatus mine = toRobotStatus(*wire, kStation);
  EXPECT_EQ(mine.latch, session::Latch::kStop);
  EXPECT_TRUE(mine.latchedByThisStation);
  EXPECT_FALSE(mine.stopAcknowledged) << "only the link knows its STOPs";
  const session::RobotStatus theirs = toRobotStatus(*wire, kOtherStation);
  EXPECT_EQ(theirs.latch, session::Latch::kStop);
  EXPECT_FALSE(theirs.latchedByThisStation);

  const std::pair<std::uint8_t, session::Latch> latches[] = {
      {pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_, session::Latch::kNone},
      {pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STOP_, session::Latch::kStop},
      {pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STATION_LOST_,
       session::Latch::kStationLost},
      {pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_FAULT_, session::Latch::kFault}};
  for (const auto& [code, latch] : latches) {
    wire->latch_ = code;
    EXPECT_EQ(toRobotStatus(*wire, kStation).latch, latch) << int{code};
    // The robot side writes the same code back.
    session::RobotStatus s;
    s.latch = latch;
    EXPECT_EQ(toStatusMsg(s, std::nullopt, kStation)->latch_, code);
  }
  // A released latch names nobody, whatever station fields a sloppy sender left.
  wire->latch_ = pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_;
  EXPECT_FALSE(toRobotStatus(*wire, kStation).latchedByThisStation);
  wire->latch_ = 4;
  EXPECT_THROW(toRobotStatus(*wire, kStation), MessageError);

  session::RobotStatus lost;
  lost.latch = session::Latch::kStationLost;
  lost.latchedByThisStation = true;
  const auto lostWire = toStatusMsg(lost, std::nullopt, kStation);
  EXPECT_EQ(lostWire->latch_station_id_, kStation);
  EXPECT_TRUE(toRobotStatus(*lostWire, kStation).latchedByThisStation);
  EXPECT_FALSE(toRobotStatus(*lostWire, kOtherStation).latchedByThisStation);
}

TEST(SessionConversionTest, ColourImagesBecomeBgr) {
  cv::Mat rgb(1, 2, CV_8UC3);
  rgb.at<cv::Vec3b>(0, 0) = {1, 2, 3};
  rgb.at<cv::Vec3b>(0, 1) = {4, 5, 6};
  auto wire = toImageMsg(rgb, "rgb8", Clock::now(), "cam");
  const cv::Mat bgr = toBgrImage(*wire);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(3, 2, 1));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(6, 5, 4));
  assignString(wire->encoding_, "bgr8");
  EXPECT_EQ(toBgrImage(*wire).at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
  assignString(wire->encoding_, "mono16");
  EXPECT_THROW(toBgrImage(*wire), MessageError);
}

}  // namespace
}  // namespace pats::comms
