// RequestLifecycle on its own: no threads, no port, times passed in; every decision is read back
// from the status it reports.
#include "pats/executor/request_lifecycle.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

namespace pats::executor {
namespace {

using namespace std::chrono_literals;

constexpr double kTolerance = 0.05;  // rad

struct Recorder {
  std::vector<StatusValue> seen;
  StatusBoard board{[this](const StatusValue& v) { seen.push_back(v); }};
  RequestLifecycle lifecycle{board, kTolerance};
  const StatusValue& last() const { return seen.back(); }
};

constexpr StationId kStation = 0x51;
constexpr StationId kOtherStation = 0x52;

RequestRef ref(std::string id, StationId station = kStation) { return RequestRef{station, std::move(id)}; }

Command cmd(CommandAction action, std::string id, StationId station = kStation, std::uint64_t command_id = 1) {
  Command c;
  c.station = station;
  c.commandId = command_id;
  c.requestId = std::move(id);
  c.action = action;
  return c;
}

const Clock::time_point kT0 = Clock::time_point(std::chrono::seconds(1'765'000'000));

PendingPlan graspPlan(const std::string& id, Clock::time_point expiry) {
  PlannedGrasp g;
  g.start = Eigen::VectorXd::Zero(7);
  g.geometry.width = 0.04;
  return PendingPlan{ref(id), PlanKind::kGrasp, expiry, g};
}

PendingPlan placePlan(const std::string& id, Clock::time_point expiry) {
  PlannedPlace p;
  p.start = Eigen::VectorXd::Zero(7);
  return PendingPlan{ref(id), PlanKind::kPlace, expiry, p};
}

ArmState armAt(double q) {
  ArmState a;
  a.positions = Eigen::VectorXd::Constant(7, q);
  a.velocities = Eigen::VectorXd::Zero(7);
  return a;
}

// Admitted, planned and proposed: `plan` awaits confirmation.
void propose(Recorder& r, const PendingPlan& plan) {
  ASSERT_FALSE(r.lifecycle.admit(plan.request, plan.kind).has_value());
  r.lifecycle.proposed(plan, "ready");
}

// ... and confirmed: `plan` is being executed.
void runUpTo(Recorder& r, const PendingPlan& plan) {
  propose(r, plan);
  ASSERT_TRUE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, plan.request.id), kT0, armAt(0.0), true));
}

TEST(RequestLifecycle, AGraspFromAdmissionToHoldingThenAPlace) {
  Recorder r;
  ASSERT_FALSE(r.lifecycle.admit(ref("1"), PlanKind::kGrasp).has_value());
  EXPECT_EQ(r.last().state, ExecutorState::kPlanning);
  EXPECT_EQ(r.last().currentRequestId, "1");
  r.lifecycle.proposed(graspPlan("1", kT0 + 10s), "top grasp");
  EXPECT_EQ(r.last().state, ExecutorState::kAwaitingConfirmation);
  EXPECT_EQ(r.last().message, "top grasp");
  EXPECT_FALSE(r.lifecycle.hasConfirmed());

  ASSERT_TRUE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0 + 1s, armAt(0.04), true));  // within the tolerance
  EXPECT_EQ(r.last().state, ExecutorState::kExecuting);
  EXPECT_EQ(r.last().phase, Phase::kApproaching);
  EXPECT_TRUE(r.lifecycle.executing());
  const auto job = r.lifecycle.takeConfirmed();
  ASSERT_TRUE(job.has_value());
  EXPECT_EQ(job->request.id, "1");
  EXPECT_FALSE(r.lifecycle.hasConfirmed());

  const auto busy = r.lifecycle.admit(ref("2"), PlanKind::kGrasp);
  ASSERT_TRUE(busy.has_value());
  EXPECT_EQ(busy->code, RejectCode::kBusy);
  EXPECT_EQ(busy->reason, "the arm is executing request 1; wait until it is done (or stop it)");

  r.lifecycle.executionEnded(*job, std::nullopt, true);
  EXPECT_FALSE(r.lifecycle.executing());
  EXPECT_EQ(r.last().state, ExecutorState::kIdle);
  EXPECT_EQ(r.last().phase, Phase::kHolding);
  EXPECT_EQ(r.last().lastResult, Result::kSucceeded);
  EXPECT_TRUE(r.last().holding);
  ASSERT_NE(r.lifecycle.held(), nullptr);
  EXPECT_DOUBLE_EQ(r.lifecycle.held()->geometry.width, 0.04);

  const auto full = r.lifecycle.admit(ref("3"), PlanKind::kGrasp);
  ASSERT_TRUE(full.has_value());
  EXPECT_EQ(full->code, RejectCode::kHandFull);
  EXPECT_EQ(full->reason, "the hand already holds an object: place it first");

  runUpTo(r, placePlan("4", kT0 + 10s));
  EXPECT_EQ(r.last().phase, Phase::kPlacing);
  r.lifecycle.executionEnded(*r.lifecycle.takeConfirmed(), std::nullopt, false);
  EXPECT_EQ(r.last().phase, Phase::kDone);
  EXPECT_FALSE(r.last().holding);
  EXPECT_EQ(r.lifecycle.held(), nullptr);
}

