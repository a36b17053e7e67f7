#pragma once
/// \file
/// \brief Camera clouds as the executor keeps them, the camera pose, and the cloud preview.
///
/// Frames: a CameraCloud is in the camera optical frame of its message (frame_id); the camera
/// pose `base_from_camera` maps camera-optical points into the robot base frame (tf
/// convention). Units: metres. Stamps: wall-clock nanoseconds since the Unix epoch, exactly as
/// in the message header (the key a grasp request's snapshot_stamp is matched against).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "pats/comms/message.hpp"
#include "pats/comms/point_cloud_conversion.hpp"
#include "pats/grasp/organized_cloud.hpp"

namespace pats::executor {

/// \brief Nanoseconds since the Unix epoch of a builtin_interfaces/Time (exact, no rounding).
std::int64_t stampNanoseconds(const comms::msg::Time& stamp);

/// \brief One organized camera cloud. Immutable once built: share it as
/// `std::shared_ptr<const CameraCloud>` between threads.
struct CameraCloud {
  std::int64_t stampNs = 0;  ///< header stamp of the message
  std::string frameId;       ///< camera optical frame of the points
  grasp::OrganizedCloud cloud;
};

/// \brief The cloud of a PointCloud2 message (NaN points kept).
/// \throws comms::MessageError for a malformed message (see comms::validatePointCloud2) or
/// an unorganized one (height 0 or width 0).
std::shared_ptr<const CameraCloud> toCameraCloud(const comms::msg::PointCloud2& message);

/// \brief base_from_camera from a tf2_msgs/TFMessage: the transform whose child frame is
/// `camera_frame` (its parent must be the base frame "base" or `base_alias`, e.g. a driver's
/// "panda_link0"). nullopt if the message has none; throws comms::MessageError if the
/// transform is not finite.
std::optional<Eigen::Isometry3d> cameraPoseFromTf(const comms::msg::TFMessage& message,
                                                  std::string_view camera_frame,
                                                  std::string_view base_alias = "panda_link0");

/// \brief The preview of `cloud` for the operator's 3D view (session/preview_cloud.hpp):
/// an organized grid of (width / stride) × (height / stride) points, point (row, col) taken
/// from camera pixel (col · width / grid width, row · height / grid height), transformed into
/// the base frame with `base_from_camera`; NaN stays NaN; rgb copied when present.
/// \throws std::invalid_argument for stride < 1 or a stride larger than the image.
comms::OrganizedCloud makePreview(const grasp::OrganizedCloud& cloud,
                                  const Eigen::Isometry3d& base_from_camera, int stride);

/// \brief True when `a` and `b` show the same geometry: same size, and at most
/// (1 − fraction) of the pixels differ (one finite and the other not, or a coordinate more
/// than `tolerance` metres apart). Stops early once that budget is exceeded.
bool nearlyIdentical(const grasp::OrganizedCloud& a, const grasp::OrganizedCloud& b,
                     double tolerance, double fraction);

}  // namespace pats::executor
