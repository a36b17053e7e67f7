// The held object's box from the camera's points: its top when it is seen and when a shelf
// board in front of it hides it.
#include <gtest/gtest.h>

#include "pats/executor/task_planner.hpp"

namespace pats::executor {
namespace {

constexpr int kSize = 20;
constexpr double kPixel = 0.01;  // m between neighbouring points at the object's depth

// Camera looking along base +x (camera z → base x, camera y → base −z, camera x → base −y).
Eigen::Isometry3d baseFromCamera() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = -Eigen::Vector3d::UnitY();
  t.linear().col(1) = -Eigen::Vector3d::UnitZ();
  t.linear().col(2) = Eigen::Vector3d::UnitX();
  return t;
}

// Rows 10–19, columns 5–14: the object at depth 1 m, base z from 0 down to −0.09 m. Above it
// (rows 0–9) either a nearer occluder at base z 0.2 m (a board's front edge) or the far wall.
struct Scene {
  CameraCloud cloud;
  std::vector<std::uint8_t> mask;
};

Scene makeScene(bool occluded) {
  Scene s;
  s.cloud.cloud.width = kSize;
  s.cloud.cloud.height = kSize;
  s.cloud.cloud.points.resize(kSize * kSize);
  s.mask.assign(kSize * kSize, 0);
  for (int v = 0; v < kSize; ++v) {
    for (int u = 0; u < kSize; ++u) {
      const std::size_t i = s.cloud.cloud.index(u, v);
      const float x = static_cast<float>((u - 10) * kPixel);
      if (v >= 10 && u >= 5 && u < 15) {
        s.cloud.cloud.points[i] = Eigen::Vector3f(x, static_cast<float>((v - 10) * kPixel), 1.0F);
        s.mask[i] = 1;
      } else if (v < 10 && occluded) {
        s.cloud.cloud.points[i] = Eigen::Vector3f(x, -0.2F, 0.9F);
      } else {
        s.cloud.cloud.points[i] = Eigen::Vector3f(x, static_cast<float>((v - 10) * kPixel), 1.5F);
      }
    }
  }
  return s;
}

double boxTop(const Scene& s) {
  const Eigen::Vector3d grasp_point(1.0, 0.0, -0.045);
  const auto [pose, half] = objectBox(s.cloud, s.mask, baseFromCamera(), grasp_point, Eigen::Vector3d::UnitX(),
                                      0.06, 0.005, 0.02, 0.05);
  EXPECT_GT(half.z(), 0.0);
  return pose.translation().z() + half.z();
}

TEST(ObjectBox, ASeenTopBoundsTheBox) {
  const Scene s = makeScene(false);
  EXPECT_FALSE(occluderAboveTop(s.cloud, s.mask, baseFromCamera()).has_value());
  EXPECT_NEAR(boxTop(s), 0.0 + 0.005, 1e-3);  // the top row (2 % robust tail) plus the margin
}

TEST(ObjectBox, AHiddenTopReachesUpToBelowTheOccluder) {
  const Scene s = makeScene(true);
  const auto occluder = occluderAboveTop(s.cloud, s.mask, baseFromCamera());
  ASSERT_TRUE(occluder.has_value());
  EXPECT_NEAR(*occluder, 0.2, 1e-6);
  EXPECT_NEAR(boxTop(s), 0.2 - 0.05, 1e-3);  // the reserve below the occluder, margin included
}

TEST(ObjectBox, AFewHiddenColumnsAreTheRimOfWhatStandsInFront) {
  Scene s = makeScene(false);
  // Only columns 5–7 (3 of 10) hidden: not enough.
  for (int v = 0; v < 10; ++v) {
    for (int u = 5; u < 8; ++u) s.cloud.cloud.points[s.cloud.cloud.index(u, v)] = Eigen::Vector3f(0.0F, -0.2F, 0.9F);
  }
  EXPECT_FALSE(occluderAboveTop(s.cloud, s.mask, baseFromCamera()).has_value());
  // A mask that does not match the cloud is no evidence either.
  EXPECT_FALSE(occluderAboveTop(s.cloud, std::vector<std::uint8_t>(3, 1), baseFromCamera()).has_value());
}

}  // namespace
}  // namespace pats::executor
