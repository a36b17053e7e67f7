#include "pats/session/robot_link.hpp"

namespace pats::session {

const char* toString(RequestKind kind) {
  switch (kind) {
    case RequestKind::kGrasp:
      return "grasp";
    case RequestKind::kPlace:
      return "place";
  }
  return "unknown";
}

const char* toString(GraspType type) {
  switch (type) {
    case GraspType::kUnknown:
      return "unknown";
    case GraspType::kTop:
      return "top";
    case GraspType::kSide:
      return "side";
  }
  return "unknown";
}

const char* toString(Phase phase) {
  switch (phase) {
    case Phase::kIdle:
      return "idle";
    case Phase::kPlanning:
      return "planning";
    case Phase::kApproaching:
      return "approaching";
    case Phase::kGrasping:
      return "grasping";
    case Phase::kLifting:
      return "lifting";
    case Phase::kHolding:
      return "holding";
    case Phase::kPlacing:
      return "placing";
    case Phase::kReleasing:
      return "releasing";
    case Phase::kRetreating:
      return "retreating";
    case Phase::kDone:
      return "done";
    case Phase::kStopped:
      return "stopped";
    case Phase::kFailed:
      return "failed";
  }
  return "unknown";
}

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSucceeded:
      return "succeeded";
    case Outcome::kFailed:
      return "failed";
    case Outcome::kCancelled:
      return "cancelled";
    case Outcome::kStopped:
      return "stopped";
    case Outcome::kRejected:
      return "rejected";
  }
  return "unknown";
}

const char* toString(Latch latch) {
  switch (latch) {
    case Latch::kNone:
      return "none";
    case Latch::kStop:
      return "stop";
    case Latch::kStationLost:
      return "station lost";
    case Latch::kFault:
      return "fault";
  }
  return "unknown";
}

}  // namespace pats::session
