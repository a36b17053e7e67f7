// The session workflow's scenarios (after tests/session/workflow_test.cpp) run against both the
// in-memory FakeRobotLink and the DdsRobotLink over loopback with a scripted robot on a second
// participant: the same assertions hold whichever transport carries the conversation.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "hand_built_tree.hpp"
#include "pats/session/workflow.hpp"
#include "robot_side.hpp"

namespace pats::comms {
namespace {

using session::GraspType;
using session::Outcome;
using session::Phase;
using session::Proposal;
using session::RequestId;
using session::RequestKind;
using session::RobotResult;
using session::RobotStatus;
using session::TimeNs;
using WS = session::WorkflowState;

constexpr TimeNs kStart = 1'000'000'000'000;
constexpr TimeNs kSnapshotStamp = 999'000'000'000;
constexpr TimeNs kLiveStamp = 1'000'500'000'000;
constexpr TimeNs kTtl = 2'000'000'000;

enum class Transport { kFake, kDds };

/// Each DDS case gets its own domain (CTest runs the cases in parallel).
struct Case {
  Transport transport;
  dds_domainid_t domain;
};

Proposal proposalFor(RequestId id, RequestKind kind, bool feasible, std::string reason = {}) {
  Proposal p;
  p.requestId = id;
  p.kind = kind;
  p.feasible = feasible;
  p.reason = std::move(reason);
  if (feasible) {
    p.graspType = kind == RequestKind::kGrasp ? GraspType::kSide : GraspType::kTop;
    p.gripperWidth = 0.05;
    p.pose.position = {0.4, -0.1, 0.25};
    p.pose.orientation = {0, 0.7071067811865476, 0, 0.7071067811865476};
    p.approach = {1, 0, 0};
    p.approachLength = 0.1;
  }
  return p;
}

class WorkflowOverLinkTest : public ::testing::Test {
 protected:
  void start(Case c) {
    if (c.transport == Transport::kFake) {
      robot = std::make_unique<testing::FakeRobotSide>();
    } else {
      robot = std::make_unique<testing::DdsRobotSide>(c.domain);
    }
    session::WorkflowOptions o;
    o.requestTimeToLive = kTtl;
    wf = std::make_unique<session::Workflow>(robot->link(), clock, o);
  }

  bool logged(const std::string& text) const {
    return std::any_of(wf->log().begin(), wf->log().end(), [&](const session::LogEntry& e) {
      return e.text.find(text) != std::string::npos;
    });
  }

  /// Lets everything sent arrive, then lets the workflow take it.
  void settle() {
    robot->sync();
    wf->update();
  }
  testing::Received received() {
    robot->sync();
    return robot->received();
  }
  RequestId lastGrasp() { return received().grasps.back().id; }
  RequestId lastPlace() { return received().places.back().id; }

  void status(RequestId id, Phase phase, double progress, bool holding = false) {
    robot->report(RobotStatus{id, phase, progress, holding, toString(phase), 0});
  }

  /// The happy path up to `target` (a subset of workflow_test.cpp's driveTo).
  void driveTo(WS target) {
    ASSERT_TRUE(wf->beginSelection(snap, 0, 0));
    ASSERT_TRUE(wf->chooseGraspPoint(1, 1));
    ASSERT_TRUE(wf->requestGrasp());
    if (target == WS::kAwaitingGraspProposal) return;
    const RequestId grasp = lastGrasp();
    robot->propose(proposalFor(grasp, RequestKind::kGrasp, true));
    settle();
    ASSERT_EQ(wf->state(), WS::kGraspProposalShown);
    if (target == WS::kGraspProposalShown) return;
    ASSERT_TRUE(wf->confirm());
    ASSERT_EQ(wf->state(), WS::kExecuting);
    if (target == WS::kExecuting) return;
    robot->finish(RobotResult{grasp, RequestKind::kGrasp, Outcome::kSucceeded, true, "holding"});
    settle();
    ASSERT_EQ(wf->state(), WS::kHolding);
    if (target == WS::kHolding) return;
    ASSERT_TRUE(wf->choosePlacePoint(6, 3, kLiveStamp));
    ASSERT_TRUE(wf->requestPlace());
    if (target == WS::kAwaitingPlaceProposal) return;
    robot->propose(proposalFor(lastPlace(), RequestKind::kPlace, true));
    settle();
    ASSERT_EQ(wf->state(), WS::kPlaceProposalShown);
    ASSERT_TRUE(wf->confirm());
    ASSERT_EQ(wf->state(), WS::kPlacing);
  }

