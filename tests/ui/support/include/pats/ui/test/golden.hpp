#pragma once
/// \file
/// \brief Golden-screenshot comparison for the UI tests (OPERATOR_UI.md, "Screenshot tests").
///
/// An image matches its golden when at most `allowedFraction` of its pixels differ from the
/// golden's by more than `channelTolerance` in any channel (R, G, B, A; 0–255 each) and both
/// have the same size. On a mismatch `actual.png` and `diff.png` are written to
/// `<failure dir>/<name>/` and their paths appear in the message. With the environment variable
/// PATS_UPDATE_GOLDENS=1 the golden is (re)written from the image instead and the comparison
/// passes. Not thread-safe with respect to the files it writes; call from one thread.

#include <cstddef>
#include <string>

#include <gtest/gtest.h>
#include <QImage>

namespace pats::ui::test {

struct GoldenOptions {
  int channelTolerance = 8;        ///< largest per-channel difference still counted as equal
  double allowedFraction = 0.002;  ///< fraction of pixels (0 … 1) allowed to differ
};

/// Pixel-by-pixel difference of two images of the same size.
struct ImageDiff {
  std::size_t differingPixels = 0;  ///< pixels with a channel beyond the tolerance
  std::size_t totalPixels = 0;
  int maxChannelDelta = 0;  ///< largest per-channel difference over all pixels
  QImage visual;            ///< actual dimmed to grey, differing pixels in red (ARGB32)
  double differingFraction() const;
};

/// Compares `actual` with `expected` (both converted to ARGB32). Sizes must agree: throws
/// std::invalid_argument otherwise.
ImageDiff diffImages(const QImage& actual, const QImage& expected, int channelTolerance);

/// Where goldens live and where failures go.
struct GoldenPaths {
  std::string goldenDir;   ///< holds <name>.png
  std::string failureDir;  ///< a failure writes <failureDir>/<name>/{actual,diff}.png
  /// tests/ui/golden of the source tree; <build>/ui-golden-failures.
  static GoldenPaths defaults();
};

struct GoldenResult {
  bool passed = false;
  bool regenerated = false;  ///< PATS_UPDATE_GOLDENS=1 rewrote the golden
  ImageDiff diff;            ///< empty when the golden was missing or of another size
  std::string goldenPath;
  std::string actualPath;  ///< written on failure, else empty
  std::string diffPath;    ///< written on a same-size failure, else empty
  std::string message;     ///< what happened, with the paths of the files written
};

/// True when PATS_UPDATE_GOLDENS is set to 1 (or "true", "yes", "on").
bool updateGoldensRequested();

/// Compares `actual` with the golden `name` (letters, digits, '_', '-' only; else
/// std::invalid_argument). A missing golden is a failure unless regeneration is requested.
GoldenResult compareWithGolden(const QImage& actual, const std::string& name,
                               const GoldenOptions& options = {},
                               const GoldenPaths& paths = GoldenPaths::defaults());

/// GoogleTest form: EXPECT_TRUE(matchesGolden(image, "cloud_view"));
::testing::AssertionResult matchesGolden(const QImage& actual, const std::string& name,
                                         const GoldenOptions& options = {},
                                         const GoldenPaths& paths = GoldenPaths::defaults());

/// Fraction (0 … 1) of pixels whose colour differs from `background` by more than
/// `channelTolerance` in R, G or B: the "is anything drawn at all" check beside a golden.
double nonBackgroundFraction(const QImage& image, QRgb background, int channelTolerance = 8);

}  // namespace pats::ui::test
