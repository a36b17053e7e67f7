// The golden-screenshot comparison itself: identical images pass, a difference beyond the
// tolerance on more than the allowed fraction fails and leaves actual.png and diff.png, the
// regenerate switch rewrites the golden.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <QImage>

#include "pats/ui/test/golden.hpp"

namespace pats::ui::test {
namespace {

namespace fs = std::filesystem;

/// A 40×30 gradient: every pixel different, so an off-by-one in indexing shows.
QImage pattern() {
  QImage image(40, 30, QImage::Format_ARGB32);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) image.setPixel(x, y, qRgb(x * 6, y * 8, 100));
  }
  return image;
}

/// Adds `delta` to the red channel of the first `count` pixels in row-major order.
QImage withRedOffset(QImage image, int count, int delta) {
  for (int i = 0; i < count; ++i) {
    const int x = i % image.width();
    const int y = i / image.width();
    const QRgb p = image.pixel(x, y);
    image.setPixel(x, y, qRgb(qRed(p) + delta, qGreen(p), qBlue(p)));
  }
  return image;
}

class GoldenTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::path(PATS_BINARY_DIR) / "ui-golden-selftest" / info->name();
    fs::remove_all(root_);
    paths_ = {(root_ / "golden").string(), (root_ / "failures").string()};
    unsetenv("PATS_UPDATE_GOLDENS");
  }
  void TearDown() override { unsetenv("PATS_UPDATE_GOLDENS"); }
  void writeGolden(const QImage& image) {
    fs::create_directories(paths_.goldenDir);
    ASSERT_TRUE(image.save(QString::fromStdString(paths_.goldenDir + "/probe.png")));
  }

  fs::path root_;
  GoldenPaths paths_;
  GoldenOptions options_{.channelTolerance = 8, .allowedFraction = 0.01};
};

TEST_F(GoldenTest, IdenticalImagePasses) {
  writeGolden(pattern());
  const GoldenResult result = compareWithGolden(pattern(), "probe", options_, paths_);
  EXPECT_TRUE(result.passed) << result.message;
  EXPECT_EQ(result.diff.differingPixels, 0u);
  EXPECT_EQ(result.diff.maxChannelDelta, 0);
  EXPECT_FALSE(fs::exists(root_ / "failures"));
}

TEST_F(GoldenTest, DifferenceWithinToleranceOrFractionPasses) {
  writeGolden(pattern());
  // Every pixel off by the tolerance itself: still equal.
  EXPECT_TRUE(matchesGolden(withRedOffset(pattern(), 1200, 8), "probe", options_, paths_));
  // 12 of 1200 pixels (1 %) far off: exactly the allowed fraction.
  EXPECT_TRUE(matchesGolden(withRedOffset(pattern(), 12, 60), "probe", options_, paths_));
}

TEST_F(GoldenTest, OneChannelBeyondToleranceOnTooManyPixelsFailsAndWritesFiles) {
  writeGolden(pattern());
  const GoldenResult result =
      compareWithGolden(withRedOffset(pattern(), 13, 9), "probe", options_, paths_);
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.diff.differingPixels, 13u);
  EXPECT_EQ(result.diff.maxChannelDelta, 9);
  ASSERT_TRUE(fs::exists(result.actualPath)) << result.message;
  ASSERT_TRUE(fs::exists(result.diffPath)) << result.message;
  EXPECT_NE(result.message.find(result.actualPath), std::string::npos);
  EXPECT_NE(result.message.find(result.diffPath), std::string::npos);

  const QImage actual(QString::fromStdString(result.actualPath));
  EXPECT_EQ(actual.pixel(0, 0), withRedOffset(pattern(), 13, 9).pixel(0, 0));
  const QImage diff(QString::fromStdString(result.diffPath));
  ASSERT_EQ(diff.size(), pattern().size());
  EXPECT_GT(qRed(diff.pixel(12, 0)), 100);  // differing: red
  EXPECT_EQ(qGreen(diff.pixel(12, 0)), 0);
  EXPECT_EQ(qRed(diff.pixel(13, 0)), qGreen(diff.pixel(13, 0)));  // equal: grey
  EXPECT_FALSE(matchesGolden(withRedOffset(pattern(), 13, 9), "probe", options_, paths_));
}

TEST_F(GoldenTest, MissingGoldenOrOtherSizeFailsWithActualWritten) {
  GoldenResult result = compareWithGolden(pattern(), "probe", options_, paths_);
  EXPECT_FALSE(result.passed);
  EXPECT_TRUE(fs::exists(result.actualPath)) << result.message;
  EXPECT_NE(result.message.find("PATS_UPDATE_GOLDENS"), std::string::npos);

  writeGolden(pattern().copy(0, 0, 20, 30));
  result = compareWithGolden(pattern(), "probe", options_, paths_);
  EXPECT_FALSE(result.passed);
  EXPECT_NE(result.message.find("40x30"), std::string::npos) << result.message;
  EXPECT_TRUE(fs::exists(result.actualPath));
}

TEST_F(GoldenTest, RegenerateSwitchRewritesGolden) {
  writeGolden(pattern());
  const QImage changed = withRedOffset(pattern(), 600, 100);
  setenv("PATS_UPDATE_GOLDENS", "1", 1);
  const GoldenResult regenerated = compareWithGolden(changed, "probe", options_, paths_);
  EXPECT_TRUE(regenerated.passed);
  EXPECT_TRUE(regenerated.regenerated);
  unsetenv("PATS_UPDATE_GOLDENS");
  const GoldenResult after = compareWithGolden(changed, "probe", options_, paths_);
  EXPECT_TRUE(after.passed) << after.message;
  EXPECT_FALSE(after.regenerated);
  EXPECT_FALSE(compareWithGolden(pattern(), "probe", options_, paths_).passed);
}

TEST_F(GoldenTest, SwitchValues) {
  setenv("PATS_UPDATE_GOLDENS", "0", 1);
  EXPECT_FALSE(updateGoldensRequested());
  setenv("PATS_UPDATE_GOLDENS", "yes", 1);
  EXPECT_TRUE(updateGoldensRequested());
}

TEST_F(GoldenTest, BadNameOrSizeIsAnError) {
  EXPECT_THROW(compareWithGolden(pattern(), "../escape", options_, paths_), std::invalid_argument);
  EXPECT_THROW(diffImages(pattern(), pattern().copy(0, 0, 10, 10), 0), std::invalid_argument);
}

TEST_F(GoldenTest, NonBackgroundFraction) {
  QImage image(10, 10, QImage::Format_ARGB32);
  image.fill(qRgb(20, 20, 30));
  EXPECT_DOUBLE_EQ(nonBackgroundFraction(image, qRgb(20, 20, 30)), 0.0);
  for (int x = 0; x < 10; ++x) image.setPixel(x, 4, qRgb(200, 20, 30));
  EXPECT_DOUBLE_EQ(nonBackgroundFraction(image, qRgb(20, 20, 30)), 0.1);
}

}  // namespace
}  // namespace pats::ui::test
