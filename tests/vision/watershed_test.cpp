#include <gtest/gtest.h>

#include "pats/vision/watershed.hpp"

namespace pats::vision {
namespace {

TEST(Watershed, TwoValleysGiveTwoBasins) {
  // |x − 2| and |x − 7| valleys along a row, a ridge at x = 4/5.
  cv::Mat1f g(3, 10);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 10; ++x)
      g(y, x) = static_cast<float>(std::min(std::abs(x - 2), std::abs(x - 7)) * 10 + y);
  const AtomicPartition a = watershed(g);
  ASSERT_EQ(a.count, 2);
  EXPECT_EQ(a.labels(0, 0), 0);
  EXPECT_EQ(a.labels(2, 9), 1);
  EXPECT_EQ(a.labels(1, 3), 0);
  EXPECT_EQ(a.labels(1, 6), 1);
}

TEST(Watershed, ConstantImageIsOneBasin) {
  const AtomicPartition a = watershed(cv::Mat1f(7, 9, 3.0f));
  EXPECT_EQ(a.count, 1);
  EXPECT_EQ(cv::countNonZero(a.labels), 0);
}

TEST(Watershed, PlateauDrainsToItsExit) {
  // A flat plateau (value 5) in columns 0–5 with one exit at its right end into a valley
  // (value 1) at column 9; another minimum sits in the top-left corner below the plateau level.
  cv::Mat1f g(5, 10, 5.0f);
  for (int y = 0; y < 5; ++y) {
    for (int x = 6; x < 10; ++x) g(y, x) = static_cast<float>(10 - x);
  }
  g(0, 0) = 0.0f;  // a pit at the plateau's far end
  const AtomicPartition a = watershed(g);
  ASSERT_EQ(a.count, 2);
  // Pixels next to the pit fall into it; pixels near the exit flow into the valley.
  EXPECT_EQ(a.labels(0, 1), a.labels(0, 0));
  EXPECT_EQ(a.labels(4, 5), a.labels(2, 9));
  EXPECT_NE(a.labels(0, 0), a.labels(2, 9));
}

TEST(Watershed, PlateauMinimumIsOneBasinAndDeterministic) {
  cv::Mat1f g(6, 6, 9.0f);
  g(cv::Rect(1, 1, 2, 2)) = 1.0f;  // flat minimum of four pixels
  g(cv::Rect(4, 4, 2, 2)) = 2.0f;  // another
  const AtomicPartition a = watershed(g);
  const AtomicPartition b = watershed(g);
  EXPECT_EQ(a.count, 2);
  EXPECT_EQ(cv::countNonZero(a.labels != b.labels), 0);
  EXPECT_EQ(a.labels(1, 1), a.labels(2, 2));
  EXPECT_EQ(a.labels(4, 4), a.labels(5, 5));
  EXPECT_EQ(a.labels(0, 0), 0);  // raster order of the first pixel
}

TEST(Watershed, RejectsEmpty) { EXPECT_THROW(watershed(cv::Mat1f()), std::invalid_argument); }

}  // namespace
}  // namespace pats::vision
