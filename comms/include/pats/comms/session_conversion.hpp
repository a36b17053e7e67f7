#pragma once
/// \file
/// \brief The mapping between the session layer's transport-neutral structs (robot_link.hpp,
/// preview_cloud.hpp) and the pats_msgs / sensor_msgs wire types. Part of `pats::comms_link`
/// (it needs pats::session); `DdsRobotLink` and `OperatorFeeds` are built on it.
///
/// Conventions (see executor_protocol.hpp for the shared vocabulary):
/// - Times: session::TimeNs (ns since the Unix epoch, the ROS clock) ↔ builtin_interfaces/Time.
/// - Request ids: protocol::requestIdToWire / requestIdFromWire; a wire id that does not parse
///   belongs to another client (`MessageError` where an id is required, kNoRequest in a status).
/// - Frames: requests are stamped in protocol::kCameraOpticalFrame, plans carry poses in their
///   header frame (protocol::kBaseFrame), the preview cloud keeps its header frame.
/// Every `from…` / `to…` reading a wire message throws MessageError with the reason when the
/// message is malformed (non-finite pose, bad quaternion, unknown phase / kind / result, …).
/// All functions are pure and thread-safe.

#include <cstdint>
#include <optional>
#include <string_view>

#include <opencv2/core/mat.hpp>

#include "pats/comms/message.hpp"
#include "pats/common/station_id.hpp"
#include "pats/session/preview_cloud.hpp"
#include "pats/session/robot_link.hpp"

namespace pats::comms {

msg::Time timeNsToMsg(session::TimeNs t);
session::TimeNs timeNsFromMsg(const msg::Time& t);

/// ExecutorStatus.phase ↔ session::Phase: the protocol::k*Phase strings; "" is kIdle.
std::optional<session::Phase> phaseFromWire(std::string_view phase);
std::string_view phaseToWire(session::Phase phase);

/// ExecutorStatus RESULT_SUCCEEDED … RESULT_STOPPED ↔ session::Outcome (RESULT_NONE and unknown
/// values → nullopt).
std::optional<session::Outcome> outcomeFromWire(std::uint8_t result);
std::uint8_t outcomeToWire(session::Outcome outcome);

/// pats_msgs/GraspRequest of `request`, header stamped `sent` in the camera optical frame, the
/// mask as a mono8 Image of the snapshot size stamped with the snapshot stamp.
/// \throws MessageError if the id is kNoRequest, the mask is not a non-empty CV_8UC1 Mat or the
/// pixel lies outside it.
Message<msg::GraspRequest> toGraspRequestMsg(const session::GraspRequest& request,
                                             session::TimeNs sent, common::StationId station);
/// The session view of a GraspRequest (the robot side's reading). \throws MessageError.
session::GraspRequest fromGraspRequestMsg(const msg::GraspRequest& request);

/// pats_msgs/PlaceRequest (grasp_request_id empty when request.graspId is kNoRequest).
/// \throws MessageError if the id is kNoRequest or the pixel is negative.
Message<msg::PlaceRequest> toPlaceRequestMsg(const session::PlaceRequest& request,
                                             session::TimeNs sent, common::StationId station);
session::PlaceRequest fromPlaceRequestMsg(const msg::PlaceRequest& request);

/// pats_msgs/Command of `station`, numbered `command_id`. `action` is Command ACTION_*; STOP
/// and RESUME carry no request id and no time-to-live (STOP never expires); CONFIRM / CANCEL
/// need an id and get `time_to_live` (ns). \throws MessageError.
Message<msg::Command> toCommandMsg(std::uint8_t action, session::RequestId id,
                                   session::TimeNs sent, session::TimeNs time_to_live,
                                   common::StationId station, std::uint64_t command_id);

/// Plan → Proposal: kind, feasible = accepted, reason, grasp type from approach_type, width,
/// pose, approach, approach_distance. planningTime is left 0 (only the sender of the request
/// knows when it was sent). Geometry is checked only for accepted plans (a rejection carries
/// none). \throws MessageError (foreign id, unknown kind, non-finite / negative geometry,
/// quaternion non-finite, of zero norm or not unit within 1 %).
session::Proposal toProposal(const msg::Plan& plan);
/// The inverse (robot side), stamped `stamp` in protocol::kBaseFrame.
Message<msg::Plan> toPlanMsg(const session::Proposal& proposal, session::TimeNs stamp,
                             common::StationId station);

/// ExecutorStatus → RobotStatus: current_request_id (kNoRequest when empty or foreign), phase
/// (an empty phase reads as kStopped / kFailed in STATE_STOPPED / STATE_ERROR, else kIdle),
/// progress clamped to [0, 1], holding, message, header stamp.
/// \throws MessageError for an unknown phase string or a non-finite progress.
/// As `station` reads it: the current request only when owner_station_id is `station`
/// (busyForAnotherStation when another station owns it), the latch and whether it names
/// `station`, the queue length. stopAcknowledged is left false (only the link knows its STOPs).
/// \throws MessageError also for an unknown latch code.
session::RobotStatus toRobotStatus(const msg::ExecutorStatus& status, common::StationId station);
/// The inverse (robot side): state derived from the phase; `last` fills last_request_id /
/// last_result (RESULT_NONE without it).
/// Station fields: owner and last station are `station` where a request is named, and the
/// latch station when latchedByThisStation.
Message<msg::ExecutorStatus> toStatusMsg(const session::RobotStatus& status,
                                         const std::optional<session::RobotResult>& last,
                                         common::StationId station);

/// Organized PointCloud2 (x, y, z FLOAT32 at any offsets, optional rgb) → PreviewCloud, with
/// the point-cloud conversion of point_cloud_conversion.hpp. \throws MessageError.
session::PreviewCloud toPreviewCloud(const msg::PointCloud2& cloud);

/// An rgb8 or bgr8 Image → an owned CV_8UC3 Mat in BGR order. \throws MessageError for other
/// encodings or a malformed image.
cv::Mat toBgrImage(const msg::Image& image);

}  // namespace pats::comms
