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

const Clock::time_point kT0 = Clock::time_point(std::chrono::seconds(1'765'000'000));

PendingPlan graspPlan(const std::string& id, Clock::time_point expiry) {
  PlannedGrasp g;
  g.start = Eigen::VectorXd::Zero(7);
  g.geometry.width = 0.04;
  return PendingPlan{id, PlanKind::kGrasp, expiry, g};
}

PendingPlan placePlan(const std::string& id, Clock::time_point expiry) {
  PlannedPlace p;
  p.start = Eigen::VectorXd::Zero(7);
  return PendingPlan{id, PlanKind::kPlace, expiry, p};
}

ArmState armAt(double q) {
  ArmState a;
  a.positions = Eigen::VectorXd::Constant(7, q);
  a.velocities = Eigen::VectorXd::Zero(7);
  return a;
}

// Admitted, planned and proposed: `plan` awaits confirmation.
void propose(Recorder& r, const PendingPlan& plan) {
  ASSERT_FALSE(r.lifecycle.admit(plan.id, plan.kind).has_value());
  r.lifecycle.proposed(plan, "ready");
}

// ... and confirmed: `plan` is being executed.
void runUpTo(Recorder& r, const PendingPlan& plan) {
  propose(r, plan);
  ASSERT_TRUE(r.lifecycle.confirm(plan.id, kT0, armAt(0.0)));
}

TEST(RequestLifecycle, AGraspFromAdmissionToHoldingThenAPlace) {
  Recorder r;
  ASSERT_FALSE(r.lifecycle.admit("1", PlanKind::kGrasp).has_value());
  EXPECT_EQ(r.last().state, ExecutorState::kPlanning);
  EXPECT_EQ(r.last().currentRequestId, "1");
  r.lifecycle.proposed(graspPlan("1", kT0 + 10s), "top grasp");
  EXPECT_EQ(r.last().state, ExecutorState::kAwaitingConfirmation);
  EXPECT_EQ(r.last().message, "top grasp");
  EXPECT_FALSE(r.lifecycle.hasConfirmed());

  ASSERT_TRUE(r.lifecycle.confirm("1", kT0 + 1s, armAt(0.04)));  // within the tolerance
  EXPECT_EQ(r.last().state, ExecutorState::kExecuting);
  EXPECT_EQ(r.last().phase, Phase::kApproaching);
  EXPECT_TRUE(r.lifecycle.executing());
  const auto job = r.lifecycle.takeConfirmed();
  ASSERT_TRUE(job.has_value());
  EXPECT_EQ(job->id, "1");
  EXPECT_FALSE(r.lifecycle.hasConfirmed());

  const auto busy = r.lifecycle.admit("2", PlanKind::kGrasp);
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

  const auto full = r.lifecycle.admit("3", PlanKind::kGrasp);
  ASSERT_TRUE(full.has_value());
  EXPECT_EQ(full->code, RejectCode::kBusy);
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
  const auto empty = r.lifecycle.admit("1", PlanKind::kPlace);
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(empty->code, RejectCode::kInvalid);
  EXPECT_TRUE(r.seen.empty());  // admission refused before any status change
}

TEST(RequestLifecycle, AnExpiredPlanIsRefusedAtConfirmAndDropped) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  EXPECT_FALSE(r.lifecycle.confirm("1", kT0 + 5s + 1ns, armAt(0.0)));
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
  EXPECT_EQ(r.last().lastRequestId, "1");
  EXPECT_EQ(r.last().state, ExecutorState::kIdle);
  EXPECT_EQ(r.last().message, "confirm refused: the plan for request 1 has expired; nothing was done");
  EXPECT_FALSE(r.lifecycle.confirm("1", kT0, armAt(0.0)));
  EXPECT_EQ(r.last().message,
            "confirm refused: there is no plan for request 1 (unknown, superseded, cancelled or already executed)");
  EXPECT_FALSE(r.lifecycle.executing());
}

TEST(RequestLifecycle, AConfirmIsRefusedWhenTheArmMovedOrIsUnknown) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  EXPECT_FALSE(r.lifecycle.confirm("1", kT0, armAt(kTolerance + 0.01)));
  EXPECT_EQ(r.last().message, "confirm refused: the arm has moved since the plan was made; ask for a new plan");
  propose(r, graspPlan("2", kT0 + 5s));
  EXPECT_FALSE(r.lifecycle.confirm("2", kT0, std::nullopt));
  EXPECT_EQ(r.last().lastRequestId, "2");
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
}

