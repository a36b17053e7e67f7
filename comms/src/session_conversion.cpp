#include "pats/comms/session_conversion.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/executor_protocol.hpp"
#include "pats/comms/image_conversion.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/comms/pose_conversion.hpp"

namespace pats::comms {

namespace {

constexpr std::int64_t kNanosPerSecond = 1'000'000'000;
/// A plan's quaternion may deviate this much from unit norm (rounding, float senders).
constexpr double kQuaternionNormTolerance = 0.01;

constexpr std::uint8_t kKindGrasp = pats_msgs_msg_dds__Plan_Constants_KIND_GRASP_;
constexpr std::uint8_t kKindPlace = pats_msgs_msg_dds__Plan_Constants_KIND_PLACE_;
constexpr std::uint8_t kApproachTop = pats_msgs_msg_dds__Plan_Constants_APPROACH_TOP_;
constexpr std::uint8_t kApproachSide = pats_msgs_msg_dds__Plan_Constants_APPROACH_SIDE_;
constexpr std::uint8_t kActionStop = pats_msgs_msg_dds__Command_Constants_ACTION_STOP_;

struct PhaseName {
  session::Phase phase;
  std::string_view wire;
};
constexpr std::array<PhaseName, 12> kPhases{{
    {session::Phase::kIdle, ""},
    {session::Phase::kPlanning, protocol::kPlanningPhase},
    {session::Phase::kApproaching, protocol::kApproachingPhase},
    {session::Phase::kGrasping, protocol::kGraspingPhase},
    {session::Phase::kLifting, protocol::kLiftingPhase},
    {session::Phase::kHolding, protocol::kHoldingPhase},
    {session::Phase::kPlacing, protocol::kPlacingPhase},
    {session::Phase::kReleasing, protocol::kReleasingPhase},
    {session::Phase::kRetreating, protocol::kRetreatingPhase},
    {session::Phase::kDone, protocol::kDonePhase},
    {session::Phase::kStopped, protocol::kStoppedPhase},
    {session::Phase::kFailed, protocol::kFailedPhase},
}};

struct LatchCode {
  session::Latch latch;
  std::uint8_t wire;
};
constexpr std::array<LatchCode, 4> kLatches{{
    {session::Latch::kNone, pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_},
    {session::Latch::kStop, pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STOP_},
    {session::Latch::kStationLost, pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STATION_LOST_},
    {session::Latch::kFault, pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_FAULT_},
}};

std::optional<session::Latch> latchFromWire(std::uint8_t wire) {
  for (const LatchCode& code : kLatches) {
    if (code.wire == wire) return code.latch;
  }
  return std::nullopt;
}

std::uint8_t latchToWire(session::Latch latch) {
  for (const LatchCode& code : kLatches) {
    if (code.latch == latch) return code.wire;
  }
  return pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_NONE_;
}

// The time-to-live on the wire of a request expiring at `expiry`, sent at `sent` (both on the
// station's clock): negative for one already expired, which the receiver refuses.
msg::Duration timeToLive(session::TimeNs expiry, session::TimeNs sent) {
  return toDurationMsg(std::chrono::nanoseconds(expiry - sent));
}

// The receiver's deadline of a request stamped `sent` with `ttl` (the robot side's reading in
// the station's terms, for test peers; the executor counts from its own receipt).
session::TimeNs expiryAfter(const msg::Time& sent, const msg::Duration& ttl) {
  return timeNsFromMsg(sent) + toDuration(ttl).count();
}

struct OutcomeCode {
  session::Outcome outcome;
  std::uint8_t wire;
};
constexpr std::array<OutcomeCode, 5> kOutcomes{{
    {session::Outcome::kSucceeded, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_},
    {session::Outcome::kFailed, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_FAILED_},
    {session::Outcome::kRejected, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_REJECTED_},
    {session::Outcome::kCancelled, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_CANCELLED_},
    {session::Outcome::kStopped, pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_STOPPED_},
}};

Clock::time_point timePoint(session::TimeNs t) {
  return Clock::time_point{std::chrono::duration_cast<Clock::duration>(std::chrono::nanoseconds{t})};
}

session::RequestId requireId(std::string_view wire, const char* what) {
  const std::optional<std::uint64_t> id = protocol::requestIdFromWire(wire);
  if (!id) {
    std::string text = what;
    text += " request id '";
    text += wire;
    text += "' is not a pats session id";
    throw MessageError(text);
  }
  return *id;
}

std::string wireId(session::RequestId id, const char* what) {
  if (id == session::kNoRequest) {
    std::string text = what;
    text += " has no request id";
    throw MessageError(text);
  }
  return protocol::requestIdToWire(id);
}

void requireFinite(double value, const char* field) {
  if (!std::isfinite(value)) {
    std::string text = "Plan ";
    text += field;
    text += " is not finite";
    throw MessageError(text);
  }
}

void requireNonNegative(double value, const char* field) {
  requireFinite(value, field);
  if (value < 0) {
    std::string text = "Plan ";
    text += field;
    text += " is negative";
    throw MessageError(text);
  }
}

std::uint32_t pixelCoordinate(int value, const char* what) {
  if (value < 0) {
    std::string text = what;
    text += " pixel is negative";
    throw MessageError(text);
  }
  return static_cast<std::uint32_t>(value);
}

}  // namespace

msg::Time timeNsToMsg(session::TimeNs t) { return toTimeMsg(timePoint(t)); }

session::TimeNs timeNsFromMsg(const msg::Time& t) {
  return static_cast<session::TimeNs>(t.sec_) * kNanosPerSecond +
         static_cast<session::TimeNs>(t.nanosec_);
}

std::optional<session::Phase> phaseFromWire(std::string_view phase) {
  for (const PhaseName& p : kPhases) {
    if (p.wire == phase) return p.phase;
  }
  return std::nullopt;
}

std::string_view phaseToWire(session::Phase phase) {
  for (const PhaseName& p : kPhases) {
    if (p.phase == phase) return p.wire;
  }
  return {};
}

std::optional<session::Outcome> outcomeFromWire(std::uint8_t result) {
  for (const OutcomeCode& o : kOutcomes) {
    if (o.wire == result) return o.outcome;
  }
  return std::nullopt;
}

std::uint8_t outcomeToWire(session::Outcome outcome) {
  for (const OutcomeCode& o : kOutcomes) {
    if (o.outcome == outcome) return o.wire;
  }
  return pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_NONE_;
}

Message<msg::GraspRequest> toGraspRequestMsg(const session::GraspRequest& request,
                                             session::TimeNs sent, common::StationId station) {
  if (request.mask.empty()) throw MessageError("grasp request has an empty mask");
  if (request.pixel.x < 0 || request.pixel.y < 0 ||
      request.pixel.x >= request.mask.cols || request.pixel.y >= request.mask.rows) {
    throw MessageError("grasp pixel (" + std::to_string(request.pixel.x) + ", " +
                       std::to_string(request.pixel.y) + ") lies outside the " +
                       std::to_string(request.mask.cols) + "x" +
                       std::to_string(request.mask.rows) + " mask");
  }
  Message<msg::GraspRequest> out;
  setHeader(out->header_, timePoint(sent), protocol::kCameraOpticalFrame);
  out->station_id_ = station;
  assignString(out->request_id_, wireId(request.id, "grasp request"));
  out->time_to_live_ = timeToLive(request.expiry, sent);
  out->snapshot_stamp_ = timeNsToMsg(request.snapshotStamp);
  out->pixel_u_ = static_cast<std::uint32_t>(request.pixel.x);
  out->pixel_v_ = static_cast<std::uint32_t>(request.pixel.y);
  Message<msg::Image> mask = toImageMsg(request.mask, encoding::kMono8,
                                        timePoint(request.snapshotStamp),
                                        protocol::kCameraOpticalFrame);
  std::swap(out->mask_, mask.get());  // `mask` now owns the zeroed field and frees nothing
  return out;
}

session::GraspRequest fromGraspRequestMsg(const msg::GraspRequest& request) {
  session::GraspRequest out;
  out.id = requireId(viewString(request.request_id_), "grasp");
  out.snapshotStamp = timeNsFromMsg(request.snapshot_stamp_);
  out.expiry = expiryAfter(request.header_.stamp_, request.time_to_live_);
  out.pixel = cv::Point(static_cast<int>(request.pixel_u_), static_cast<int>(request.pixel_v_));
  if (viewString(request.mask_.encoding_) != encoding::kMono8) {
    throw MessageError("grasp request mask is not mono8");
  }
  out.mask = toMat(request.mask_);
  return out;
}

Message<msg::PlaceRequest> toPlaceRequestMsg(const session::PlaceRequest& request,
                                             session::TimeNs sent, common::StationId station) {
  Message<msg::PlaceRequest> out;
  setHeader(out->header_, timePoint(sent), protocol::kCameraOpticalFrame);
  out->station_id_ = station;
  assignString(out->request_id_, wireId(request.id, "place request"));
  assignString(out->grasp_request_id_, request.graspId == session::kNoRequest
                                           ? std::string()
                                           : protocol::requestIdToWire(request.graspId));
  out->time_to_live_ = timeToLive(request.expiry, sent);
  out->snapshot_stamp_ = timeNsToMsg(request.snapshotStamp);
  out->pixel_u_ = pixelCoordinate(request.pixel.x, "place");
  out->pixel_v_ = pixelCoordinate(request.pixel.y, "place");
  return out;
}

session::PlaceRequest fromPlaceRequestMsg(const msg::PlaceRequest& request) {
  session::PlaceRequest out;
  out.id = requireId(viewString(request.request_id_), "place");
  const std::string_view grasp = viewString(request.grasp_request_id_);
  out.graspId = grasp.empty() ? session::kNoRequest : requireId(grasp, "grasp");
  out.snapshotStamp = timeNsFromMsg(request.snapshot_stamp_);
  out.expiry = expiryAfter(request.header_.stamp_, request.time_to_live_);
  out.pixel = cv::Point(static_cast<int>(request.pixel_u_), static_cast<int>(request.pixel_v_));
  return out;
}

Message<msg::Command> toCommandMsg(std::uint8_t action, session::RequestId id,
                                   session::TimeNs sent, session::TimeNs time_to_live,
                                   common::StationId station, std::uint64_t command_id) {
  Message<msg::Command> out;
  setHeader(out->header_, timePoint(sent), "");
  out->station_id_ = station;
  out->command_id_ = command_id;
  out->action_ = action;
  // No id, no time-to-live: STOP always acts, RESUME is about no request.
  if (action == kActionStop || action == pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_) return out;
  if (action != pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_ &&
      action != pats_msgs_msg_dds__Command_Constants_ACTION_CANCEL_) {
    throw MessageError("unknown command action " + std::to_string(action));
  }
  assignString(out->request_id_, wireId(id, "command"));
  out->time_to_live_ = toDurationMsg(std::chrono::nanoseconds(time_to_live));
  return out;
}

session::Proposal toProposal(const msg::Plan& plan) {
  session::Proposal p;
  p.requestId = requireId(viewString(plan.request_id_), "Plan");
  if (plan.kind_ == kKindGrasp) {
    p.kind = session::RequestKind::kGrasp;
  } else if (plan.kind_ == kKindPlace) {
    p.kind = session::RequestKind::kPlace;
  } else {
    throw MessageError("Plan kind " + std::to_string(plan.kind_) + " is unknown");
  }
  p.feasible = plan.accepted_;
  p.reason = std::string(viewString(plan.reason_));
  if (!plan.accepted_) return p;  // a rejection carries no geometry
  p.graspType = plan.approach_type_ == kApproachTop    ? session::GraspType::kTop
                : plan.approach_type_ == kApproachSide ? session::GraspType::kSide
                                                       : session::GraspType::kUnknown;
  requireNonNegative(plan.width_, "width");
  p.gripperWidth = plan.width_;
  const Eigen::Vector3d position = toEigen(plan.pose_.position_);
  if (!position.allFinite()) throw MessageError("Plan pose position is not finite");
  const msg::Quaternion& q = plan.pose_.orientation_;
  const double norm = std::sqrt(q.x_ * q.x_ + q.y_ * q.y_ + q.z_ * q.z_ + q.w_ * q.w_);
  const Eigen::Quaterniond unit = toEigen(q);  // throws for non-finite / zero norm
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    throw MessageError("Plan pose quaternion has norm " + std::to_string(norm) + ", not 1");
  }
  p.pose.position = {position.x(), position.y(), position.z()};
  p.pose.orientation = {unit.x(), unit.y(), unit.z(), unit.w()};
  const Eigen::Vector3d approach = toEigen(plan.approach_);
  if (!approach.allFinite()) throw MessageError("Plan approach direction is not finite");
  p.approach = {approach.x(), approach.y(), approach.z()};
  requireNonNegative(plan.approach_distance_, "approach_distance");
  p.approachLength = plan.approach_distance_;
  return p;
}