TEST(RequestLifecycle, APlaceNeedsSomethingInTheHand) {
  Recorder r;
  const auto empty = r.lifecycle.admit(ref("1"), PlanKind::kPlace);
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(empty->code, RejectCode::kHandEmpty);
  EXPECT_TRUE(r.seen.empty());  // admission refused before any status change
}

TEST(RequestLifecycle, AnExpiredPlanIsRefusedAtConfirmAndDropped) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0 + 5s + 1ns, armAt(0.0), true));
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
  EXPECT_EQ(r.last().lastRequestId, "1");
  EXPECT_EQ(r.last().state, ExecutorState::kIdle);
  EXPECT_EQ(r.last().message, "confirm refused: the plan for request 1 has expired; nothing was done");
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), true));
  EXPECT_EQ(r.last().message,
            "confirm refused: there is no plan for request 1 (unknown, superseded, cancelled or already executed)");
  EXPECT_FALSE(r.lifecycle.executing());
}

TEST(RequestLifecycle, AConfirmIsRefusedWhenTheArmMovedOrIsUnknown) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(kTolerance + 0.01), true));
  EXPECT_EQ(r.last().message, "confirm refused: the arm has moved since the plan was made; ask for a new plan");
  propose(r, graspPlan("2", kT0 + 5s));
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "2"), kT0, std::nullopt, true));
  EXPECT_EQ(r.last().lastRequestId, "2");
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
}

TEST(RequestLifecycle, AConfirmWhileExecutingLeavesTheRunningRequestAlone) {
  Recorder r;
  runUpTo(r, graspPlan("1", kT0 + 10s));
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), true));
  EXPECT_EQ(r.last().message, "request 1 is already being executed");
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "7"), kT0, armAt(0.0), true));
  EXPECT_EQ(r.last().state, ExecutorState::kExecuting);
  EXPECT_EQ(r.last().currentRequestId, "1");
  EXPECT_EQ(r.last().lastRequestId, "7");
  EXPECT_EQ(r.last().message, "confirm refused: the arm is executing request 1");
}

TEST(RequestLifecycle, OnlyANewPlanSupersedesAPlanAwaitingConfirmation) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  // Request 2 is planned meanwhile, and rejected: plan 1 is still there to confirm.
  ASSERT_FALSE(r.lifecycle.admit(ref("2"), PlanKind::kGrasp).has_value());
  EXPECT_EQ(r.last().state, ExecutorState::kPlanning);
  r.lifecycle.planningRejected(ref("2"), Rejection{RejectCode::kExpired, "request expired"});
  EXPECT_EQ(r.last().lastRequestId, "2");
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
  // Request 3 gets a plan: that one replaces plan 1.
  ASSERT_FALSE(r.lifecycle.admit(ref("3"), PlanKind::kGrasp).has_value());
  r.lifecycle.proposed(graspPlan("3", kT0 + 5s), "ready");
  ASSERT_GE(r.seen.size(), 2U);
  const StatusValue& superseded = r.seen[r.seen.size() - 2];
  EXPECT_EQ(superseded.lastRequestId, "1");
  EXPECT_EQ(superseded.lastResult, Result::kCancelled);
  EXPECT_EQ(superseded.message, "superseded by request 3");
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), true));
  EXPECT_TRUE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "3"), kT0, armAt(0.0), true));
}

TEST(RequestLifecycle, APlanConfirmedWhileTheNextIsPlannedMakesTheNextBusy) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  ASSERT_FALSE(r.lifecycle.admit(ref("2"), PlanKind::kGrasp).has_value());
  EXPECT_TRUE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), true));  // still confirmable while 2 is planned
  const auto busy = r.lifecycle.checkAfterPlanning(ref("2"), kT0 + 5s, kT0);
  ASSERT_TRUE(busy.has_value());
  EXPECT_EQ(busy->code, RejectCode::kBusy);
  EXPECT_EQ(busy->reason, "the arm started executing request 1 while this one was planned");
}

