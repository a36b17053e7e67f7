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

/// Runs the job; returns the exit code (non-zero when any input failed).
int runMapJob(const MapJob& job);

/// A grid of rows "image | map" (each scaled to a common height) for a newcomer to open.
cv::Mat contactSheet(const std::vector<std::pair<cv::Mat, cv::Mat>>& pairs);

}  // namespace pats::cli
