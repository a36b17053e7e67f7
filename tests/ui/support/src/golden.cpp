#include "pats/ui/test/golden.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace pats::ui::test {
namespace {

namespace fs = std::filesystem;

int channelDelta(QRgb a, QRgb b) {
  const int dr = std::abs(qRed(a) - qRed(b));
  const int dg = std::abs(qGreen(a) - qGreen(b));
  const int db = std::abs(qBlue(a) - qBlue(b));
  const int da = std::abs(qAlpha(a) - qAlpha(b));
  return std::max({dr, dg, db, da});
}

void checkName(const std::string& name) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
  if (!ok) {
    throw std::invalid_argument("golden name '" + name +
                                "' must be letters, digits, '_' or '-' only");
  }
}

/// Writes `image` as PNG to `path`, creating the folder. Throws std::runtime_error on failure.
void writePng(const QImage& image, const fs::path& path) {
  fs::create_directories(path.parent_path());
  if (!image.save(QString::fromStdString(path.string()), "PNG")) {
    throw std::runtime_error("cannot write " + path.string());
  }
}

QImage toArgb(const QImage& image) { return image.convertToFormat(QImage::Format_ARGB32); }

std::string sizeText(const QImage& image) {
  std::string text = std::to_string(image.width());
  text += "x";
  text += std::to_string(image.height());
  return text;
}

}  // namespace

double ImageDiff::differingFraction() const {
  return totalPixels == 0 ? 0.0
                          : static_cast<double>(differingPixels) / static_cast<double>(totalPixels);
}

ImageDiff diffImages(const QImage& actual, const QImage& expected, int channelTolerance) {
  if (actual.size() != expected.size()) {
    std::string message = "image sizes differ: ";
    message += sizeText(actual);
    message += " vs ";
    message += sizeText(expected);
    throw std::invalid_argument(message);
  }
  const QImage a = toArgb(actual);
  const QImage e = toArgb(expected);
  ImageDiff diff;
  diff.totalPixels = static_cast<std::size_t>(a.width()) * static_cast<std::size_t>(a.height());
  diff.visual = QImage(a.size(), QImage::Format_ARGB32);
  for (int y = 0; y < a.height(); ++y) {
    const auto* rowA = reinterpret_cast<const QRgb*>(a.constScanLine(y));
    const auto* rowE = reinterpret_cast<const QRgb*>(e.constScanLine(y));
    auto* rowD = reinterpret_cast<QRgb*>(diff.visual.scanLine(y));
    for (int x = 0; x < a.width(); ++x) {
      const int delta = channelDelta(rowA[x], rowE[x]);
      diff.maxChannelDelta = std::max(diff.maxChannelDelta, delta);
      if (delta > channelTolerance) {
        ++diff.differingPixels;
        rowD[x] = qRgb(std::clamp(128 + delta / 2, 0, 255), 0, 0);
      } else {
        const int grey = qGray(rowA[x]) / 3;
        rowD[x] = qRgb(grey, grey, grey);
      }
    }
  }
  return diff;
}

GoldenPaths GoldenPaths::defaults() {
  return {std::string(PATS_SOURCE_DIR) + "/tests/ui/golden",
          std::string(PATS_BINARY_DIR) + "/ui-golden-failures"};
}

bool updateGoldensRequested() {
  const char* value = std::getenv("PATS_UPDATE_GOLDENS");
  if (value == nullptr) return false;
  std::string text(value);
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text == "1" || text == "true" || text == "yes" || text == "on";
}

GoldenResult compareWithGolden(const QImage& actual, const std::string& name,
                               const GoldenOptions& options, const GoldenPaths& paths) {
  checkName(name);
  GoldenResult result;
  const fs::path golden = fs::path(paths.goldenDir) / (name + ".png");
  result.goldenPath = golden.string();
  if (actual.isNull()) {
    result.message = "golden '" + name + "': the image to compare is empty";
    return result;
  }
  if (updateGoldensRequested()) {
    writePng(toArgb(actual), golden);
    result.passed = true;
    result.regenerated = true;
    result.message = "golden '" + name + "' rewritten: " + golden.string();
    return result;
  }

  const fs::path failures = fs::path(paths.failureDir) / name;
  const auto writeActual = [&] {
    result.actualPath = (failures / "actual.png").string();
    writePng(toArgb(actual), result.actualPath);
  };
  const std::string hint = " (PATS_UPDATE_GOLDENS=1 regenerates the golden)";
  QImage expected;
  if (!fs::exists(golden) || !expected.load(QString::fromStdString(golden.string()))) {
    writeActual();
    result.message = "golden '" + name + "': no readable golden at " + golden.string() +
                     "; actual: " + result.actualPath + hint;
    return result;
  }
  if (expected.size() != actual.size()) {
    writeActual();
    result.message = "golden '" + name + "': size " + sizeText(actual) + ", golden " +
                     sizeText(expected) + "; actual: " + result.actualPath + hint;
    return result;
  }

  result.diff = diffImages(actual, expected, options.channelTolerance);
  result.passed = result.diff.differingFraction() <= options.allowedFraction;
  std::string summary = std::to_string(result.diff.differingPixels);
  summary += " of ";
  summary += std::to_string(result.diff.totalPixels);
  summary += " pixels differ by more than ";
  summary += std::to_string(options.channelTolerance);
  summary += " (fraction ";
  summary += std::to_string(result.diff.differingFraction());
  summary += ", allowed ";
  summary += std::to_string(options.allowedFraction);
  summary += "; largest channel difference ";
  summary += std::to_string(result.diff.maxChannelDelta);
  summary += ")";
  if (result.passed) {
    result.message = "golden '" + name + "' matches: " + summary;
    return result;
  }
  writeActual();
  result.diffPath = (failures / "diff.png").string();
  writePng(result.diff.visual, result.diffPath);
  result.message = "golden '" + name + "' differs: " + summary + "; golden: " + golden.string() +
                   "; actual: " + result.actualPath + "; diff: " + result.diffPath + hint;
  return result;
}

::testing::AssertionResult matchesGolden(const QImage& actual, const std::string& name,
                                         const GoldenOptions& options, const GoldenPaths& paths) {
  const GoldenResult result = compareWithGolden(actual, name, options, paths);
  if (result.passed) return ::testing::AssertionSuccess() << result.message;
  return ::testing::AssertionFailure() << result.message;
}

double nonBackgroundFraction(const QImage& image, QRgb background, int channelTolerance) {
  if (image.isNull()) return 0.0;
  const QImage a = toArgb(image);
  std::size_t count = 0;
  for (int y = 0; y < a.height(); ++y) {
    const auto* row = reinterpret_cast<const QRgb*>(a.constScanLine(y));
    for (int x = 0; x < a.width(); ++x) {
      const QRgb p = row[x];
      const int delta =
          std::max({std::abs(qRed(p) - qRed(background)), std::abs(qGreen(p) - qGreen(background)),
                    std::abs(qBlue(p) - qBlue(background))});
      if (delta > channelTolerance) ++count;
    }
  }
  return static_cast<double>(count) /
         (static_cast<double>(a.width()) * static_cast<double>(a.height()));
}

}  // namespace pats::ui::test
