// The receipt checks of requests and commands (request_validation.hpp): time-to-live, station
// id, request id, mask; STOP and RESUME need only their action; the gripper command's absolute
// expiry; the rejection plan.
#include <gtest/gtest.h>

#include "pats/comms/request_validation.hpp"

namespace pats::comms {
namespace {

using namespace std::chrono_literals;

constexpr std::uint64_t kStation = 0x9e3779b97f4a7c15ULL;

Message<msg::GraspRequest> validRequest() {
  Message<msg::GraspRequest> r;
  r->station_id_ = kStation;
  assignString(r->request_id_, "1");
  r->time_to_live_ = toDurationMsg(5s);
  r->mask_.width_ = 4;
  r->mask_.height_ = 3;
  r->mask_.step_ = 4;
  assignString(r->mask_.encoding_, "mono8");
  resizeSequence(r->mask_.data_, 12);
  r->mask_.data_._buffer[6] = 255;
  r->pixel_u_ = 2;
  r->pixel_v_ = 1;
  return r;
}

Message<msg::Command> confirmCommand() {
  Message<msg::Command> c;
  c->station_id_ = kStation;
  c->command_id_ = 3;
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
  assignString(c->request_id_, "1");
  c->time_to_live_ = toDurationMsg(5s);
  return c;
}

TEST(RequestValidationTest, GripperExpiryBoundaries) {
  const Clock::time_point now = Clock::now();
  EXPECT_FALSE(isExpired(toTimeMsg(now + 1ms), now));
  EXPECT_FALSE(isExpired(toTimeMsg(now), now));
  EXPECT_TRUE(isExpired(toTimeMsg(now - 1ms), now));
  EXPECT_TRUE(isExpired(msg::Time{0, 0}, now)) << "a command without expiry is never valid";
  Message<msg::GripperCommand> g;
  g->expiry_ = toTimeMsg(now + 1s);
  EXPECT_FALSE(isExpired(*g, now));
  EXPECT_TRUE(isExpired(*g, now + 2s));
}

TEST(RequestValidationTest, TimeToLiveBoundaries) {
  EXPECT_FALSE(checkTimeToLive(toDurationMsg(1ns)).has_value());
  EXPECT_FALSE(checkTimeToLive(toDurationMsg(120s)).has_value());
  const auto zero = checkTimeToLive(msg::Duration{0, 0});
  ASSERT_TRUE(zero.has_value());
  EXPECT_EQ(zero->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  EXPECT_EQ(zero->reason, "request has no time-to-live");
  const auto negative = checkTimeToLive(toDurationMsg(-1500ms));
  ASSERT_TRUE(negative.has_value());
  EXPECT_EQ(negative->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  EXPECT_EQ(negative->reason, "request expired 1500 ms before it was sent");
  // On the wire a negative Duration is a negative sec with a positive nanosec: −0.25 s.
  const auto quarter = checkTimeToLive(msg::Duration{-1, 750'000'000});
  ASSERT_TRUE(quarter.has_value());
  EXPECT_EQ(quarter->reason, "request expired 250 ms before it was sent");
  EXPECT_TRUE(checkTimeToLive(toDurationMsg(-1ns)).has_value());
}

TEST(RequestValidationTest, ValidGraspRequestPasses) {
  EXPECT_FALSE(checkGraspRequest(*validRequest()).has_value());
}

TEST(RequestValidationTest, GraspRequestOutOfTimeToLiveIsRejectedWithReason) {
  auto r = validRequest();
  r->time_to_live_ = toDurationMsg(-1s);
  auto rej = checkGraspRequest(*r);
  ASSERT_TRUE(rej.has_value());
  EXPECT_EQ(rej->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  EXPECT_EQ(rej->reason, "request expired 1000 ms before it was sent");
  r->time_to_live_ = msg::Duration{0, 0};
  rej = checkGraspRequest(*r);
  ASSERT_TRUE(rej.has_value());
  EXPECT_EQ(rej->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  EXPECT_EQ(rej->reason, "request has no time-to-live");
}

TEST(RequestValidationTest, MalformedGraspRequestsAreRejected) {
  {
    auto r = validRequest();
    r->station_id_ = 0;
    const auto rej = checkGraspRequest(*r);
    ASSERT_TRUE(rej.has_value());
    EXPECT_EQ(rej->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
    EXPECT_NE(rej->reason.find("station id is 0"), std::string::npos) << rej->reason;
  }
  {
    auto r = validRequest();
    assignString(r->request_id_, "");
    EXPECT_EQ(checkGraspRequest(*r)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
    EXPECT_EQ(checkGraspRequest(*r)->reason, "request id is empty");
  }
  {
    auto r = validRequest();
    assignString(r->mask_.encoding_, "rgb8");
    EXPECT_NE(checkGraspRequest(*r)->reason.find("expected mono8"), std::string::npos);
  }
  {
    auto r = validRequest();
    r->mask_.step_ = 3;
    EXPECT_NE(checkGraspRequest(*r)->reason.find("step"), std::string::npos);
  }
  {
    auto r = validRequest();
    r->pixel_u_ = 4;
    EXPECT_NE(checkGraspRequest(*r)->reason.find("outside"), std::string::npos);
  }
  {
    auto r = validRequest();
    r->mask_.data_._buffer[6] = 0;
    EXPECT_EQ(checkGraspRequest(*r)->reason, "mask selects no pixel");
  }
}

TEST(RequestValidationTest, StopAndResumeNeedOnlyTheirAction) {
  Message<msg::Command> c;  // no station, no command id, no request id, no time-to-live
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;
  EXPECT_FALSE(checkCommand(*c).has_value());
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_;
  EXPECT_FALSE(checkCommand(*c).has_value());
  c->time_to_live_ = toDurationMsg(-10s);  // a STOP or RESUME never expires
  EXPECT_FALSE(checkCommand(*c).has_value());
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;
  EXPECT_FALSE(checkCommand(*c).has_value());
  // The same empty command as a CANCEL is refused: the difference is the action alone.
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_;
  EXPECT_TRUE(checkCommand(*c).has_value());
}

TEST(RequestValidationTest, ConfirmAndCancelNeedStationIdAndTimeToLive) {
  EXPECT_FALSE(checkCommand(*confirmCommand()).has_value());
  {
    auto c = confirmCommand();
    c->time_to_live_ = toDurationMsg(-1s);
    EXPECT_EQ(checkCommand(*c)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
    EXPECT_EQ(checkCommand(*c)->reason, "request expired 1000 ms before it was sent");
    c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_;
    EXPECT_EQ(checkCommand(*c)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
    c->time_to_live_ = msg::Duration{0, 0};
    EXPECT_EQ(checkCommand(*c)->reason, "request has no time-to-live");
  }
  {
    auto c = confirmCommand();
    c->station_id_ = 0;
    EXPECT_EQ(checkCommand(*c)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
    EXPECT_NE(checkCommand(*c)->reason.find("station id is 0"), std::string::npos);
  }
  {
    auto c = confirmCommand();
    assignString(c->request_id_, "");
    EXPECT_EQ(checkCommand(*c)->reason, "request id is empty");
  }
  {
    auto c = confirmCommand();
    c->action_ = 9;
    EXPECT_EQ(checkCommand(*c)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
    EXPECT_NE(checkCommand(*c)->reason.find("unknown command action 9"), std::string::npos);
  }
}

TEST(RequestValidationTest, PlaceRequestChecks) {
  Message<msg::PlaceRequest> p;
  p->station_id_ = kStation;
  assignString(p->request_id_, "2");
  p->time_to_live_ = toDurationMsg(1s);
  EXPECT_FALSE(checkPlaceRequest(*p).has_value());
  p->time_to_live_ = toDurationMsg(-2s);
  EXPECT_EQ(checkPlaceRequest(*p)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  EXPECT_EQ(checkPlaceRequest(*p)->reason, "request expired 2000 ms before it was sent");
  p->time_to_live_ = toDurationMsg(1s);
  p->station_id_ = 0;
  EXPECT_EQ(checkPlaceRequest(*p)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_);
  p->station_id_ = kStation;
  assignString(p->request_id_, "");
  EXPECT_EQ(checkPlaceRequest(*p)->reason, "request id is empty");
}

TEST(RequestValidationTest, RejectionPlan) {
  const auto now = Clock::now();
  auto plan = makeRejection("g7", pats_msgs_msg_dds__Plan_Constants_KIND_PLACE_,
                            Rejection{pats_msgs_msg_dds__Plan_Constants_REJECT_BUSY_, "busy"},
                            now, "base");
  EXPECT_EQ(viewString(plan->request_id_), "g7");
  EXPECT_FALSE(plan->accepted_);
  EXPECT_EQ(plan->kind_, 1);
  EXPECT_EQ(plan->reject_code_, 7);
  EXPECT_EQ(viewString(plan->reason_), "busy");
  EXPECT_EQ(viewString(plan->header_.frame_id_), "base");
  EXPECT_EQ(toTimePoint(plan->header_.stamp_),
            std::chrono::time_point_cast<Clock::duration>(now));
}

}  // namespace
}  // namespace pats::comms
