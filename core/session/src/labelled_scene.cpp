#include "pats/session/labelled_scene.hpp"

#include <set>

namespace pats::session {

namespace {
constexpr int kRedShift = 16;
constexpr int kGreenShift = 8;
constexpr std::uint32_t kChannelMask = 0xff;
}  // namespace

cv::Mat1b LabelledScene::objectMask(int k) const {
  cv::Mat1b out(labels.size(), uchar{0});
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (l[x] >= 0 && l[x] / kMosdLabelsPerObject == k) o[x] = 255;
  }
  return out;
}

LabelledScene labelledSceneFromCloud(const common::OrganizedCloud& cloud, const std::string& name) {
  if (cloud.height <= 1)
    throw common::PcdError(name + ": the cloud is not organized (HEIGHT is 1); no image to make");
  if (cloud.labels.size() != cloud.size())
    throw common::PcdError(name + ": needs a 4-byte integer 'label' field");
  if (cloud.rgb.size() != cloud.size())
    throw common::PcdError(name + ": needs a 4-byte 'rgba' or 'rgb' field");
  LabelledScene scene;
  scene.image.create(cloud.height, cloud.width);
  scene.labels.create(cloud.height, cloud.width);
  std::set<int> objects;
  for (int v = 0; v < cloud.height; ++v) {
    cv::Vec3b* img = scene.image.ptr<cv::Vec3b>(v);
    int* lab = scene.labels.ptr<int>(v);
    for (int u = 0; u < cloud.width; ++u) {
      const std::size_t i = cloud.index(u, v);
      const std::uint32_t c = cloud.rgb[i];
      img[u] = cv::Vec3b(static_cast<uchar>(c & kChannelMask),
                         static_cast<uchar>((c >> kGreenShift) & kChannelMask),
                         static_cast<uchar>((c >> kRedShift) & kChannelMask));
      const auto l = static_cast<std::int32_t>(cloud.labels[i]);
      lab[u] = l;
      if (l / kMosdLabelsPerObject >= kMosdFirstObject) objects.insert(l / kMosdLabelsPerObject);
    }
  }
  scene.objects.assign(objects.begin(), objects.end());
  return scene;
}

}  // namespace pats::session
