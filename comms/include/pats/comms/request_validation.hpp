#pragma once
/// \file
/// \brief Expiry and sanity checks of requests, and rejection plans.
///
/// "Every request carries a request id and an expiry time; expired or unknown requests are
/// rejected with a reason, never executed late" (INTERFACES.md). These functions are the one
/// place that rule is implemented; the executor calls them on every request it takes.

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

/// \brief True if `now` is past `expiry`, or `expiry` is unset (all zero): a request without a
/// deadline is never valid.
bool isExpired(const msg::Time& expiry, Clock::time_point now);
bool isExpired(const msg::GraspRequest& request, Clock::time_point now);
bool isExpired(const msg::PlaceRequest& request, Clock::time_point now);
/// \brief STOP never expires (it must always act); CONFIRM / CANCEL do.
bool isExpired(const msg::Command& command, Clock::time_point now);
bool isExpired(const msg::GripperCommand& command, Clock::time_point now);

/// \brief Expired, empty request id, a mask that is not a valid mono8 image, an empty mask, or a
/// pixel outside the mask → a Rejection; nullopt if the request may be acted upon.
std::optional<Rejection> checkGraspRequest(const msg::GraspRequest& request,
                                           Clock::time_point now);
/// \brief Expired or empty request id → a Rejection.
std::optional<Rejection> checkPlaceRequest(const msg::PlaceRequest& request,
                                           Clock::time_point now);
/// \brief Unknown action, missing request id (except STOP), or expired → a Rejection.
std::optional<Rejection> checkCommand(const msg::Command& command, Clock::time_point now);

/// \brief A Plan rejecting `request_id` (accepted = false, reject_code, reason), stamped `now`.
/// `kind` is Plan KIND_GRASP / KIND_PLACE.
Message<msg::Plan> makeRejection(std::string_view request_id, std::uint8_t kind,
                                 const Rejection& rejection, Clock::time_point now,
                                 std::string_view frame_id);

}  // namespace pats::comms
