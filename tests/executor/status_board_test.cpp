#include "pats/executor/status_board.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/messages.hpp"

namespace pats::executor {
namespace {

namespace protocol = comms::protocol;

struct Recorder {
  std::vector<StatusValue> seen;
  StatusBoard board{[this](const StatusValue& v) { seen.push_back(v); }};
};

TEST(StatusBoard, AGraspGoesThroughThePhasesAndEndsHolding) {
  Recorder r;
  r.board.planning("1");
  EXPECT_EQ(r.seen.back().state, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_PLANNING_);
  EXPECT_EQ(r.seen.back().phase, protocol::kPlanningPhase);
  EXPECT_EQ(r.seen.back().currentRequestId, "1");
  r.board.proposed("1", "plan ready");
  EXPECT_EQ(r.seen.back().state, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_AWAITING_CONFIRMATION_);
  r.board.executing("1", protocol::kApproachingPhase, 0.1F);
  r.board.progress("1", 0.3F);
  r.board.progress("other", 0.9F);  // not current: ignored
  EXPECT_FLOAT_EQ(r.seen.back().progress, 0.3F);
  r.board.executing("1", protocol::kGraspingPhase, 0.5F);
  r.board.executing("1", protocol::kLiftingPhase, 0.8F);
  r.board.finished("1", pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_, "holding", true);
  const StatusValue& end = r.seen.back();
  EXPECT_EQ(end.state, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_IDLE_);
  EXPECT_EQ(end.phase, protocol::kHoldingPhase);
  EXPECT_TRUE(end.holding);
  EXPECT_FLOAT_EQ(end.progress, 1.0F);
  EXPECT_TRUE(end.currentRequestId.empty());
  EXPECT_EQ(end.lastRequestId, "1");
  EXPECT_EQ(end.lastResult, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_);
  std::vector<std::string> phases;
  for (const auto& v : r.seen) {
    if (phases.empty() || phases.back() != v.phase) phases.push_back(v.phase);
  }
  EXPECT_EQ(phases, (std::vector<std::string>{"planning", "approaching", "grasping", "lifting", "holding"}));
}

TEST(StatusBoard, StopFailureAndRejectionEndings) {
  Recorder r;
  r.board.executing("2", protocol::kPlacingPhase, 0.2F);
  r.board.finished("2", pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_STOPPED_, "stopped", true);
  EXPECT_EQ(r.seen.back().state, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_STOPPED_);
  EXPECT_EQ(r.seen.back().phase, protocol::kStoppedPhase);
  r.board.executing("3", protocol::kGraspingPhase, 0.5F);
  r.board.finished("3", pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_FAILED_, "nothing between the fingers", false);
  EXPECT_EQ(r.seen.back().phase, protocol::kFailedPhase);
  EXPECT_EQ(r.seen.back().state, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_IDLE_);
  EXPECT_EQ(r.seen.back().message, "nothing between the fingers");
  // A refused confirm for another id leaves a running request alone.
  r.board.executing("4", protocol::kLiftingPhase, 0.7F);
  r.board.rejected("99", "no plan for 99");
  EXPECT_EQ(r.seen.back().state, pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_EXECUTING_);
  EXPECT_EQ(r.seen.back().currentRequestId, "4");
  EXPECT_EQ(r.seen.back().lastRequestId, "99");
  EXPECT_EQ(r.seen.back().lastResult, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_REJECTED_);
  const std::size_t before = r.seen.size();
  r.board.republish();
  EXPECT_EQ(r.seen.size(), before + 1);
  EXPECT_EQ(r.seen.back().currentRequestId, "4");
}

}  // namespace
}  // namespace pats::executor
