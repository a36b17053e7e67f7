#pragma once
/// \file
/// \brief The executor's own words for what it is asked and what it answers: plan kinds,
/// approach types, reject codes, states, results, phases, commands and gripper modes, and the
/// Rejection that carries a reason to the operator. Transport-neutral: the DDS adapter
/// (pats::comms_executor) maps them to and from the pats_msgs constants.
///
/// Times are wall-clock (Clock = std::chrono::system_clock): request expiries and cloud stamps
/// are set on another machine. Poses are in the robot's `base` frame (kBaseFrame).

#include <chrono>
#include <string>
#include <string_view>

#include "pats/common/station_id.hpp"

namespace pats::executor {

using Clock = std::chrono::system_clock;
using common::StationId;

/// The robot base frame: every pose, trajectory and preview the executor sends is in it.
inline constexpr std::string_view kBaseFrame = "base";
/// The camera frame a cloud is looked up under when its own frame has no known pose.
inline constexpr std::string_view kCameraOpticalFrame = "camera_color_optical_frame";

enum class PlanKind { kGrasp, kPlace };
const char* toString(PlanKind kind);

/// How the hand comes in: down along −z of `base` (top) or horizontally (side).
enum class ApproachType { kTop, kSide };
const char* toString(ApproachType type);

/// Why a request gets no plan.
enum class RejectCode {
  kNone,
  kExpired,         ///< the request's expiry had passed when it was examined
  kUnknownRequest,  ///< no such request id
  kNoSnapshot,      ///< no cloud (or camera pose) for the snapshot
  kInvalid,         ///< malformed request: empty id, bad mask, pixel outside the image, ...
  kNoGrasp,         ///< no feasible grasp / place pose for the selection
  kNoPath,          ///< motion planning failed
  kBusy,            ///< the arm is executing another request
  kQueueFull,       ///< admission: as many requests wait as the executor takes
  kWrongStation,    ///< the request belongs to another station
  kLatched,         ///< stopped (a STOP or a lost station): Resume first
  kStaleState,      ///< the newest joint state is too old to plan from
  kHandFull,        ///< a grasp while the hand holds an object
  kHandEmpty,       ///< a place with nothing in the hand
};
const char* toString(RejectCode code);

/// \brief A request as the robot names it: the station that sent it and the station's own id
/// for it (a per-station sequence). Two stations' "1" are two requests.
struct RequestRef {
  StationId station = common::kNoStation;
  std::string id;
  bool empty() const { return id.empty(); }
  friend bool operator==(const RequestRef&, const RequestRef&) = default;
};
/// "3 (station 00000000007e5700)": for messages and logs.
std::string describe(const RequestRef& request);

/// \brief A refusal: its code and a sentence for the operator.
struct Rejection {
  RejectCode code = RejectCode::kInvalid;
  std::string reason;
};

enum class ExecutorState { kIdle, kPlanning, kAwaitingConfirmation, kExecuting, kStopped, kError };
const char* toString(ExecutorState state);

/// How the last request ended.
enum class Result { kNone, kSucceeded, kFailed, kRejected, kCancelled, kStopped };
const char* toString(Result result);

/// What the arm is doing for the current request. A grasp runs planning → approaching →
/// grasping → lifting → holding; a place runs planning → placing → releasing → retreating →
/// done; stopped and failed end a request early; kNone when idle.
enum class Phase {
  kNone,
  kPlanning,
  kApproaching,
  kGrasping,
  kLifting,
  kHolding,
  kPlacing,
  kReleasing,
  kRetreating,
  kDone,
  kStopped,
  kFailed,
};
/// Lower-case name ("approaching"); empty for kNone.
const char* toString(Phase phase);

enum class CommandAction { kConfirm, kCancel, kStop, kResume };

/// Why the executor refuses motion until a Resume (none, a STOP, the confirming station lost
/// during a motion, a fault of its own).
enum class Latch { kNone, kStop, kStationLost, kFault };
const char* toString(Latch latch);
const char* toString(CommandAction action);

enum class GripperMode {
  kMove,   ///< move the fingers to a width at a speed
  kGrasp,  ///< close until contact, then hold with a force
  kStop,   ///< stop the fingers where they are
};

/// The gripper's answer to its last command.
enum class GripperResult { kNone, kSucceeded, kFailed, kRejected };

}  // namespace pats::executor
