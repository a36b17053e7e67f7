#pragma once
// The dominant support plane of a stored cloud (the table) and the gravity it implies.

#include <cstddef>

#include <Eigen/Core>

#include "pats/grasp/organized_cloud.hpp"
#include "pats/grasp/outcome.hpp"
#include "pats/grasp/plane_fit.hpp"

namespace pats::grasp {

/// \brief Settings for finding the dominant plane.
struct SupportPlaneParams {
  int pixelStride = 4;          ///< use every n-th pixel in u and v (speed; 640×480 → ~19 k points)
  PlaneFitParams fit{0.01, 500, 0.999, 500, 7};  ///< looser inlier band: tables are not flat
};

/// \brief The dominant plane in the cloud's frame, its normal towards the camera (origin of
/// camera_optical), and gravity = −normal (unit).
struct SupportPlane {
  Plane plane;
  Eigen::Vector3d gravity = Eigen::Vector3d::UnitY();
  std::size_t inlierCount = 0;  ///< among the sampled pixels
};

/// \brief Finds the plane with most support (for stored clouds, where no robot base frame gives
/// gravity). Rejects on a cloud with too few valid points. Thread-safe.
[[nodiscard]] Outcome<SupportPlane> findSupportPlane(const OrganizedCloud& cloud,
                                                     const SupportPlaneParams& params = {});

}  // namespace pats::grasp
