#include "pats/executor/request_lifecycle.hpp"

#include <utility>

namespace pats::executor {

RequestLifecycle::RequestLifecycle(StatusBoard& board, double plan_start_tolerance)
    : board_(board), plan_start_tolerance_(plan_start_tolerance) {}

bool RequestLifecycle::holding() const { return board_.value().holding; }

std::optional<Rejection> RequestLifecycle::admit(const std::string& id, PlanKind kind) {
  if (!executing_id_.empty() || confirmed_) {
    return Rejection{RejectCode::kBusy, "the arm is executing request " +
                                            (executing_id_.empty() ? confirmed_->id : executing_id_) +
                                            "; wait until it is done (or stop it)"};
  }
  if (kind == PlanKind::kGrasp && held_) {
    return Rejection{RejectCode::kBusy, "the hand already holds an object: place it first"};
  }
  if (kind == PlanKind::kPlace && !held_) {
    return Rejection{RejectCode::kInvalid, "the hand holds nothing to place: grasp an object first"};
  }
  planning_id_ = id;
  planning_aborted_ = false;
  board_.planning(id);
  return std::nullopt;
}

std::optional<Rejection> RequestLifecycle::checkAfterPlanning(const std::string& id,
                                                              Clock::time_point expiry,
                                                              Clock::time_point now) const {
  if (auto expired = checkNotExpired(expiry, now)) return expired;
  if (planning_id_ == id && planning_aborted_) {
    return Rejection{RejectCode::kInvalid, "cancelled or stopped by the operator while planning"};
  }
  if (!executing_id_.empty() || confirmed_) {
    return Rejection{RejectCode::kBusy, "the arm started executing request " +
                                            (executing_id_.empty() ? confirmed_->id : executing_id_) +
                                            " while this one was planned"};
  }
  return std::nullopt;
}

void RequestLifecycle::planningRejected(const std::string& id, const Rejection& why) {
  if (planning_id_ == id) {
    planning_id_.clear();
    planning_aborted_ = false;
    board_.finished(id, Result::kRejected, why.reason, holding());
  } else {
    board_.rejected(id, why.reason);  // never started planning: leave the status as it is
  }
}

void RequestLifecycle::proposed(PendingPlan plan, std::string_view summary) {
  const std::string id = plan.id;
  planning_id_.clear();
  // Only a plan replaces a plan: a request that is rejected or expires leaves the one awaiting
  // confirmation alone.
  if (pending_) {
    board_.finished(pending_->id, Result::kCancelled, "superseded by request " + id, holding());
  }
  pending_ = std::move(plan);
  board_.proposed(id, summary);
}

void RequestLifecycle::refused(const Command& command) {
  if (!command.invalid) return;
  board_.rejected(command.requestId,
                  (command.action == CommandAction::kConfirm ? "confirm refused: " : "command refused: ") +
                      command.invalid->reason);
}

bool RequestLifecycle::confirm(const std::string& id, Clock::time_point now,
                               const std::optional<ArmState>& arm) {
  if (!executing_id_.empty() || confirmed_) {
    const std::string& busy = executing_id_.empty() ? confirmed_->id : executing_id_;
    if (busy == id) {
      board_.note("request " + id + " is already being executed");
    } else {
      board_.rejected(id, "confirm refused: the arm is executing request " + busy);
    }
    return false;
  }
  if (!pending_ || pending_->id != id) {
    board_.rejected(id, "confirm refused: there is no plan for request " + id +
                            " (unknown, superseded, cancelled or already executed)");
    return false;
  }
  if (now > pending_->expiry) {
    board_.finished(id, Result::kRejected,
                    "confirm refused: the plan for request " + id + " has expired; nothing was done",
                    holding());
    pending_.reset();
    return false;
  }
  const Eigen::VectorXd& start =
      std::visit([](const auto& p) -> const Eigen::VectorXd& { return p.start; }, pending_->plan);
  if (!arm || maxJointDistance(arm->positions, start) > plan_start_tolerance_) {
    board_.finished(id, Result::kRejected,
                    "confirm refused: the arm has moved since the plan was made; ask for a new plan",
                    holding());
    pending_.reset();
    return false;
  }
  confirmed_ = std::move(pending_);
  pending_.reset();
  executing_id_ = id;
  board_.executing(id, confirmed_->kind == PlanKind::kGrasp ? Phase::kApproaching : Phase::kPlacing, 0.0F);
  return true;
}

CancelEffect RequestLifecycle::cancel(const std::string& id) {
  if (pending_ && pending_->id == id) {
    pending_.reset();
    board_.finished(id, Result::kCancelled, "cancelled by the operator", holding());
  } else if (executing_id_ == id) {
    return CancelEffect::kAbortExecution;
  } else if (planning_id_ == id) {
    planning_aborted_ = true;
  } else {
    board_.rejected(id, "cancel refused: there is no request " + id + " to cancel");
  }
  return CancelEffect::kNone;
}

void RequestLifecycle::stop(const std::string& id, std::optional<bool> grasped) {
  if (!planning_id_.empty()) planning_aborted_ = true;
  const bool hand_holds = grasped.value_or(holding());
  if (pending_) {
    board_.finished(pending_->id, Result::kStopped, "stopped by the operator; the plan was dropped", hand_holds);
    pending_.reset();
  } else if (executing_id_.empty() && !confirmed_) {
    board_.finished(id, Result::kStopped, "stopped by the operator", hand_holds);
  }
  // An execution in progress reports STOPPED itself.
}

std::optional<PendingPlan> RequestLifecycle::takeConfirmed() {
  std::optional<PendingPlan> out = std::move(confirmed_);
  confirmed_.reset();
  return out;
}

void RequestLifecycle::executionEnded(const PendingPlan& job, const std::optional<ExecutionFailure>& failure,
                                      bool grasped) {
  executing_id_.clear();
  if (!failure) {
    if (job.kind == PlanKind::kGrasp) {
      held_ = std::get<PlannedGrasp>(job.plan);
      board_.finished(job.id, Result::kSucceeded, "holding the object; tap where to put it", true);
    } else {
      held_.reset();
      board_.finished(job.id, Result::kSucceeded, "object placed; the arm is back home", false);
    }
    return;
  }
  // After a failure the hand holds whatever the gripper says it holds.
  if (!grasped) {
    held_.reset();
  } else if (job.kind == PlanKind::kGrasp) {
    held_ = std::get<PlannedGrasp>(job.plan);
  }
  board_.finished(job.id, failure->result, failure->message, grasped);
}

void RequestLifecycle::executionError(const std::string& id, const std::string& message, bool grasped) {
  executing_id_.clear();
  board_.finished(id, Result::kFailed, message, grasped);
}

}  // namespace pats::executor
