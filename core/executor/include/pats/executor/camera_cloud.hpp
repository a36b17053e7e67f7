#pragma once
/// \file
/// \brief Camera clouds as the executor keeps them, the camera pose, and the cloud preview.
///
/// Frames: a CameraCloud is in the camera optical frame named by `frameId`; the camera pose
/// `base_from_camera` maps camera-optical points into the robot base frame (tf convention).
/// Units: metres. Stamps: wall-clock nanoseconds since the Unix epoch, exactly as in the
/// driver's header (the key a grasp request's snapshot stamp is matched against).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pats/grasp/organized_cloud.hpp"

namespace pats::executor {

/// \brief One organized camera cloud. Immutable once built: share it as
/// `std::shared_ptr<const CameraCloud>` between threads.
struct CameraCloud {
  std::int64_t stampNs = 0;  ///< header stamp of the driver's cloud
  std::string frameId;       ///< camera optical frame of the points
  grasp::OrganizedCloud cloud;
};

/// \brief The operator's preview cloud: row-major `height` × `width` points.
struct PreviewCloud {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<float> xyz;          ///< 3 · width · height floats (x, y, z per point), m
  std::vector<std::uint32_t> rgb;  ///< empty, or width · height packed 0x00RRGGBB
};

/// \brief The preview of `cloud` for the operator's 3D view (session/preview_cloud.hpp):
/// an organized grid of (width / stride) × (height / stride) points, point (row, col) taken
/// from camera pixel (col · width / grid width, row · height / grid height), transformed into
/// the base frame with `base_from_camera`; NaN stays NaN; rgb copied when present.
/// \throws std::invalid_argument for stride < 1 or a stride larger than the image.
PreviewCloud makePreview(const grasp::OrganizedCloud& cloud,
                          const Eigen::Isometry3d& base_from_camera, int stride);

/// \brief True when `a` and `b` show the same geometry: same size, and at most
/// (1 − fraction) of the pixels differ (one finite and the other not, or a coordinate more
/// than `tolerance` metres apart). Stops early once that budget is exceeded.
bool nearlyIdentical(const grasp::OrganizedCloud& a, const grasp::OrganizedCloud& b,
                     double tolerance, double fraction);

}  // namespace pats::executor
