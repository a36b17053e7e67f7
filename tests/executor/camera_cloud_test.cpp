#include "pats/executor/camera_cloud.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/pose_conversion.hpp"
#include "pats/comms/time_conversion.hpp"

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

TEST(CameraCloud, StampsAreExactNanoseconds) {
  comms::msg::Time t{};
  t.sec_ = 1765000000;
  t.nanosec_ = 123456789;
  EXPECT_EQ(stampNanoseconds(t), 1765000000123456789LL);
}

TEST(CameraCloud, ConvertsAPointCloud2AndRejectsAMalformedOne) {
  const grasp::OrganizedCloud source = gridCloud(4, 3);
  std::vector<float> xyz;
  for (const auto& p : source.points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  xyz[3] = std::nanf("");
  const comms::CloudView view{4, 3, xyz, source.rgb};
  const auto stamp = comms::Clock::now();
  auto message = comms::toPointCloud2(view, stamp, "camera_optical");
  const auto cloud = toCameraCloud(*message);
  EXPECT_EQ(cloud->frameId, "camera_optical");
  EXPECT_EQ(cloud->stampNs, stampNanoseconds(message->header_.stamp_));
  EXPECT_EQ(cloud->cloud.width, 4);
  EXPECT_EQ(cloud->cloud.height, 3);
  EXPECT_FALSE(cloud->cloud.points[1].allFinite());
  EXPECT_FLOAT_EQ(cloud->cloud.points[6].x(), 2.0F);
  EXPECT_EQ(cloud->cloud.rgb[6], 1002U);
  message->data_._length = 10;  // truncated
  EXPECT_THROW((void)toCameraCloud(*message), comms::MessageError);
}

TEST(CameraCloud, PreviewKeepsTheDocumentedPixelMappingAndTransforms) {
  const grasp::OrganizedCloud cloud = gridCloud(640, 480);
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  base_from_camera.translation() = Eigen::Vector3d(0.0, 0.0, 10.0);
  const comms::OrganizedCloud preview = makePreview(cloud, base_from_camera, 4);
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

TEST(CameraCloud, CameraPoseFromTfStatic) {
  comms::Message<comms::msg::TFMessage> tf;
  comms::allocateStructSequence(tf->transforms_, 2);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-0.7, 0.0, 1.2);
  auto& other = tf->transforms_._buffer[0];
  comms::assignString(other.header_.frame_id_, "base");
  comms::assignString(other.child_frame_id_, "table");
  other.transform_ = comms::toTransformMsg(Eigen::Isometry3d::Identity());
  auto& camera = tf->transforms_._buffer[1];
  comms::assignString(camera.header_.frame_id_, "base");
  comms::assignString(camera.child_frame_id_, "camera_optical");
  camera.transform_ = comms::toTransformMsg(pose);
  const auto found = cameraPoseFromTf(*tf, "camera_optical");
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(found->isApprox(pose));
  EXPECT_FALSE(cameraPoseFromTf(*tf, "somewhere_else").has_value());
  camera.transform_.rotation_.w_ = std::nan("");
  EXPECT_THROW((void)cameraPoseFromTf(*tf, "camera_optical"), comms::MessageError);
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
