#pragma once
/// \file
/// \brief `pats saliency` and `pats ucm` share one loop: read each image, segment it, write a map.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/vision/segmenter.hpp"

namespace pats::cli {

struct MapJob {
  std::vector<std::string> inputs;
  std::filesystem::path outDir;
  std::filesystem::path sheet;  ///< optional contact sheet (image beside map), empty = none
  pats::vision::SegmenterOptions options;
  std::string label;  ///< progress label
  /// Turns a segmentation into the 8-bit map to write.
  std::function<cv::Mat1b(const pats::vision::Segmentation&)> render;
};

/// The map an input is written to: DIR/<stem>.png.
std::filesystem::path mapPath(const std::filesystem::path& outDir,
                              const std::filesystem::path& input);

/// One "pats: ..." line per input whose map another input writes too (a/x.jpg and b/x.png both
/// make DIR/x.png) or whose map would overwrite the input itself; empty when there is none.
std::string outputCollisions(const std::vector<std::filesystem::path>& inputs,
                             const std::filesystem::path& outDir);

/// Runs the job; returns the exit code: 1 when some inputs were unreadable (the others are
/// written), 2 when nothing was done (colliding outputs, checked before any work) or a write
/// failed (the job stops at the first: a full disk or a read-only folder fails every write).
int runMapJob(const MapJob& job);

/// A grid of rows "image | map" (each scaled to a common height) for a newcomer to open.
cv::Mat contactSheet(const std::vector<std::pair<cv::Mat, cv::Mat>>& pairs);

}  // namespace pats::cli
