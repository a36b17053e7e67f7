// The session ↔ wire mapping without DDS: round trips, the phase vocabulary, malformed input.
#include "pats/comms/session_conversion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/image_conversion.hpp"

namespace pats::comms {
namespace {

using session::Phase;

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
  const auto wire = toGraspRequestMsg(g, 1'700'000'000'100'000'000);
  EXPECT_EQ(viewString(wire->header_.frame_id_), protocol::kCameraOpticalFrame);
  EXPECT_EQ(timeNsFromMsg(wire->header_.stamp_), 1'700'000'000'100'000'000);
  const session::GraspRequest back = fromGraspRequestMsg(*wire);
  EXPECT_EQ(back.id, g.id);
  EXPECT_EQ(back.snapshotStamp, g.snapshotStamp);
  EXPECT_EQ(back.expiry, g.expiry);
  EXPECT_EQ(back.pixel, g.pixel);
  EXPECT_EQ(cv::countNonZero(back.mask != g.mask), 0);

  session::PlaceRequest p{99, g.id, 5, 6, {7, 8}};
  const session::PlaceRequest pb = fromPlaceRequestMsg(*toPlaceRequestMsg(p, 1));
  EXPECT_EQ(pb.id, 99u);
  EXPECT_EQ(pb.graspId, g.id);
  EXPECT_EQ(pb.snapshotStamp, 5);
  EXPECT_EQ(pb.expiry, 6);
  EXPECT_EQ(pb.pixel, cv::Point(7, 8));
  p.graspId = session::kNoRequest;
  EXPECT_TRUE(viewString(toPlaceRequestMsg(p, 1)->grasp_request_id_).empty());
  p.pixel = {-1, 0};
  EXPECT_THROW(toPlaceRequestMsg(p, 1), MessageError);
}

TEST(SessionConversionTest, BadRequestsAreRefused) {
  session::GraspRequest g;
  g.id = 1;
  g.pixel = {0, 0};
  EXPECT_THROW(toGraspRequestMsg(g, 0), MessageError);  // no mask
  g.mask = cv::Mat1b(2, 2, uchar{255});
  g.pixel = {2, 0};
  EXPECT_THROW(toGraspRequestMsg(g, 0), MessageError);  // pixel outside
  g.pixel = {1, 1};
  g.id = session::kNoRequest;
  EXPECT_THROW(toGraspRequestMsg(g, 0), MessageError);
  EXPECT_THROW(toCommandMsg(pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_,
                            session::kNoRequest, 0, 1),
               MessageError);
  EXPECT_THROW(toCommandMsg(9, 3, 0, 1), MessageError);
  auto foreign = toGraspRequestMsg({5, 0, 0, {0, 0}, cv::Mat1b(1, 1, uchar{255})}, 0);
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
  const auto wire = toPlanMsg(p, 10);
  EXPECT_EQ(viewString(wire->header_.frame_id_), protocol::kBaseFrame);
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
  auto wire = toPlanMsg(r, 0);
  wire->pose_.orientation_ = msg::Quaternion{0, 0, 0, 0};
  const session::Proposal back = toProposal(*wire);
  EXPECT_FALSE(back.feasible);
  EXPECT_EQ(back.kind, session::RequestKind::kPlace);
  EXPECT_EQ(back.reason, "no free space");
}

TEST(SessionConversionTest, MalformedPlansThrow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expectThrows = [](auto mutate) {
    auto wire = toPlanMsg(sideGrasp(), 0);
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
  const auto wire = toStatusMsg(s, session::RobotResult{22, session::RequestKind::kGrasp,
                                                        session::Outcome::kCancelled, false, ""});
  EXPECT_EQ(wire->state_, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_EXECUTING_);
  EXPECT_EQ(viewString(wire->last_request_id_), "22");
  EXPECT_EQ(wire->last_result_, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_CANCELLED_);
  const session::RobotStatus back = toRobotStatus(*wire);
  EXPECT_EQ(back.requestId, 23u);
  EXPECT_EQ(back.phase, Phase::kLifting);
  EXPECT_DOUBLE_EQ(back.progress, 0.75);
  EXPECT_TRUE(back.holding);
  EXPECT_EQ(back.message, "lifting");
  EXPECT_EQ(back.stamp, 1'000);

  auto stopped = toStatusMsg(session::RobotStatus{}, std::nullopt);
  stopped->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_STOPPED_;
  EXPECT_EQ(toRobotStatus(*stopped).phase, Phase::kStopped);
  stopped->progress_ = 3.0f;
  EXPECT_DOUBLE_EQ(toRobotStatus(*stopped).progress, 1.0);
  assignString(stopped->current_request_id_, "someone-else");
  EXPECT_EQ(toRobotStatus(*stopped).requestId, session::kNoRequest);
  stopped->progress_ = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(toRobotStatus(*stopped), MessageError);
  stopped->progress_ = 0;
  assignString(stopped->phase_, "teleporting");
  EXPECT_THROW(toRobotStatus(*stopped), MessageError);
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
