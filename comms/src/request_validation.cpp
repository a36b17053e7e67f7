#include "pats/comms/request_validation.hpp"

#include <algorithm>
#include <chrono>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/image_conversion.hpp"

namespace pats::comms {

namespace {
constexpr std::uint8_t kRejectExpired = pats_msgs_msg_dds__Plan_Constants_REJECT_EXPIRED_;
constexpr std::uint8_t kRejectInvalid = pats_msgs_msg_dds__Plan_Constants_REJECT_INVALID_;
constexpr std::uint8_t kActionConfirm = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
constexpr std::uint8_t kActionCancel = pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_;
constexpr std::uint8_t kActionStop = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;
constexpr std::uint8_t kActionResume = pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_;

std::optional<Rejection> checkCommon(std::uint64_t station_id, std::string_view request_id,
                                     const msg::Duration& time_to_live) {
  if (auto r = checkTimeToLive(time_to_live)) return r;
  if (station_id == 0) return Rejection{kRejectInvalid, "station id is 0 (no station sends that)"};
  if (request_id.empty()) return Rejection{kRejectInvalid, "request id is empty"};
  return std::nullopt;
}

}  // namespace

bool isExpired(const msg::Time& expiry, Clock::time_point now) {
  return isZero(expiry) || now > toTimePoint(expiry);
}

bool isExpired(const msg::GripperCommand& command, Clock::time_point now) {
  return isExpired(command.expiry_, now);
}

std::optional<Rejection> checkTimeToLive(const msg::Duration& time_to_live) {
  const auto ttl = toDuration(time_to_live);
  if (ttl.count() == 0) return Rejection{kRejectExpired, "request has no time-to-live"};
  if (ttl.count() < 0) {
    return Rejection{kRejectExpired,
                     "request expired " +
                         std::to_string(-std::chrono::duration_cast<std::chrono::milliseconds>(ttl).count()) +
                         " ms before it was sent"};
  }
  return std::nullopt;
}

std::optional<Rejection> checkGraspRequest(const msg::GraspRequest& request) {
  if (auto r = checkCommon(request.station_id_, viewString(request.request_id_), request.time_to_live_)) return r;
  const msg::Image& mask = request.mask_;
  if (viewString(mask.encoding_) != encoding::kMono8) {
    return Rejection{kRejectInvalid, "mask encoding is '" +
                                         std::string(viewString(mask.encoding_)) +
                                         "', expected mono8"};
  }
  try {
    validateImage(mask);
  } catch (const MessageError& e) {
    return Rejection{kRejectInvalid, std::string("mask: ") + e.what()};
  }
  if (request.pixel_u_ >= mask.width_ || request.pixel_v_ >= mask.height_) {
    return Rejection{kRejectInvalid, "pixel (" + std::to_string(request.pixel_u_) + ", " +
                                         std::to_string(request.pixel_v_) +
                                         ") lies outside the " + std::to_string(mask.width_) +
                                         "x" + std::to_string(mask.height_) + " mask"};
  }
  const auto pixels = viewSequence(mask.data_);
  if (std::all_of(pixels.begin(), pixels.end(), [](std::uint8_t v) { return v == 0; })) {
    return Rejection{kRejectInvalid, "mask selects no pixel"};
  }
  return std::nullopt;
}

std::optional<Rejection> checkPlaceRequest(const msg::PlaceRequest& request) {
  return checkCommon(request.station_id_, viewString(request.request_id_), request.time_to_live_);
}

std::optional<Rejection> checkCommand(const msg::Command& command) {
  if (command.action_ == kActionStop || command.action_ == kActionResume) return std::nullopt;
  if (command.action_ != kActionConfirm && command.action_ != kActionCancel) {
    return Rejection{kRejectInvalid, "unknown command action " + std::to_string(command.action_)};
  }
  return checkCommon(command.station_id_, viewString(command.request_id_), command.time_to_live_);
}

Message<msg::Plan> makeRejection(std::string_view request_id, std::uint8_t kind,
                                 const Rejection& rejection, Clock::time_point now,
                                 std::string_view frame_id) {
  Message<msg::Plan> plan;
  setHeader(plan->header_, now, frame_id);
  assignString(plan->request_id_, request_id);
  plan->kind_ = kind;
  plan->accepted_ = false;
  plan->reject_code_ = rejection.code;
  assignString(plan->reason_, rejection.reason);
  plan->pose_.orientation_.w_ = 1.0;
  return plan;
}

}  // namespace pats::comms
