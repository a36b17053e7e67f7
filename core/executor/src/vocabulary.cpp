#include "pats/executor/vocabulary.hpp"

namespace pats::executor {

const char* toString(PlanKind kind) { return kind == PlanKind::kGrasp ? "grasp" : "place"; }

const char* toString(ApproachType type) { return type == ApproachType::kTop ? "top" : "side"; }

const char* toString(RejectCode code) {
  switch (code) {
    case RejectCode::kNone: return "none";
    case RejectCode::kExpired: return "expired";
    case RejectCode::kUnknownRequest: return "unknown request";
    case RejectCode::kNoSnapshot: return "no snapshot";
    case RejectCode::kInvalid: return "invalid";
    case RejectCode::kNoGrasp: return "no grasp";
    case RejectCode::kNoPath: return "no path";
    case RejectCode::kBusy: return "busy";
    case RejectCode::kQueueFull: return "queue full";
    case RejectCode::kWrongStation: return "wrong station";
    case RejectCode::kLatched: return "latched";
    case RejectCode::kStaleState: return "stale state";
    case RejectCode::kHandFull: return "hand full";
    case RejectCode::kHandEmpty: return "hand empty";
  }
  return "?";
}

const char* toString(ExecutorState state) {
  switch (state) {
    case ExecutorState::kIdle: return "idle";
    case ExecutorState::kPlanning: return "planning";
    case ExecutorState::kAwaitingConfirmation: return "awaiting confirmation";
    case ExecutorState::kExecuting: return "executing";
    case ExecutorState::kStopped: return "stopped";
    case ExecutorState::kError: return "error";
  }
  return "?";
}

const char* toString(Result result) {
  switch (result) {
    case Result::kNone: return "none";
    case Result::kSucceeded: return "succeeded";
    case Result::kFailed: return "failed";
    case Result::kRejected: return "rejected";
    case Result::kCancelled: return "cancelled";
    case Result::kStopped: return "stopped";
  }
  return "?";
}

const char* toString(Phase phase) {
  switch (phase) {
    case Phase::kNone: return "";
    case Phase::kPlanning: return "planning";
    case Phase::kApproaching: return "approaching";
    case Phase::kGrasping: return "grasping";
    case Phase::kLifting: return "lifting";
    case Phase::kHolding: return "holding";
    case Phase::kPlacing: return "placing";
    case Phase::kReleasing: return "releasing";
    case Phase::kRetreating: return "retreating";
    case Phase::kDone: return "done";
    case Phase::kStopped: return "stopped";
    case Phase::kFailed: return "failed";
  }
  return "?";
}

const char* toString(CommandAction action) {
  switch (action) {
    case CommandAction::kConfirm: return "confirm";
    case CommandAction::kCancel: return "cancel";
    case CommandAction::kStop: return "stop";
    case CommandAction::kResume: return "resume";
  }
  return "?";
}

std::string describe(const RequestRef& request) {
  return request.id + " (station " + common::formatStationId(request.station) + ")";
}

const char* toString(Latch latch) {
  switch (latch) {
    case Latch::kNone: return "none";
    case Latch::kStop: return "stop";
    case Latch::kStationLost: return "station lost";
    case Latch::kFault: return "fault";
  }
  return "?";
}

}  // namespace pats::executor