TEST(RequestLifecycle, AConfirmWhileExecutingLeavesTheRunningRequestAlone) {
  Recorder r;
  runUpTo(r, graspPlan("1", kT0 + 10s));
  EXPECT_FALSE(r.lifecycle.confirm("1", kT0, armAt(0.0)));
  EXPECT_EQ(r.last().message, "request 1 is already being executed");
  EXPECT_FALSE(r.lifecycle.confirm("7", kT0, armAt(0.0)));
  EXPECT_EQ(r.last().state, ExecutorState::kExecuting);
  EXPECT_EQ(r.last().currentRequestId, "1");
  EXPECT_EQ(r.last().lastRequestId, "7");
  EXPECT_EQ(r.last().message, "confirm refused: the arm is executing request 1");
}

TEST(RequestLifecycle, OnlyANewPlanSupersedesAPlanAwaitingConfirmation) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  // Request 2 is planned meanwhile, and rejected: plan 1 is still there to confirm.
  ASSERT_FALSE(r.lifecycle.admit("2", PlanKind::kGrasp).has_value());
  EXPECT_EQ(r.last().state, ExecutorState::kPlanning);
  r.lifecycle.planningRejected("2", Rejection{RejectCode::kExpired, "request expired"});
  EXPECT_EQ(r.last().lastRequestId, "2");
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
  // Request 3 gets a plan: that one replaces plan 1.
  ASSERT_FALSE(r.lifecycle.admit("3", PlanKind::kGrasp).has_value());
  r.lifecycle.proposed(graspPlan("3", kT0 + 5s), "ready");
  ASSERT_GE(r.seen.size(), 2U);
  const StatusValue& superseded = r.seen[r.seen.size() - 2];
  EXPECT_EQ(superseded.lastRequestId, "1");
  EXPECT_EQ(superseded.lastResult, Result::kCancelled);
  EXPECT_EQ(superseded.message, "superseded by request 3");
  EXPECT_FALSE(r.lifecycle.confirm("1", kT0, armAt(0.0)));
  EXPECT_TRUE(r.lifecycle.confirm("3", kT0, armAt(0.0)));
}

TEST(RequestLifecycle, APlanConfirmedWhileTheNextIsPlannedMakesTheNextBusy) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  ASSERT_FALSE(r.lifecycle.admit("2", PlanKind::kGrasp).has_value());
  EXPECT_TRUE(r.lifecycle.confirm("1", kT0, armAt(0.0)));  // still confirmable while 2 is planned
  const auto busy = r.lifecycle.checkAfterPlanning("2", kT0 + 5s, kT0);
  ASSERT_TRUE(busy.has_value());
  EXPECT_EQ(busy->code, RejectCode::kBusy);
  EXPECT_EQ(busy->reason, "the arm started executing request 1 while this one was planned");
}

TEST(RequestLifecycle, CancelDropsAPlanAbortsPlanningOrAsksForTheExecutionToStop) {
  Recorder r;
  ASSERT_FALSE(r.lifecycle.admit("1", PlanKind::kGrasp).has_value());
  EXPECT_FALSE(r.lifecycle.checkAfterPlanning("1", kT0 + 5s, kT0).has_value());
  EXPECT_EQ(r.lifecycle.cancel("1"), CancelEffect::kNone);
  const auto aborted = r.lifecycle.checkAfterPlanning("1", kT0 + 5s, kT0);
  ASSERT_TRUE(aborted.has_value());
  EXPECT_EQ(aborted->code, RejectCode::kInvalid);
  EXPECT_EQ(aborted->reason, "cancelled or stopped by the operator while planning");
  r.lifecycle.planningRejected("1", *aborted);
  EXPECT_EQ(r.last().state, ExecutorState::kIdle);
  EXPECT_EQ(r.last().lastResult, Result::kRejected);

  propose(r, graspPlan("2", kT0 + 5s));
  EXPECT_EQ(r.lifecycle.cancel("2"), CancelEffect::kNone);
  EXPECT_EQ(r.last().lastResult, Result::kCancelled);
  EXPECT_EQ(r.last().message, "cancelled by the operator");

  runUpTo(r, graspPlan("3", kT0 + 5s));
  EXPECT_EQ(r.lifecycle.cancel("3"), CancelEffect::kAbortExecution);
  EXPECT_EQ(r.lifecycle.cancel("99"), CancelEffect::kNone);
  EXPECT_EQ(r.last().message, "cancel refused: there is no request 99 to cancel");
  EXPECT_EQ(r.last().currentRequestId, "3");
}