  session::testing::ManualClock clock{kStart};
  std::unique_ptr<testing::RobotSide> robot;
  std::unique_ptr<session::Workflow> wf;
  std::shared_ptr<const session::Snapshot> snap = session::testing::smallSnapshot(kSnapshotStamp);
};

class WorkflowOverLink : public WorkflowOverLinkTest, public ::testing::WithParamInterface<Transport> {
 protected:
  /// `domain` is this test's own DDS domain.
  void startWith(dds_domainid_t domain) { start({GetParam(), domain}); }
};

TEST_P(WorkflowOverLink, GraspHoldPlaceDone) {
  startWith(60);
  ASSERT_TRUE(wf->beginSelection(snap, 0, 0));
  ASSERT_TRUE(wf->chooseGraspPoint(1, 1));
  ASSERT_TRUE(wf->requestGrasp());
  const testing::Received sent = received();
  ASSERT_EQ(sent.grasps.size(), 1u);
  const session::GraspRequest& g = sent.grasps[0];
  EXPECT_EQ(g.id, wf->currentRequest());
  EXPECT_EQ(g.id, 1U) << "request ids are a plain per-station sequence";
  EXPECT_EQ(g.snapshotStamp, kSnapshotStamp);
  EXPECT_EQ(g.expiry, kStart + kTtl);
  EXPECT_EQ(g.pixel, cv::Point(1, 1));
  EXPECT_TRUE(session::testing::sameMask(
      g.mask, session::testing::rectMask({8, 4}, {cv::Rect(0, 0, 4, 2)})));

  const Proposal offered = proposalFor(g.id, RequestKind::kGrasp, true);
  robot->propose(offered);
  settle();
  ASSERT_EQ(wf->state(), WS::kGraspProposalShown);
  ASSERT_TRUE(wf->proposal().has_value());
  const Proposal& shown = *wf->proposal();
  EXPECT_TRUE(shown.feasible);
  EXPECT_EQ(shown.graspType, GraspType::kSide);
  EXPECT_DOUBLE_EQ(shown.gripperWidth, 0.05);
  EXPECT_EQ(shown.pose.position, offered.pose.position);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(shown.pose.orientation[i], offered.pose.orientation[i], 1e-12);
  EXPECT_EQ(shown.approach, offered.approach);
  EXPECT_DOUBLE_EQ(shown.approachLength, 0.1);
  EXPECT_GE(shown.planningTime, 0.0);

  ASSERT_TRUE(wf->confirm());
  EXPECT_EQ(received().confirms, std::vector<RequestId>{g.id});
  for (const Phase phase : {Phase::kApproaching, Phase::kGrasping, Phase::kLifting}) {
    status(g.id, phase, 0.5);
    settle();
    ASSERT_TRUE(wf->taskStatus().has_value());
    EXPECT_EQ(wf->taskStatus()->phase, phase);
    EXPECT_DOUBLE_EQ(wf->taskStatus()->progress, 0.5);
    EXPECT_EQ(wf->state(), WS::kExecuting);
  }
  robot->finish(RobotResult{g.id, RequestKind::kGrasp, Outcome::kSucceeded, true, "holding"});
  settle();
  ASSERT_EQ(wf->state(), WS::kHolding);
  EXPECT_EQ(wf->graspRequest(), g.id);

  ASSERT_TRUE(wf->choosePlacePoint(6, 3, kLiveStamp));
  ASSERT_TRUE(wf->requestPlace());
  const testing::Received afterPlace = received();
  ASSERT_EQ(afterPlace.places.size(), 1u);
  const session::PlaceRequest& p = afterPlace.places[0];
  EXPECT_NE(p.id, g.id);
  EXPECT_EQ(p.graspId, g.id);
  EXPECT_EQ(p.snapshotStamp, kLiveStamp);
  EXPECT_EQ(p.pixel, cv::Point(6, 3));
  robot->propose(proposalFor(p.id, RequestKind::kPlace, true));
  settle();
  ASSERT_EQ(wf->state(), WS::kPlaceProposalShown);
  ASSERT_TRUE(wf->confirm());
  for (const Phase phase : {Phase::kPlacing, Phase::kReleasing, Phase::kRetreating}) {
    status(p.id, phase, 1.0, phase == Phase::kPlacing);
    settle();
    EXPECT_EQ(wf->taskStatus()->phase, phase);
  }
  robot->finish(RobotResult{p.id, RequestKind::kPlace, Outcome::kSucceeded, false, "placed"});
  settle();
  EXPECT_EQ(wf->state(), WS::kDone);
  EXPECT_EQ(received().confirms, (std::vector<RequestId>{g.id, p.id}));
  EXPECT_TRUE(received().cancels.empty());
  ASSERT_TRUE(wf->dismiss());
  EXPECT_EQ(wf->state(), WS::kLive);
}

TEST_P(WorkflowOverLink, RejectionCarriesTheReason) {
  startWith(61);
  driveTo(WS::kAwaitingGraspProposal);
  robot->propose(proposalFor(lastGrasp(), RequestKind::kGrasp, false, "no reachable grasp"));
  settle();
  EXPECT_EQ(wf->state(), WS::kGraspRejected);
  EXPECT_EQ(wf->reason(), "no reachable grasp");
  ASSERT_TRUE(wf->proposal().has_value());
  EXPECT_FALSE(wf->proposal()->feasible);
  EXPECT_FALSE(wf->confirm().ok);
  // Another grasp point goes out as a new request.
  ASSERT_TRUE(wf->chooseGraspPoint(2, 0));
  ASSERT_TRUE(wf->requestGrasp());
  EXPECT_EQ(received().grasps.size(), 2u);
  EXPECT_EQ(received().grasps.back().pixel, cv::Point(2, 0));
}

TEST_P(WorkflowOverLink, StopDuringExecutionPreemptsAndLateAnswersAreStale) {
  startWith(62);
  driveTo(WS::kExecuting);
  const RequestId grasp = lastGrasp();
  ASSERT_TRUE(wf->stop());
  EXPECT_EQ(wf->state(), WS::kStopped);
  EXPECT_EQ(received().stops, 1);
  robot->finish(RobotResult{grasp, RequestKind::kGrasp, Outcome::kStopped, false, "stopped"});
  settle();
  EXPECT_EQ(wf->state(), WS::kStopped);
  EXPECT_TRUE(logged("ignored result for request " + std::to_string(grasp)));
}

TEST_P(WorkflowOverLink, RobotReportedStop) {
  startWith(63);
  driveTo(WS::kExecuting);
  robot->finish(
      RobotResult{lastGrasp(), RequestKind::kGrasp, Outcome::kStopped, false, "emergency stop"});
  settle();
  EXPECT_EQ(wf->state(), WS::kStopped);
  EXPECT_EQ(wf->reason(), "grasp stopped: emergency stop");
}

TEST_P(WorkflowOverLink, ProposalAfterExpiryIsIgnoredAndTheRequestCancelled) {
  startWith(64);
  driveTo(WS::kAwaitingGraspProposal);
  const RequestId id = lastGrasp();
  clock.advance(kTtl + 1'000'000);
  robot->propose(proposalFor(id, RequestKind::kGrasp, true));
  settle();
  EXPECT_EQ(wf->state(), WS::kGraspRejected);
  EXPECT_FALSE(wf->proposal().has_value());
  EXPECT_TRUE(logged("it arrived after expiry"));
  EXPECT_EQ(received().cancels, std::vector<RequestId>{id});
  EXPECT_TRUE(received().confirms.empty());
}

TEST_P(WorkflowOverLink, StaleAndOtherRequestsAnswersAreIgnored) {
  startWith(65);
  driveTo(WS::kGraspProposalShown);
  const RequestId first = lastGrasp();
  ASSERT_TRUE(wf->republish());  // the first request is cancelled, a second one sent
  const RequestId second = lastGrasp();
  ASSERT_NE(second, first);
  EXPECT_EQ(received().cancels, std::vector<RequestId>{first});
  robot->propose(proposalFor(first, RequestKind::kGrasp, true));
  robot->propose(proposalFor(second + 1, RequestKind::kGrasp, true));
  status(second + 9, Phase::kLifting, 0.9, true);
  settle();
  EXPECT_EQ(wf->state(), WS::kAwaitingGraspProposal);
  EXPECT_TRUE(logged("ignored proposal for request " + std::to_string(first)));
  EXPECT_TRUE(logged("ignored proposal for request " + std::to_string(second + 1)));
  EXPECT_TRUE(logged("ignored status for request " + std::to_string(second + 9)));
  EXPECT_FALSE(wf->taskStatus().has_value());
  robot->propose(proposalFor(second, RequestKind::kGrasp, true));
  settle();
  EXPECT_EQ(wf->state(), WS::kGraspProposalShown);
  EXPECT_TRUE(wf->confirm());
}

TEST_P(WorkflowOverLink, CancelDuringExecutionLetsTheRobotDecide) {
  startWith(66);
  driveTo(WS::kExecuting);
  const RequestId id = lastGrasp();
  ASSERT_TRUE(wf->cancel());
  EXPECT_EQ(received().cancels, std::vector<RequestId>{id});
  EXPECT_EQ(wf->state(), WS::kExecuting);
  robot->finish(RobotResult{id, RequestKind::kGrasp, Outcome::kCancelled, false, "retreated"});
  settle();
  EXPECT_EQ(wf->state(), WS::kFailed);
  EXPECT_EQ(wf->reason(), "grasp cancelled: retreated");
}

TEST_P(WorkflowOverLink, FailedPlaceStillHoldingReturnsToHolding) {
  startWith(67);
  driveTo(WS::kPlacing);
  robot->finish(
      RobotResult{lastPlace(), RequestKind::kPlace, Outcome::kFailed, true, "target occupied"});
  settle();
  EXPECT_EQ(wf->state(), WS::kHolding);
  EXPECT_EQ(wf->reason(), "place failed: target occupied");
  ASSERT_TRUE(wf->choosePlacePoint(5, 2, kLiveStamp + 1));
  ASSERT_TRUE(wf->requestPlace());
  EXPECT_EQ(received().places.back().graspId, received().grasps.back().id);
}

TEST_P(WorkflowOverLink, WakeupTellsWhenToUpdate) {
  startWith(68);
  int wakeups = 0;
  std::mutex m;
  robot->link().setWakeup([&] {
    std::lock_guard lock(m);
    ++wakeups;
  });
  driveTo(WS::kGraspProposalShown);
  robot->link().setWakeup({});  // waits for a call in progress
  std::lock_guard lock(m);
  EXPECT_GE(wakeups, 1);
}

INSTANTIATE_TEST_SUITE_P(Transports, WorkflowOverLink,
                         ::testing::Values(Transport::kFake, Transport::kDds),
                         [](const ::testing::TestParamInfo<Transport>& param) {
                           return param.param == Transport::kFake ? "FakeLink" : "DdsLink";
                         });

}  // namespace
}  // namespace pats::comms
