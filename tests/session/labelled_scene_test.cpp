#include "pats/session/labelled_scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/core.hpp>

namespace pats::session {
namespace {

const std::string kMosd = std::string(PATS_SHARED_DATA_DIR) + "/rgbd/pcl_mosd";

common::OrganizedCloud cloudOf(int width, int height, bool labels, bool rgb) {
  common::OrganizedCloud c;
  c.width = width;
  c.height = height;
  c.points.assign(c.size(), common::CloudPoint{1, 2, 3});
  if (labels) c.labels.assign(c.size(), 25);
  if (rgb) c.rgb.assign(c.size(), 0x102030u);
  return c;
}

TEST(LabelledScene, NeedsAnOrganizedCloudWithLabelsAndColour) {
  EXPECT_THROW(labelledSceneFromCloud(cloudOf(2, 1, true, true)), common::PcdError);
  EXPECT_THROW(labelledSceneFromCloud(cloudOf(1, 2, true, false)), common::PcdError);
  EXPECT_THROW(labelledSceneFromCloud(cloudOf(1, 2, false, true)), common::PcdError);
  const LabelledScene scene = labelledSceneFromCloud(cloudOf(1, 2, true, true));
  EXPECT_EQ(scene.image(1, 0), cv::Vec3b(0x30, 0x20, 0x10));  // BGR of 0x00RRGGBB
  EXPECT_EQ(scene.objects, std::vector<int>{2});
}

TEST(LabelledScene, TheMosdCloudsReadAsLabelledScenes) {
  for (const char* file : {"test0.pcd", "test16.pcd", "test24.pcd", "test31.pcd", "test35.pcd"}) {
    SCOPED_TRACE(file);
    const std::string path = kMosd + "/" + file;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not there";
    const LabelledScene scene = labelledSceneFromCloud(common::readPcd(path), path);
    EXPECT_EQ(scene.image.size(), cv::Size(640, 480));
    ASSERT_FALSE(scene.objects.empty());
    EXPECT_GE(scene.objects.front(), kMosdFirstObject);
    int objectPixels = 0;
    for (int k : scene.objects) {
      const int area = cv::countNonZero(scene.objectMask(k));
      EXPECT_GT(area, 0);
      objectPixels += area;
    }
    EXPECT_LT(objectPixels, 640 * 480);
    // The image is not blank.
    cv::Scalar mean, stddev;
    cv::meanStdDev(scene.image, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);
  }
}

}  // namespace
}  // namespace pats::session
