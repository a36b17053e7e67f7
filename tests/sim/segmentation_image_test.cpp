#include "pats/sim/segmentation_image.hpp"

#include <gtest/gtest.h>

namespace pats::sim {
namespace {

TEST(SegmentationImage, CountsAndMasksByName) {
  SegmentationImage image;
  image.width = 3;
  image.height = 2;
  image.object_names = {"cup", "box"};
  image.labels = {0, 1, 1, SegmentationImage::kNoObject, 1, 0};
  EXPECT_EQ(image.pixelCount("cup"), 2U);
  EXPECT_EQ(image.pixelCount("box"), 3U);
  EXPECT_EQ(image.pixelCount("bottle"), 0U);
  EXPECT_EQ(image.mask("cup"), (std::vector<std::uint8_t>{255, 0, 0, 0, 0, 255}));
  EXPECT_EQ(image.mask("bottle"), std::vector<std::uint8_t>(6, 0));
}

}  // namespace
}  // namespace pats::sim
