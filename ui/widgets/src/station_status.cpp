#include "pats/ui/station_status.hpp"

namespace pats::ui {

using session::Phase;
using session::WorkflowState;

bool confirmOffered(WorkflowState state) {
  return state == WorkflowState::kGraspProposalShown || state == WorkflowState::kPlaceProposalShown;
}

LinkCondition linkCondition(const LinkHealth& health, std::optional<double> cameraAgeSeconds) {
  if (!health.executorAlive)
    return health.everConnected ? LinkCondition::kLinkLost : LinkCondition::kConnecting;
  for (const TopicHealthView& t : health.topics)
    if (t.name == "camera") return t.stale ? LinkCondition::kCameraStale : LinkCondition::kLive;
  if (cameraAgeSeconds && *cameraAgeSeconds > kStaleImageSeconds)
    return LinkCondition::kCameraStale;
  return LinkCondition::kLive;
}

StationStatus stationStatus(WorkflowState state,
                            const std::optional<session::RobotStatus>& robotStatus,
                            const LinkHealth& health, std::optional<double> cameraAgeSeconds,
                            const session::HoldNotice& hold) {
  using session::Hold;
  StationStatus s;
  s.link = linkCondition(health, cameraAgeSeconds);
  s.hold = hold;
  s.confirmOffered = confirmOffered(state) && hold.hold != Hold::kStopUnacknowledged &&
                     hold.hold != Hold::kLatched;
  if (hold.hold == Hold::kStopUnacknowledged) {
    s.activity = StationActivity::kStopUnacknowledged;
    return s;
  }
  if (s.link == LinkCondition::kConnecting) {
    s.activity = StationActivity::kConnecting;
    return s;
  }
  if (s.link == LinkCondition::kLinkLost) {
    s.activity = StationActivity::kLinkLost;
    return s;
  }
  // The workflow decides: the executor keeps reporting "planning" while its proposal is shown.
  switch (state) {
    case WorkflowState::kLive:
    case WorkflowState::kSelecting:
    case WorkflowState::kGraspPointChosen:
      s.activity = StationActivity::kReady;
      break;
    case WorkflowState::kAwaitingGraspProposal:
    case WorkflowState::kAwaitingPlaceProposal:
      s.activity = StationActivity::kPlanning;
      break;
    case WorkflowState::kGraspProposalShown:
    case WorkflowState::kPlaceProposalShown:
      s.activity = StationActivity::kAwaitingConfirmation;
      break;
    case WorkflowState::kGraspRejected:
    case WorkflowState::kPlaceRejected:
      s.activity = StationActivity::kRejected;
      break;
    case WorkflowState::kExecuting:
    case WorkflowState::kPlacing: {
      const Phase phase = robotStatus ? robotStatus->phase : Phase::kIdle;
      s.activity = phase == Phase::kHolding   ? StationActivity::kHolding
                   : phase == Phase::kDone    ? StationActivity::kDone
                   : phase == Phase::kFailed  ? StationActivity::kFailed
                   : phase == Phase::kStopped ? StationActivity::kStopped
                                              : StationActivity::kMoving;
      // Confirmed, the executor not yet started on it: its motion is being planned.
      s.phase = phase == Phase::kIdle ? Phase::kPlanning : phase;
      break;
    }
    case WorkflowState::kHolding:
    case WorkflowState::kPlacePointChosen:
      s.activity = StationActivity::kHolding;
      break;
    case WorkflowState::kDone:
      s.activity = StationActivity::kDone;
      break;
    case WorkflowState::kFailed:
      s.activity = StationActivity::kFailed;
      break;
    case WorkflowState::kStopped:
      s.activity = StationActivity::kStopped;
      break;
  }
  if (hold.hold == Hold::kLatched) {
    s.activity = StationActivity::kLatched;
  } else if (hold.hold == Hold::kBusyForAnotherStation &&
             (s.activity == StationActivity::kReady || s.activity == StationActivity::kPlanning ||
              s.activity == StationActivity::kHolding)) {
    s.activity = StationActivity::kBusyForAnotherStation;
  }
  return s;
}

}  // namespace pats::ui
