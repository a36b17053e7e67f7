#include "pats/executor/status_board.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pats::executor {
namespace {

constexpr StationId kStation = 0x51;
RequestRef ref(std::string id) { return RequestRef{kStation, std::move(id)}; }

struct Recorder {
  std::vector<StatusValue> seen;
  StatusBoard board{[this](const StatusValue& v) { seen.push_back(v); }};
};

TEST(StatusBoard, AGraspGoesThroughThePhasesAndEndsHolding) {
  Recorder r;
  r.board.planning(ref("1"));
  EXPECT_EQ(r.seen.back().state, ExecutorState::kPlanning);
  EXPECT_EQ(r.seen.back().phase, Phase::kPlanning);
  EXPECT_EQ(r.seen.back().currentRequestId, "1");
  r.board.proposed(ref("1"), "plan ready");
  EXPECT_EQ(r.seen.back().state, ExecutorState::kAwaitingConfirmation);
  r.board.executing(ref("1"), Phase::kApproaching, 0.1F);
  r.board.progress(ref("1"), 0.3F);
  r.board.progress(ref("other"), 0.9F);  // not current: ignored
  EXPECT_FLOAT_EQ(r.seen.back().progress, 0.3F);
  r.board.executing(ref("1"), Phase::kGrasping, 0.5F);
  r.board.executing(ref("1"), Phase::kLifting, 0.8F);
  r.board.finished(ref("1"), Result::kSucceeded, "holding", true);
  const StatusValue& end = r.seen.back();
  EXPECT_EQ(end.state, ExecutorState::kIdle);
  EXPECT_EQ(end.phase, Phase::kHolding);
  EXPECT_TRUE(end.holding);
  EXPECT_FLOAT_EQ(end.progress, 1.0F);
  EXPECT_TRUE(end.currentRequestId.empty());
  EXPECT_EQ(end.lastRequestId, "1");
  EXPECT_EQ(end.lastResult, Result::kSucceeded);
  std::vector<std::string> phases;
  for (const auto& v : r.seen) {
    if (phases.empty() || phases.back() != toString(v.phase)) phases.push_back(toString(v.phase));
  }
  EXPECT_EQ(phases, (std::vector<std::string>{"planning", "approaching", "grasping", "lifting", "holding"}));
}

TEST(StatusBoard, StopFailureAndRejectionEndings) {
  Recorder r;
  r.board.executing(ref("2"), Phase::kPlacing, 0.2F);
  r.board.finished(ref("2"), Result::kStopped, "stopped", true);
  EXPECT_EQ(r.seen.back().state, ExecutorState::kStopped);
  EXPECT_EQ(r.seen.back().phase, Phase::kStopped);
  r.board.executing(ref("3"), Phase::kGrasping, 0.5F);
  r.board.finished(ref("3"), Result::kFailed, "nothing between the fingers", false);
  EXPECT_EQ(r.seen.back().phase, Phase::kFailed);
  EXPECT_EQ(r.seen.back().state, ExecutorState::kIdle);
  EXPECT_EQ(r.seen.back().message, "nothing between the fingers");
  // A refused confirm for another id leaves a running request alone.
  r.board.executing(ref("4"), Phase::kLifting, 0.7F);
  r.board.rejected(ref("99"), "no plan for 99");
  EXPECT_EQ(r.seen.back().state, ExecutorState::kExecuting);
  EXPECT_EQ(r.seen.back().currentRequestId, "4");
  EXPECT_EQ(r.seen.back().lastRequestId, "99");
  EXPECT_EQ(r.seen.back().lastResult, Result::kRejected);
  const std::size_t before = r.seen.size();
  r.board.republish();
  EXPECT_EQ(r.seen.size(), before + 1);
  EXPECT_EQ(r.seen.back().currentRequestId, "4");
}

}  // namespace
}  // namespace pats::executor
