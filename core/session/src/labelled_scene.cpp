#include "pats/session/labelled_scene.hpp"

#include <set>

namespace pats::session {

namespace {
constexpr int kColourBytes = 4;
constexpr int kLabelBytes = 4;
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

LabelledScene labelledSceneFromCloud(const PcdCloud& cloud, const std::string& name) {
  if (!cloud.organized())
    throw PcdError(name + ": the cloud is not organized (HEIGHT is 1); no image to make");
  const PcdField* label = cloud.field("label");
  if (!label || label->size != kLabelBytes || label->type == 'F' || label->count != 1)
    throw PcdError(name + ": needs a 4-byte integer 'label' field");
  const PcdField* colour = cloud.field("rgba");
  if (!colour) colour = cloud.field("rgb");
  if (!colour || colour->size != kColourBytes || colour->count != 1)
    throw PcdError(name + ": needs a 4-byte 'rgba' or 'rgb' field");
  LabelledScene scene;
  scene.image.create(cloud.height, cloud.width);
  scene.labels.create(cloud.height, cloud.width);
  std::set<int> objects;
  for (int v = 0; v < cloud.height; ++v) {
    cv::Vec3b* img = scene.image.ptr<cv::Vec3b>(v);
    int* lab = scene.labels.ptr<int>(v);
    for (int u = 0; u < cloud.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * cloud.width + u;
      const std::uint32_t c = cloud.value<std::uint32_t>(i, *colour);
      img[u] = cv::Vec3b(static_cast<uchar>(c & kChannelMask),
                         static_cast<uchar>((c >> kGreenShift) & kChannelMask),
                         static_cast<uchar>((c >> kRedShift) & kChannelMask));
      const std::int32_t l = label->type == 'U'
                                 ? static_cast<std::int32_t>(cloud.value<std::uint32_t>(i, *label))
                                 : cloud.value<std::int32_t>(i, *label);
      lab[u] = l;
      if (l / kMosdLabelsPerObject >= kMosdFirstObject) objects.insert(l / kMosdLabelsPerObject);
    }
  }
  scene.objects.assign(objects.begin(), objects.end());
  return scene;
}

}  // namespace pats::session