Message<msg::Plan> toPlanMsg(const session::Proposal& proposal, session::TimeNs stamp,
                             common::StationId station) {
  Message<msg::Plan> out;
  setHeader(out->header_, timePoint(stamp), protocol::kBaseFrame);
  out->station_id_ = station;
  assignString(out->request_id_, wireId(proposal.requestId, "Plan"));
  out->kind_ = proposal.kind == session::RequestKind::kGrasp ? kKindGrasp : kKindPlace;
  out->accepted_ = proposal.feasible;
  out->reject_code_ = proposal.feasible ? pats_msgs_msg_dds__Plan_Constants_REJECT_NONE_
                                        : pats_msgs_msg_dds__Plan_Constants_REJECT_NO_GRASP_;
  assignString(out->reason_, proposal.reason);
  const auto& pos = proposal.pose.position;
  const auto& rot = proposal.pose.orientation;
  out->pose_.position_ = msg::Point{pos[0], pos[1], pos[2]};
  out->pose_.orientation_ = msg::Quaternion{rot[0], rot[1], rot[2], rot[3]};
  out->approach_type_ = proposal.graspType == session::GraspType::kSide ? kApproachSide
                                                                         : kApproachTop;
  out->width_ = proposal.gripperWidth;
  out->approach_ = msg::Vector3{proposal.approach[0], proposal.approach[1], proposal.approach[2]};
  out->approach_distance_ = proposal.approachLength;
  return out;
}

