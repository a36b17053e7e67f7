#include "pats/executor/request_lifecycle.hpp"

#include <utility>

namespace pats::executor {

namespace {

std::string latchedReason(Latch latch) {
  return latch == Latch::kStationLost
             ? "the robot is stopped: the station that confirmed the motion was lost; press Resume first"
             : "the robot is stopped; press Resume first";
}

}  // namespace

RequestLifecycle::RequestLifecycle(StatusBoard& board, double plan_start_tolerance)
    : board_(board), plan_start_tolerance_(plan_start_tolerance) {}

bool RequestLifecycle::holding() const { return board_.value().holding; }

std::optional<StationId> RequestLifecycle::otherOwner(const RequestRef& request) const {
  auto other = [&](const RequestRef& r) { return r.id == request.id && r.station != request.station; };
  if (other(executing_)) return executing_.station;
  if (other(planning_)) return planning_.station;
  for (const auto& [station, plan] : pending_) {
    if (other(plan.request)) return station;
  }
  return std::nullopt;
}

std::optional<Rejection> RequestLifecycle::admit(const RequestRef& request, PlanKind kind) {
  if (latch_ != Latch::kNone) return Rejection{RejectCode::kLatched, latchedReason(latch_)};
  if (!executing_.empty() || confirmed_) {
    const RequestRef& busy = executing_.empty() ? confirmed_->request : executing_;
    return Rejection{RejectCode::kBusy, "the arm is executing request " + busy.id +
                                            (busy.station == request.station ? "" : " of another station") +
                                            "; wait until it is done (or stop it)"};
  }
  if (kind == PlanKind::kGrasp && held_) {
    return Rejection{RejectCode::kHandFull, "the hand already holds an object: place it first"};
  }
  if (kind == PlanKind::kPlace && !held_) {
    return Rejection{RejectCode::kHandEmpty, "the hand holds nothing to place: grasp an object first"};
  }
  planning_ = request;
  planning_aborted_ = false;
  board_.planning(request);
  return std::nullopt;
}

std::optional<Rejection> RequestLifecycle::checkAfterPlanning(const RequestRef& request,
                                                              Clock::time_point expiry,
                                                              Clock::time_point now) const {
  if (auto expired = checkNotExpired(expiry, now)) return expired;
  if (planning_ == request && planning_aborted_) {
    return Rejection{RejectCode::kInvalid, "cancelled or stopped by the operator while planning"};
  }
  if (latch_ != Latch::kNone) return Rejection{RejectCode::kLatched, latchedReason(latch_)};
  if (!executing_.empty() || confirmed_) {
    const RequestRef& busy = executing_.empty() ? confirmed_->request : executing_;
    return Rejection{RejectCode::kBusy,
                     "the arm started executing request " + busy.id + " while this one was planned"};
  }
  return std::nullopt;
}

void RequestLifecycle::planningRejected(const RequestRef& request, const Rejection& why) {
  if (planning_ == request) {
    planning_ = {};
    planning_aborted_ = false;
    board_.finished(request, Result::kRejected, why.reason, holding());
  } else {
    board_.rejected(request, why.reason);  // never started planning: leave the status as it is
  }
}

void RequestLifecycle::proposed(PendingPlan plan, std::string_view summary) {
  const RequestRef request = plan.request;
  if (planning_ == request) planning_ = {};
  // Only a plan replaces a plan: a request that is rejected or expires leaves the one awaiting
  // confirmation alone. Plans of other stations stay.
  const auto previous = pending_.find(request.station);
  if (previous != pending_.end()) {
    board_.finished(previous->second.request, Result::kCancelled, "superseded by request " + request.id, holding());
    pending_.erase(previous);
  }
  pending_.emplace(request.station, std::move(plan));
  board_.proposed(request, summary);
}

void RequestLifecycle::recoverHeld(PlannedGrasp object, std::string_view message) {
  held_ = std::move(object);
  board_.setHolding(true);
  board_.note(message);
}

void RequestLifecycle::refused(const Command& command) {
  if (!command.invalid) return;
  board_.rejected(RequestRef{command.station, command.requestId},
                  (command.action == CommandAction::kConfirm ? "confirm refused: " : "command refused: ") +
                      command.invalid->reason);
}

bool RequestLifecycle::confirm(const Command& command, Clock::time_point now, const std::optional<ArmState>& arm,
                               bool station_alive) {
  const RequestRef request{command.station, command.requestId};
  if (const auto owner = otherOwner(request); owner && !pending_.count(command.station)) {
    board_.rejected(request, "confirm refused: request " + request.id + " belongs to station " +
                                 common::formatStationId(*owner));
    return false;
  }
  if (latch_ != Latch::kNone) {
    board_.rejected(request, "confirm refused: " + latchedReason(latch_));
    return false;
  }
  if (!executing_.empty() || confirmed_) {
    const RequestRef& busy = executing_.empty() ? confirmed_->request : executing_;
    if (busy == request) {
      board_.note("request " + request.id + " is already being executed");
    } else {
      board_.rejected(request, "confirm refused: the arm is executing request " + busy.id);
    }
    return false;
  }
  const auto it = pending_.find(command.station);
  if (it == pending_.end() || it->second.request != request) {
    board_.rejected(request, "confirm refused: there is no plan for request " + request.id +
                                 " (unknown, superseded, cancelled or already executed)");
    return false;
  }
  if (now > it->second.expiry) {
    board_.finished(request, Result::kRejected,
                    "confirm refused: the plan for request " + request.id + " has expired; nothing was done",
                    holding());
    pending_.erase(it);
    return false;
  }
  if (!station_alive) {
    // The deadman could not watch the motion: refuse rather than move unwatched.
    board_.rejected(request, "confirm refused: no heartbeat from this station (is its link or GUI stalled?)");
    return false;
  }
  const Eigen::VectorXd& start =
      std::visit([](const auto& p) -> const Eigen::VectorXd& { return p.start; }, it->second.plan);
  if (!arm || maxJointDistance(arm->positions, start) > plan_start_tolerance_) {
    board_.finished(request, Result::kRejected,
                    "confirm refused: the arm has moved since the plan was made; ask for a new plan", holding());
    pending_.erase(it);
    return false;
  }
  confirmed_ = std::move(it->second);
  pending_.erase(it);
  executing_ = request;
  board_.executing(request, confirmed_->kind == PlanKind::kGrasp ? Phase::kApproaching : Phase::kPlacing, 0.0F);
  return true;
}

CancelEffect RequestLifecycle::cancel(const Command& command) {
  const RequestRef request{command.station, command.requestId};
  const auto it = pending_.find(command.station);
  if (it != pending_.end() && it->second.request == request) {
    pending_.erase(it);
    board_.finished(request, Result::kCancelled, "cancelled by the operator", holding());
  } else if (executing_ == request) {
    return CancelEffect::kAbortExecution;
  } else if (planning_ == request) {
    planning_aborted_ = true;
  } else if (const auto owner = otherOwner(request)) {
    board_.rejected(request, "cancel refused: request " + request.id + " belongs to station " +
                                 common::formatStationId(*owner));
  } else {
    board_.rejected(request, "cancel refused: there is no request " + request.id + " to cancel");
  }
  return CancelEffect::kNone;
}

void RequestLifecycle::dropPending(Result result, const std::string& message, bool hand_holds) {
  for (const auto& [station, plan] : pending_) board_.finished(plan.request, result, message, hand_holds);
  pending_.clear();
}

void RequestLifecycle::latchWith(Latch latch, StationId station, std::uint64_t command, const std::string& message) {
  latch_ = latch;
  board_.latched(latch, station, command, message);
}

void RequestLifecycle::stop(const Command& command, std::optional<bool> grasped) {
  if (!planning_.empty()) planning_aborted_ = true;
  const bool hand_holds = grasped.value_or(holding());
  dropPending(Result::kStopped, "stopped by the operator; the plan was dropped", hand_holds);
  // An execution in progress reports STOPPED itself.
  latchWith(Latch::kStop, command.station, command.commandId,
            "stopped by station " + common::formatStationId(command.station) +
                (hand_holds ? "; the hand keeps its grip" : "") + "; press Resume to go on");
}

void RequestLifecycle::stationLost(StationId station, std::string_view station_name, std::optional<bool> grasped) {
  if (!planning_.empty()) planning_aborted_ = true;
  const bool hand_holds = grasped.value_or(holding());
  const std::string who = "station " + common::formatStationId(station) +
                          (station_name.empty() ? std::string() : " (" + std::string(station_name) + ")");
  dropPending(Result::kStopped, who + " was lost; the plan was dropped", hand_holds);
  latchWith(Latch::kStationLost, station, 0,
            "station lost: " + who + " sent no heartbeat; the arm was stopped" +
                (hand_holds ? ", the hand keeps its grip" : "") + "; press Resume to go on");
}

bool RequestLifecycle::resume(const Command& command) {
  if (latch_ == Latch::kNone) {
    board_.note("resume: the robot was not stopped");
    return false;
  }
  latch_ = Latch::kNone;
  board_.released("resumed by station " + common::formatStationId(command.station) +
                  "; nothing moves without a new Confirm");
  return true;
}

std::optional<PendingPlan> RequestLifecycle::takeConfirmed() {
  std::optional<PendingPlan> out = std::move(confirmed_);
  confirmed_.reset();
  return out;
}

void RequestLifecycle::executionEnded(const PendingPlan& job, const std::optional<ExecutionFailure>& failure,
                                      bool grasped) {
  executing_ = {};
  if (!failure) {
    if (job.kind == PlanKind::kGrasp) {
      held_ = std::get<PlannedGrasp>(job.plan);
      board_.finished(job.request, Result::kSucceeded, "holding the object; tap where to put it", true);
    } else {
      held_.reset();
      board_.finished(job.request, Result::kSucceeded, "object placed; the arm is back home", false);
    }
    return;
  }
  // After a failure the hand holds whatever the gripper says it holds.
  if (!grasped) {
    held_.reset();
  } else if (job.kind == PlanKind::kGrasp) {
    held_ = std::get<PlannedGrasp>(job.plan);
  }
  board_.finished(job.request, failure->result, failure->message, grasped);
}

void RequestLifecycle::executionError(const RequestRef& request, const std::string& message, bool grasped) {
  executing_ = {};
  board_.finished(request, Result::kFailed, message, grasped);
}

}  // namespace pats::executor
