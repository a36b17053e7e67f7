#include "pats/executor/request_intake.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "pats/comms/image_conversion.hpp"
#include "pats/comms/pose_conversion.hpp"

namespace pats::executor {
namespace {

using namespace std::chrono_literals;
using comms::Clock;

constexpr int kW = 16;
constexpr int kH = 12;

comms::Message<comms::msg::GraspRequest> graspRequest(Clock::time_point now) {
  comms::Message<comms::msg::GraspRequest> r;
  comms::assignString(r->request_id_, "42");
  r->expiry_ = comms::toTimeMsg(now + 10s);
  r->snapshot_stamp_.sec_ = 1000;
  r->snapshot_stamp_.nanosec_ = 5;
  r->pixel_u_ = 5;
  r->pixel_v_ = 6;
  cv::Mat mask(kH, kW, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(4, 4, 4, 4)).setTo(255);
  auto image = comms::toImageMsg(mask, comms::encoding::kMono8, now, "camera_optical");
  r->mask_ = *image;
  *image = comms::msg::Image{};  // ownership moved into the request
  return r;
}

std::shared_ptr<const CameraCloud> cloudAt(std::int64_t stamp, int w = kW, int h = kH) {
  auto c = std::make_shared<CameraCloud>();
  c->stampNs = stamp;
  c->frameId = "camera_optical";
  c->cloud.width = w;
  c->cloud.height = h;
  c->cloud.points.assign(static_cast<std::size_t>(w * h), Eigen::Vector3f(0.0F, 0.0F, 1.0F));
  return c;
}

TEST(RequestIntake, CopiesAValidGraspRequest) {
  const auto now = Clock::now();
  auto r = graspRequest(now);
  const GraspJob job = takeGraspRequest(*r, now);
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
    r->expiry_ = comms::toTimeMsg(now - 1s);
    const auto job = takeGraspRequest(*r, now);
    ASSERT_TRUE(job.invalid.has_value());
    EXPECT_EQ(job.invalid->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  }
  {
    auto r = graspRequest(now);
    std::fill(r->mask_.data_._buffer, r->mask_.data_._buffer + r->mask_.data_._length, 0);
    const auto job = takeGraspRequest(*r, now);
    ASSERT_TRUE(job.invalid.has_value());
    EXPECT_EQ(job.invalid->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
    EXPECT_FALSE(job.invalid->reason.empty());
  }
  {
    auto r = graspRequest(now);
    r->pixel_u_ = kW;  // outside
    EXPECT_EQ(takeGraspRequest(*r, now).invalid->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
  }
  {
    auto r = graspRequest(now);
    comms::assignString(r->mask_.encoding_, "rgb8");
    EXPECT_EQ(takeGraspRequest(*r, now).invalid->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
  }
  {
    auto r = graspRequest(now);
    r->mask_.data_._length = 7;  // shorter than step × height
    EXPECT_EQ(takeGraspRequest(*r, now).invalid->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
  }
  {
    comms::Message<comms::msg::PlaceRequest> p;
    p->expiry_ = comms::toTimeMsg(now + 1s);  // but no id
    EXPECT_EQ(takePlaceRequest(*p, now).invalid->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
    comms::assignString(p->request_id_, "7");
    EXPECT_FALSE(takePlaceRequest(*p, now).invalid.has_value());
    EXPECT_EQ(takePlaceRequest(*p, now + 2s).invalid->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  }
  EXPECT_FALSE(checkNotExpired(now, now).has_value());
  EXPECT_EQ(checkNotExpired(now, now + 1ms)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
}

TEST(RequestIntake, PairsByStampOrSaysWhyNot) {
  CloudRing ring;
  auto none = pairWithCloud(5, ring);
  ASSERT_TRUE(none.rejection.has_value());
  EXPECT_EQ(none.rejection->code, pats_msgs_msg_dds__Plan_Constants_REJECT_NO_SNAPSHOT_);
  EXPECT_NE(none.rejection->reason.find("no camera cloud"), std::string::npos);
  ring.push(cloudAt(1'000'000'000));
  auto found = pairWithCloud(1'000'000'000, ring);
  EXPECT_FALSE(found.rejection.has_value());
  EXPECT_NE(found.cloud, nullptr);
  auto old = pairWithCloud(10, ring);
  ASSERT_TRUE(old.rejection.has_value());
  EXPECT_NE(old.rejection->reason.find("too old"), std::string::npos);
}

TEST(RequestIntake, AMaskOfAnotherSizeIsInvalid) {
  const auto now = Clock::now();
  auto r = graspRequest(now);
  const GraspJob job = takeGraspRequest(*r, now);
  EXPECT_FALSE(checkAgainstCloud(job, *cloudAt(1)).has_value());
  const auto bad = checkAgainstCloud(job, *cloudAt(1, 640, 480));
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
  EXPECT_NE(bad->reason.find("640x480"), std::string::npos);
  PlaceJob place;
  place.pixel = {kW + 3, 0};
  EXPECT_EQ(checkAgainstCloud(place, *cloudAt(1))->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
}

TEST(RequestIntake, ProposalCarriesPoseApproachAndTrajectory) {
  ProposalContent content;
  content.kind = pats_msgs_msg_dds__Plan_Constants_KIND_GRASP_;
  content.pose.translation() = Eigen::Vector3d(0.5, 0.1, 0.2);
  content.approachType = pats_msgs_msg_dds__Plan_Constants_APPROACH_SIDE_;
  content.width = 0.05;
  content.approach = Eigen::Vector3d(2.0, 0.0, 0.0);
  content.approachDistance = 0.12;
  motion::Trajectory transit;
  transit.times = {0.0, 1.0};
  transit.positions = {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)};
  const auto now = Clock::now();
  const auto plan = makeProposal("9", content, now + 5s, transit, {"a", "b"}, now);
  EXPECT_TRUE(plan->accepted_);
  EXPECT_EQ(plan->reject_code_, pats_msgs_msg_dds__Plan_Constants_REJECT_NONE_);
  EXPECT_EQ(comms::viewString(plan->request_id_), "9");
  EXPECT_EQ(comms::viewString(plan->header_.frame_id_), "base");
  EXPECT_DOUBLE_EQ(plan->approach_.x_, 1.0);
  EXPECT_TRUE(comms::toIsometry(plan->pose_).isApprox(content.pose));
  EXPECT_EQ(plan->trajectory_.points_._length, 1U);  // the t = 0 start is left out
  EXPECT_EQ(plan->trajectory_.joint_names_._length, 2U);
}

}  // namespace
}  // namespace pats::executor
