#pragma once
/// \file
/// \brief Sanity checks of requests and commands as they are received, and rejection plans.
///
/// "Every request carries a request id and an expiry time; expired or unknown requests are
/// rejected with a reason, never executed late" (INTERFACES.md). On the wire the expiry is a
/// time-to-live, measured on the receiver's clock from receipt (docs/interfaces.md §2), so
/// the station's and the robot's clocks need not agree. These functions are the one place the
/// receipt checks are implemented; the executor calls them on every request it takes.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "pats/comms/message.hpp"
#include "pats/comms/time_conversion.hpp"

namespace pats::comms {

/// \brief Why a request is refused: a Plan REJECT_* code and a reason for the operator.
struct Rejection {
  std::uint8_t code = pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_;
  std::string reason;
};

/// \brief True if `now` is past `expiry`, or `expiry` is unset (all zero): a command without a
/// deadline is never valid. For the executor → driver gripper command, whose two ends share the
/// robot's clock.
bool isExpired(const msg::Time& expiry, Clock::time_point now);
bool isExpired(const msg::GripperCommand& command, Clock::time_point now);
/// \brief REJECT_EXPIRED for a time-to-live that is zero or negative (a request that must never
/// be acted on), nullopt otherwise. The receiver turns a valid TTL into a deadline on its own
/// clock: receipt + TTL.
std::optional<Rejection> checkTimeToLive(const msg::Duration& time_to_live);
/// \brief Station id 0, empty request id, no time-to-live, a mask that is not a valid mono8
/// image, an empty mask, or a pixel outside the mask → a Rejection; nullopt if the request may
/// be acted upon.
std::optional<Rejection> checkGraspRequest(const msg::GraspRequest& request);
/// \brief Station id 0, empty request id or no time-to-live → a Rejection.
std::optional<Rejection> checkPlaceRequest(const msg::PlaceRequest& request);
/// \brief Unknown action, station id 0, missing request id or no time-to-live (CONFIRM and
/// CANCEL) → a Rejection. STOP and RESUME need only an action (STOP always acts).
std::optional<Rejection> checkCommand(const msg::Command& command);
/// \brief A Plan rejecting `request_id` (accepted = false, reject_code, reason), stamped `now`.
/// `kind` is Plan KIND_GRASP / KIND_PLACE.
Message<msg::Plan> makeRejection(std::string_view request_id, std::uint8_t kind,
                                 const Rejection& rejection, Clock::time_point now,
                                 std::string_view frame_id);

}  // namespace pats::comms