TEST(RequestLifecycle, CancelDropsAPlanAbortsPlanningOrAsksForTheExecutionToStop) {
  Recorder r;
  ASSERT_FALSE(r.lifecycle.admit(ref("1"), PlanKind::kGrasp).has_value());
  EXPECT_FALSE(r.lifecycle.checkAfterPlanning(ref("1"), kT0 + 5s, kT0).has_value());
  EXPECT_EQ(r.lifecycle.cancel(cmd(CommandAction::kCancel, "1")), CancelEffect::kNone);
  const auto aborted = r.lifecycle.checkAfterPlanning(ref("1"), kT0 + 5s, kT0);
  ASSERT_TRUE(aborted.has_value());
  EXPECT_EQ(aborted->code, RejectCode::kInvalid);
  EXPECT_EQ(aborted->reason, "cancelled or stopped by the operator while planning");
  r.lifecycle.planningRejected(ref("1"), *aborted);
  EXPECT_EQ(r.last().state, ExecutorState::kIdle);
  EXPECT_EQ(r.last().lastResult, Result::kRejected);

  propose(r, graspPlan("2", kT0 + 5s));
  EXPECT_EQ(r.lifecycle.cancel(cmd(CommandAction::kCancel, "2")), CancelEffect::kNone);
  EXPECT_EQ(r.last().lastResult, Result::kCancelled);
  EXPECT_EQ(r.last().message, "cancelled by the operator");

  runUpTo(r, graspPlan("3", kT0 + 5s));
  EXPECT_EQ(r.lifecycle.cancel(cmd(CommandAction::kCancel, "3")), CancelEffect::kAbortExecution);
  EXPECT_EQ(r.lifecycle.cancel(cmd(CommandAction::kCancel, "99")), CancelEffect::kNone);
  EXPECT_EQ(r.last().message, "cancel refused: there is no request 99 to cancel");
  EXPECT_EQ(r.last().currentRequestId, "3");
}

TEST(RequestLifecycle, StopDropsThePlanMarksPlanningAndLatches) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  r.lifecycle.stop(cmd(CommandAction::kStop, ""), false);
  EXPECT_EQ(r.last().state, ExecutorState::kStopped);
  EXPECT_EQ(r.last().lastRequestId, "1");
  EXPECT_EQ(r.last().lastResult, Result::kStopped);
  EXPECT_EQ(r.last().message, "stopped by station 0000000000000051; press Resume to go on");
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), true));
  ASSERT_TRUE(r.lifecycle.resume(cmd(CommandAction::kResume, "")));

  // A STOP while planning: the planning is aborted, whatever it finds afterwards.
  ASSERT_FALSE(r.lifecycle.admit(ref("2"), PlanKind::kGrasp).has_value());
  r.lifecycle.stop(cmd(CommandAction::kStop, ""), std::nullopt);
  EXPECT_TRUE(r.lifecycle.checkAfterPlanning(ref("2"), kT0 + 5s, kT0).has_value());
  r.lifecycle.planningRejected(ref("2"), Rejection{RejectCode::kInvalid, "stopped while planning"});
  ASSERT_TRUE(r.lifecycle.resume(cmd(CommandAction::kResume, "")));

  // During an execution the execution itself reports STOPPED; the latch is reported at once.
  runUpTo(r, graspPlan("3", kT0 + 5s));
  r.lifecycle.stop(cmd(CommandAction::kStop, "", kStation, 9), true);
  EXPECT_TRUE(r.lifecycle.executing());
  EXPECT_EQ(r.last().latch, Latch::kStop);
  EXPECT_EQ(r.last().latchCommand, 9U);
  EXPECT_EQ(r.last().currentRequestId, "3");
}

TEST(RequestLifecycle, ARejectionOfARequestNotBeingPlannedLeavesTheStatusAlone) {
  Recorder r;
  runUpTo(r, graspPlan("1", kT0 + 5s));
  r.lifecycle.planningRejected(ref("5"), Rejection{RejectCode::kBusy, "busy"});
  EXPECT_EQ(r.last().state, ExecutorState::kExecuting);
  EXPECT_EQ(r.last().currentRequestId, "1");
  EXPECT_EQ(r.last().lastRequestId, "5");
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
  Command late = cmd(CommandAction::kConfirm, "6");
  late.invalid = Rejection{RejectCode::kExpired, "request expired 3 ms ago"};
  r.lifecycle.refused(late);
  EXPECT_EQ(r.last().message, "confirm refused: request expired 3 ms ago");
  r.lifecycle.executionError(ref("1"), "execution failed: boom", false);
  EXPECT_EQ(r.last().lastResult, Result::kFailed);
  EXPECT_FALSE(r.lifecycle.executing());
}