session::RobotStatus toRobotStatus(const msg::ExecutorStatus& status, common::StationId station) {
  session::RobotStatus out;
  const bool ours = status.owner_station_id_ == station;
  out.requestId = ours ? protocol::requestIdFromWire(viewString(status.current_request_id_))
                             .value_or(session::kNoRequest)
                       : session::kNoRequest;
  out.busyForAnotherStation = status.owner_station_id_ != common::kNoStation && !ours;
  const std::optional<session::Latch> latch = latchFromWire(status.latch_);
  if (!latch) throw MessageError("ExecutorStatus latch " + std::to_string(status.latch_) + " is unknown");
  out.latch = *latch;
  out.latchedByThisStation = out.latch != session::Latch::kNone && status.latch_station_id_ == station;
  out.queueLength = status.queue_length_;
  const std::string_view phase = viewString(status.phase_);
  const std::optional<session::Phase> parsed = phaseFromWire(phase);
  if (!parsed) throw MessageError("ExecutorStatus phase '" + std::string(phase) + "' is unknown");
  out.phase = *parsed;
  if (phase.empty() && status.state_ == pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_STOPPED_) {
    out.phase = session::Phase::kStopped;
  } else if (phase.empty() &&
             status.state_ == pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_ERROR_) {
    out.phase = session::Phase::kFailed;
  }
  if (!std::isfinite(status.progress_)) throw MessageError("ExecutorStatus progress is not finite");
  out.progress = std::clamp(static_cast<double>(status.progress_), 0.0, 1.0);
  out.holding = status.holding_;
  out.message = std::string(viewString(status.message_));
  out.stamp = timeNsFromMsg(status.header_.stamp_);
  return out;
}

