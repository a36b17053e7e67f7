#pragma once
/// \file
/// \brief Atomic partition: watershed of the gradient by hill climbing (ALGORITHMS.md §1.3).

#include <opencv2/core.hpp>

namespace pats::vision {

/// Basin label image (CV_32S, labels 0 … count−1 in raster order of their first pixel).
struct AtomicPartition {
  cv::Mat1i labels;
  int count = 0;
};

/// Watershed by hill climbing (Roerdink & Meijster), O(n), 4-connected, every pixel labelled
/// (no watershed lines). Each pixel descends to its lowest strictly lower neighbour (ties: up,
/// left, right, down). Plateaus are resolved deterministically: a plateau pixel without a lower
/// neighbour flows towards the geodesically nearest plateau pixel that has one (breadth-first,
/// seeds in raster order); a plateau with no exit is a regional minimum and forms one basin.
/// Throws std::invalid_argument for an empty image.
AtomicPartition watershed(const cv::Mat1f& gradient);

}  // namespace pats::vision
