#pragma once
/// \file
/// \brief What the station is doing and how far it can trust what it shows, derived once from
/// the workflow and the link health (Qt-free): the status strip's state chip, the scene view's
/// badge, greying and hint, and the Confirm action all read these instead of re-deriving them.

#include <optional>

#include "pats/session/robot_link.hpp"
#include "pats/session/workflow.hpp"
#include "pats/ui/view_model.hpp"

namespace pats::ui {

/// A live camera frame older than this (robot clock) is stale: greyed, badge "STALE".
inline constexpr double kStaleImageSeconds = 1.0;

/// How far the shown data can be trusted.
enum class LinkCondition {
  kConnecting,   ///< the executor never answered yet
  kLive,         ///< executor alive, camera fresh
  kCameraStale,  ///< executor alive, but no recent camera frame
  kLinkLost,     ///< the executor was alive and fell silent
};

/// The one thing the state chip says.
enum class StationActivity {
  kConnecting,
  kLinkLost,
  kReady,                 ///< nothing asked of the robot (live view, selecting)
  kPlanning,              ///< a grasp / place request is awaiting its proposal
  kAwaitingConfirmation,  ///< a feasible proposal is shown: Confirm is offered
  kRejected,
  kMoving,  ///< executing or placing; StationStatus::phase says which phase
  kHolding,
  kDone,
  kFailed,
  kStopped,
  /// STOP pressed here and not acknowledged by the robot yet (red, above everything else).
  kStopUnacknowledged,
  /// The robot is latched (a STOP, a lost station, a fault): Resume releases it.
  kLatched,
  /// The robot plans or executes another station's request (this station's asks wait).
  kBusyForAnotherStation,
};

struct StationStatus {
  LinkCondition link = LinkCondition::kConnecting;
  StationActivity activity = StationActivity::kConnecting;
  /// The executor's phase while kMoving (kPlanning before the arm moves).
  session::Phase phase = session::Phase::kIdle;
  /// A proposal is shown and may be confirmed now (not while a STOP is unacknowledged or the
  /// robot is latched).
  bool confirmOffered = false;
  /// The workflow's hold (Workflow::hold()), shown as it is: the status strip's message row and
  /// the phase strip's banner read its text.
  session::HoldNotice hold;
};

/// True in the states where a shown proposal can be confirmed.
bool confirmOffered(session::WorkflowState state);

/// `cameraAgeSeconds`: age of the newest live frame (nullopt: none yet). The camera counts as
/// stale when LinkHealth has a topic named "camera" marked stale, or (without one) when the
/// frame is older than kStaleImageSeconds.
LinkCondition linkCondition(const LinkHealth& health, std::optional<double> cameraAgeSeconds);

/// The station's status from the workflow state, the executor's last status, the link and the
/// workflow's hold. An unacknowledged STOP outranks the link's condition (it is what the
/// operator must know first); a latch outranks the workflow state; another station's work
/// shows while this station has nothing moving.
StationStatus stationStatus(session::WorkflowState state,
                            const std::optional<session::RobotStatus>& robotStatus,
                            const LinkHealth& health, std::optional<double> cameraAgeSeconds,
                            const session::HoldNotice& hold = {});

}  // namespace pats::ui
