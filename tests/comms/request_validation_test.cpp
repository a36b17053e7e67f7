#include <gtest/gtest.h>

#include "pats/comms/request_validation.hpp"

namespace pats::comms {
namespace {

using namespace std::chrono_literals;

Message<msg::GraspRequest> validRequest(Clock::time_point now) {
  Message<msg::GraspRequest> r;
  assignString(r->request_id_, "g1");
  r->expiry_ = toTimeMsg(now + 5s);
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

TEST(RequestValidationTest, ExpiryBoundaries) {
  const Clock::time_point now = Clock::now();
  EXPECT_FALSE(isExpired(toTimeMsg(now + 1ms), now));
  EXPECT_FALSE(isExpired(toTimeMsg(now), now));
  EXPECT_TRUE(isExpired(toTimeMsg(now - 1ms), now));
  EXPECT_TRUE(isExpired(msg::Time{0, 0}, now)) << "a request without expiry is never valid";
}

TEST(RequestValidationTest, ValidGraspRequestPasses) {
  const auto now = Clock::now();
  auto r = validRequest(now);
  EXPECT_FALSE(isExpired(*r, now));
  EXPECT_FALSE(checkGraspRequest(*r, now).has_value());
}

TEST(RequestValidationTest, ExpiredGraspRequestIsRejectedWithReason) {
  const auto now = Clock::now();
  auto r = validRequest(now);
  EXPECT_TRUE(isExpired(*r, now + 6s));
  const auto rej = checkGraspRequest(*r, now + 6s);
  ASSERT_TRUE(rej.has_value());
  EXPECT_EQ(rej->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  EXPECT_NE(rej->reason.find("expired 1000 ms ago"), std::string::npos) << rej->reason;
}

TEST(RequestValidationTest, MalformedGraspRequestsAreRejected) {
  const auto now = Clock::now();
  {
    auto r = validRequest(now);
    assignString(r->request_id_, "");
    EXPECT_EQ(checkGraspRequest(*r, now)->reason, "request id is empty");
  }
  {
    auto r = validRequest(now);
    assignString(r->mask_.encoding_, "rgb8");
    EXPECT_NE(checkGraspRequest(*r, now)->reason.find("expected mono8"), std::string::npos);
  }
  {
    auto r = validRequest(now);
    r->mask_.step_ = 3;
    EXPECT_NE(checkGraspRequest(*r, now)->reason.find("step"), std::string::npos);
  }
  {
    auto r = validRequest(now);
    r->pixel_u_ = 4;
    EXPECT_NE(checkGraspRequest(*r, now)->reason.find("outside"), std::string::npos);
  }
  {
    auto r = validRequest(now);
    r->mask_.data_._buffer[6] = 0;
    EXPECT_EQ(checkGraspRequest(*r, now)->reason, "mask selects no pixel");
  }
}

TEST(RequestValidationTest, StopNeverExpiresConfirmDoes) {
  const auto now = Clock::now();
  Message<msg::Command> c;
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;
  EXPECT_FALSE(isExpired(*c, now));
  EXPECT_FALSE(checkCommand(*c, now).has_value());
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
  assignString(c->request_id_, "g1");
  c->expiry_ = toTimeMsg(now - 1s);
  EXPECT_TRUE(isExpired(*c, now));
  EXPECT_EQ(checkCommand(*c, now)->code, pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_);
  c->action_ = 9;
  EXPECT_NE(checkCommand(*c, now)->reason.find("unknown command action 9"), std::string::npos);
}

TEST(RequestValidationTest, PlaceAndGripperExpiry) {
  const auto now = Clock::now();
  Message<msg::PlaceRequest> p;
  assignString(p->request_id_, "p1");
  p->expiry_ = toTimeMsg(now + 1s);
  EXPECT_FALSE(checkPlaceRequest(*p, now).has_value());
  EXPECT_TRUE(checkPlaceRequest(*p, now + 2s).has_value());
  Message<msg::GripperCommand> g;
  g->expiry_ = toTimeMsg(now + 1s);
  EXPECT_FALSE(isExpired(*g, now));
  EXPECT_TRUE(isExpired(*g, now + 2s));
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
