#include "pats/executor/camera_cloud.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pats::executor {
namespace {

grasp::OrganizedCloud gridCloud(int w, int h) {
  grasp::OrganizedCloud c;
  c.width = w;
  c.height = h;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      c.points.emplace_back(static_cast<float>(u), static_cast<float>(v), 1.0F);
      c.rgb.push_back(static_cast<std::uint32_t>(v * 1000 + u));
    }
  }
  return c;
}

TEST(CameraCloud, PreviewKeepsTheDocumentedPixelMappingAndTransforms) {
  const grasp::OrganizedCloud cloud = gridCloud(640, 480);
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  base_from_camera.translation() = Eigen::Vector3d(0.0, 0.0, 10.0);
  const PreviewCloud preview = makePreview(cloud, base_from_camera, 4);
  ASSERT_EQ(preview.width, 160U);
  ASSERT_EQ(preview.height, 120U);
  // Point (row 7, col 9) was seen at pixel (9·640/160, 7·480/120) = (36, 28).
  const std::size_t i = 7 * 160 + 9;
  EXPECT_FLOAT_EQ(preview.xyz[3 * i], 36.0F);
  EXPECT_FLOAT_EQ(preview.xyz[3 * i + 1], 28.0F);
  EXPECT_FLOAT_EQ(preview.xyz[3 * i + 2], 11.0F);
  EXPECT_EQ(preview.rgb[i], 28036U);
  EXPECT_THROW((void)makePreview(cloud, base_from_camera, 0), std::invalid_argument);
}

TEST(CameraCloud, NearlyIdenticalCountsDifferingPixels) {
  grasp::OrganizedCloud a = gridCloud(10, 10);
  grasp::OrganizedCloud b = a;
  EXPECT_TRUE(nearlyIdentical(a, b, 0.001, 0.99));
  b.points[0].z() += 0.5F;
  EXPECT_TRUE(nearlyIdentical(a, b, 0.001, 0.99));   // 1 of 100 may differ
  b.points[1] = Eigen::Vector3f::Constant(std::nanf(""));
  EXPECT_FALSE(nearlyIdentical(a, b, 0.001, 0.99));  // 2 may not
  EXPECT_FALSE(nearlyIdentical(a, gridCloud(10, 9), 0.001, 0.5));
}

}  // namespace
}  // namespace pats::executor