TEST(RequestLifecycle, StopDropsThePlanMarksPlanningAndEndsAnIdleExecutorStopped) {
  Recorder r;
  propose(r, graspPlan("1", kT0 + 5s));
  r.lifecycle.stop("", false);
  EXPECT_EQ(r.last().state, ExecutorState::kStopped);
  EXPECT_EQ(r.last().lastRequestId, "1");
  EXPECT_EQ(r.last().message, "stopped by the operator; the plan was dropped");
  EXPECT_FALSE(r.lifecycle.confirm("1", kT0, armAt(0.0)));

  r.lifecycle.stop("7", std::nullopt);
  EXPECT_EQ(r.last().state, ExecutorState::kStopped);
  EXPECT_EQ(r.last().lastRequestId, "7");
  EXPECT_EQ(r.last().lastResult, Result::kStopped);

  ASSERT_FALSE(r.lifecycle.admit("2", PlanKind::kGrasp).has_value());
  r.lifecycle.stop("2", std::nullopt);
  EXPECT_TRUE(r.lifecycle.checkAfterPlanning("2", kT0 + 5s, kT0).has_value());

  // During an execution the execution itself reports STOPPED.
  runUpTo(r, graspPlan("3", kT0 + 5s));
  const std::size_t before = r.seen.size();
  r.lifecycle.stop("3", true);
  EXPECT_EQ(r.seen.size(), before);
  EXPECT_TRUE(r.lifecycle.executing());
}

TEST(RequestLifecycle, AfterAFailureTheHandHoldsWhatTheGripperSays) {
  Recorder r;
  runUpTo(r, graspPlan("1", kT0 + 5s));
  r.lifecycle.executionEnded(*r.lifecycle.takeConfirmed(), ExecutionFailure{Result::kStopped, "stopped"}, true);
  EXPECT_EQ(r.last().state, ExecutorState::kStopped);
  EXPECT_EQ(r.last().phase, Phase::kStopped);
  EXPECT_NE(r.lifecycle.held(), nullptr);  // it closed on the object before the stop
  runUpTo(r, placePlan("2", kT0 + 5s));
  r.lifecycle.executionEnded(*r.lifecycle.takeConfirmed(), ExecutionFailure{Result::kFailed, "slipped"}, false);
  EXPECT_EQ(r.last().phase, Phase::kFailed);
  EXPECT_EQ(r.lifecycle.held(), nullptr);
}

TEST(RequestLifecycle, ARejectionOfARequestNotBeingPlannedLeavesTheStatusAlone) {
  Recorder r;
  runUpTo(r, graspPlan("1", kT0 + 5s));
  r.lifecycle.planningRejected("5", Rejection{RejectCode::kBusy, "busy"});
  EXPECT_EQ(r.last().state, ExecutorState::kExecuting);
  EXPECT_EQ(r.last().currentRequestId, "1");
  EXPECT_EQ(r.last().lastRequestId, "5");
  EXPECT_EQ(r.last().lastResult, Result::kRejected);
  r.lifecycle.refused(Command{"6", CommandAction::kConfirm, Rejection{RejectCode::kExpired, "request expired 3 ms ago"}});
  EXPECT_EQ(r.last().message, "confirm refused: request expired 3 ms ago");
  r.lifecycle.executionError("1", "execution failed: boom", false);
  EXPECT_EQ(r.last().lastResult, Result::kFailed);
  EXPECT_FALSE(r.lifecycle.executing());
}

}  // namespace
}  // namespace pats::executor
