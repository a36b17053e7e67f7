#include "pats/sim/segmentation_image.hpp"

#include <algorithm>

namespace pats::sim {
namespace {

constexpr std::uint8_t kMaskOn = 255;

std::int16_t labelOf(const SegmentationImage& image, std::string_view name) {
  const auto it = std::find(image.object_names.begin(), image.object_names.end(), name);
  if (it == image.object_names.end()) return SegmentationImage::kNoObject;
  return static_cast<std::int16_t>(it - image.object_names.begin());
}

}  // namespace

std::size_t SegmentationImage::pixelCount(std::string_view name) const {
  const auto label = labelOf(*this, name);
  if (label == kNoObject) return 0;
  return static_cast<std::size_t>(std::count(labels.begin(), labels.end(), label));
}

std::vector<std::uint8_t> SegmentationImage::mask(std::string_view name) const {
  const auto label = labelOf(*this, name);
  std::vector<std::uint8_t> out(labels.size(), 0);
  if (label == kNoObject) return out;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == label) out[i] = kMaskOn;
  }
  return out;
}

}  // namespace pats::sim