Message<msg::ExecutorStatus> toStatusMsg(const session::RobotStatus& status,
                                         const std::optional<session::RobotResult>& last,
                                         common::StationId station) {
  using session::Phase;
  Message<msg::ExecutorStatus> out;
  setHeader(out->header_, timePoint(status.stamp), "");
  switch (status.phase) {
    case Phase::kPlanning:
      out->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_PLANNING_;
      break;
    case Phase::kApproaching:
    case Phase::kGrasping:
    case Phase::kLifting:
    case Phase::kPlacing:
    case Phase::kReleasing:
    case Phase::kRetreating:
      out->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_EXECUTING_;
      break;
    case Phase::kStopped:
      out->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_STOPPED_;
      break;
    case Phase::kFailed:
      out->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_ERROR_;
      break;
    case Phase::kIdle:
    case Phase::kHolding:
    case Phase::kDone:
      out->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_IDLE_;
      break;
  }
  assignString(out->phase_, phaseToWire(status.phase));
  out->progress_ = static_cast<float>(status.progress);
  assignString(out->current_request_id_, status.requestId == session::kNoRequest
                                             ? std::string()
                                             : protocol::requestIdToWire(status.requestId));
  if (status.requestId != session::kNoRequest) out->owner_station_id_ = station;
  out->holding_ = status.holding;
  out->latch_ = latchToWire(status.latch);
  if (status.latchedByThisStation) out->latch_station_id_ = station;
  out->queue_length_ = status.queueLength;
  assignString(out->message_, status.message);
  if (last) {
    out->last_station_id_ = station;
    assignString(out->last_request_id_, wireId(last->requestId, "result"));
    out->last_result_ = outcomeToWire(last->outcome);
  }
  return out;
}

