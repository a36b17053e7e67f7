#pragma once
/// \file
/// \brief The operator ↔ executor conversation on top of the pats_msgs types: the shared
/// vocabulary that `DdsRobotLink` (operator side) and `pats-executor` (robot side) both use, so
/// neither invents its own spelling.
///
/// Request ids. On the wire `request_id` is a string; the executor treats it as opaque and
/// echoes it in Plan, ExecutorStatus.current_request_id / last_request_id. The operator side
/// writes a session RequestId (uint64) as its decimal digits (requestIdToWire) and reads back
/// only ids it can parse (requestIdFromWire); anything else belongs to another client.
///
/// Phases. ExecutorStatus.phase is one of the k*Phase strings below (empty when idle). A grasp
/// runs planning → approaching → grasping → lifting → holding (the executor then reports
/// STATE_IDLE with holding = true and last_result = SUCCEEDED); a place runs planning → placing →
/// releasing → retreating → done. "stopped" and "failed" end a request early.
///
/// Results. A request ends when the executor publishes a status with last_request_id = its id
/// and last_result ≠ RESULT_NONE (SUCCEEDED, FAILED, REJECTED, CANCELLED, STOPPED); a rejection
/// before any motion is first of all a Plan with accepted = false and a reason.
///
/// Frames. Plan poses are in the robot base frame (Plan.header.frame_id, kBaseFrame); the camera
/// cloud is in the camera optical frame (kCameraOpticalFrame); the driver publishes the fixed
/// transform base → camera optical frame on `/tf_static` (TopicCatalog::tfStatic()).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pats::comms::protocol {

inline constexpr std::string_view kBaseFrame = "base";
inline constexpr std::string_view kCameraOpticalFrame = "camera_color_optical_frame";

inline constexpr std::string_view kPlanningPhase = "planning";
inline constexpr std::string_view kApproachingPhase = "approaching";
inline constexpr std::string_view kGraspingPhase = "grasping";
inline constexpr std::string_view kLiftingPhase = "lifting";
inline constexpr std::string_view kHoldingPhase = "holding";
inline constexpr std::string_view kPlacingPhase = "placing";
inline constexpr std::string_view kReleasingPhase = "releasing";
inline constexpr std::string_view kRetreatingPhase = "retreating";
inline constexpr std::string_view kDonePhase = "done";
inline constexpr std::string_view kStoppedPhase = "stopped";
inline constexpr std::string_view kFailedPhase = "failed";

/// Decimal digits of `id`.
inline std::string requestIdToWire(std::uint64_t id) { return std::to_string(id); }

/// The id written by requestIdToWire, or nullopt for anything else (empty, signs, spaces,
/// letters, more than 20 digits, overflow, 0).
inline std::optional<std::uint64_t> requestIdFromWire(std::string_view text) {
  if (text.empty() || text.size() > 20) return std::nullopt;
  std::uint64_t value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const std::uint64_t digit = static_cast<std::uint64_t>(c - '0');
    if (value > (UINT64_MAX - digit) / 10) return std::nullopt;
    value = value * 10 + digit;
  }
  if (value == 0) return std::nullopt;
  return value;
}

}  // namespace pats::comms::protocol