TEST(RequestLifecycle, AConfirmOrCancelFromAnotherStationIsRefusedAndThePlanStays) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 10s));
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1", kOtherStation), kT0, armAt(0.0), true));
  EXPECT_EQ(r.last().lastStation, kOtherStation);
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
  EXPECT_NE(r.last().message.find("belongs to station 0000000000000051"), std::string::npos) << r.last().message;
  r.lifecycle.cancel(cmd(CommandAction::kCancel, "1", kOtherStation));
  EXPECT_NE(r.last().message.find("cancel refused: request 1 belongs to station"), std::string::npos) << r.last().message;
  EXPECT_EQ(r.last().state, ExecutorState::kAwaitingConfirmation) << "the plan of station 0x51 is untouched";
  EXPECT_TRUE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), true));
  EXPECT_EQ(r.last().ownerStation, kStation);
}

TEST(RequestLifecycle, TwoStationsKeepAPlanEachWithTheSameRequestId) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 10s));
  PendingPlan other = graspPlan("1", kT0 + 10s);
  other.request.station = kOtherStation;
  ASSERT_FALSE(r.lifecycle.admit(other.request, PlanKind::kGrasp).has_value());
  r.lifecycle.proposed(other, "ready");
  EXPECT_NE(r.last().lastResult, Result::kCancelled) << "another station's plan supersedes nothing";
  EXPECT_TRUE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1", kOtherStation), kT0, armAt(0.0), true));
  const auto job = r.lifecycle.takeConfirmed();
  ASSERT_TRUE(job.has_value());
  EXPECT_EQ(job->request.station, kOtherStation);
}

TEST(RequestLifecycle, AStopLatchesUntilAResumeAndEchoesItsCommand) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 10s));
  r.lifecycle.stop(cmd(CommandAction::kStop, "", kOtherStation, 42), false);
  EXPECT_EQ(r.last().latch, Latch::kStop);
  EXPECT_EQ(r.last().latchStation, kOtherStation);
  EXPECT_EQ(r.last().latchCommand, 42U);
  EXPECT_EQ(r.last().state, ExecutorState::kStopped);
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), true))
      << "the plan was dropped by the STOP";
  const auto refused = r.lifecycle.admit(ref("2"), PlanKind::kGrasp);
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->code, RejectCode::kLatched);
  EXPECT_TRUE(r.lifecycle.resume(cmd(CommandAction::kResume, "")));
  EXPECT_EQ(r.last().latch, Latch::kNone);
  EXPECT_EQ(r.last().latchCommand, 0U);
  EXPECT_EQ(r.last().state, ExecutorState::kIdle);
  EXPECT_FALSE(r.lifecycle.resume(cmd(CommandAction::kResume, ""))) << "nothing to release";
  EXPECT_FALSE(r.lifecycle.admit(ref("3"), PlanKind::kGrasp).has_value());
}

TEST(RequestLifecycle, ALostStationLatchesAndKeepsTheHold) {
  Recorder r;
  runUpTo(r, graspPlan("1", kT0 + 10s));
  r.lifecycle.stationLost(kStation, "desk:42", true);
  EXPECT_EQ(r.last().latch, Latch::kStationLost);
  EXPECT_EQ(r.last().latchStation, kStation);
  EXPECT_NE(r.last().message.find("desk:42"), std::string::npos) << r.last().message;
  const auto job = r.lifecycle.takeConfirmed();
  r.lifecycle.executionEnded(*job, ExecutionFailure{Result::kStopped, "stopped: station lost"}, true);
  EXPECT_TRUE(r.last().holding);
  EXPECT_EQ(r.last().state, ExecutorState::kStopped) << "still latched";
  EXPECT_NE(r.lifecycle.held(), nullptr);
  const auto refused = r.lifecycle.admit(ref("2"), PlanKind::kPlace);
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->code, RejectCode::kLatched);
}

TEST(RequestLifecycle, AConfirmWithoutAHeartbeatIsRefused) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 10s));
  EXPECT_FALSE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), false));
  EXPECT_NE(r.last().message.find("no heartbeat"), std::string::npos) << r.last().message;
  EXPECT_TRUE(r.lifecycle.confirm(cmd(CommandAction::kConfirm, "1"), kT0, armAt(0.0), true))
      << "the plan stays confirmable once the station beats";
}

TEST(RequestLifecycle, ARecoveredHoldRefusesAGraspAndAdmitsAPlace) {
  Recorder r;
  r.lifecycle.recoverHeld(PlannedGrasp{}, "holding from before");
  EXPECT_TRUE(r.last().holding);
  const auto full = r.lifecycle.admit(ref("1"), PlanKind::kGrasp);
  ASSERT_TRUE(full.has_value());
  EXPECT_EQ(full->code, RejectCode::kHandFull);
  EXPECT_FALSE(r.lifecycle.admit(ref("2"), PlanKind::kPlace).has_value());
}

}  // namespace
}  // namespace pats::executor