session::PreviewCloud toPreviewCloud(const msg::PointCloud2& cloud) {
  OrganizedCloud points = fromPointCloud2(cloud);
  session::PreviewCloud out;
  out.stamp = timeNsFromMsg(cloud.header_.stamp_);
  out.frameId = std::string(viewString(cloud.header_.frame_id_));
  out.width = static_cast<int>(points.width);
  out.height = static_cast<int>(points.height);
  out.xyz = std::move(points.xyz);
  out.rgb.reserve(3 * points.rgb.size());
  for (const std::uint32_t packed : points.rgb) {  // 0x00RRGGBB
    out.rgb.push_back(static_cast<std::uint8_t>((packed >> 16) & 0xffu));
    out.rgb.push_back(static_cast<std::uint8_t>((packed >> 8) & 0xffu));
    out.rgb.push_back(static_cast<std::uint8_t>(packed & 0xffu));
  }
  return out;
}

cv::Mat toBgrImage(const msg::Image& image) {
  const std::string_view enc = viewString(image.encoding_);
  if (enc != encoding::kBgr8 && enc != encoding::kRgb8) {
    throw MessageError("colour image encoding '" + std::string(enc) +
                       "' is not rgb8 or bgr8");
  }
  const cv::Mat view = viewImage(image);
  if (enc == encoding::kBgr8) return view.clone();
  cv::Mat bgr(view.size(), CV_8UC3);
  const int swap[] = {0, 2, 1, 1, 2, 0};
  cv::mixChannels(&view, 1, &bgr, 1, swap, 3);
  return bgr;
}

}  // namespace pats::comms
