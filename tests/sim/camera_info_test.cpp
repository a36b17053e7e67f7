#include "pats/sim/camera_info.hpp"

#include <gtest/gtest.h>

namespace pats::sim {
namespace {

constexpr double kNear = 0.02;
constexpr double kFar = 10.0;

// The forward perspective mapping the GL depth buffer stores.
double bufferValue(double z) { return (1.0 / kNear - 1.0 / z) / (1.0 / kNear - 1.0 / kFar); }

TEST(CameraInfo, LinearizeDepthInvertsThePerspectiveMapping) {
  EXPECT_NEAR(linearizeDepth(0.0, kNear, kFar), kNear, 1e-12);
  EXPECT_NEAR(linearizeDepth(1.0, kNear, kFar), kFar, 1e-9);
  for (double z : {0.3, 1.0, 1.7, 4.2}) EXPECT_NEAR(linearizeDepth(bufferValue(z), kNear, kFar), z, 1e-9);
}

TEST(CameraInfo, BackProjectAndProjectAreInverse) {
  const CameraIntrinsics k{640, 480, 525.0, 525.0, 319.5, 239.5};
  const Eigen::Vector3d centre = backProject(k, 319.5, 239.5, 2.0);
  EXPECT_NEAR(centre.x(), 0.0, 1e-12);
  EXPECT_NEAR(centre.y(), 0.0, 1e-12);
  // Pixel right of and below the centre: +x right, +y down in camera_optical.
  const Eigen::Vector3d p = backProject(k, 319.5 + 105.0, 239.5 + 52.5, 1.0);
  EXPECT_NEAR(p.x(), 0.2, 1e-12);
  EXPECT_NEAR(p.y(), 0.1, 1e-12);
  const Eigen::Vector2d uv = project(k, p);
  EXPECT_NEAR(uv.x(), 424.5, 1e-9);
  EXPECT_NEAR(uv.y(), 292.0, 1e-9);
}

}  // namespace
}  // namespace pats::sim
