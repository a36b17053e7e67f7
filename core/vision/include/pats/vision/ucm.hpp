#pragma once
/// \file
/// \brief Ultrametric contour map from the tree's max-corrected altitudes.

#include <opencv2/core.hpp>

#include "pats/vision/partition_tree.hpp"

namespace pats::vision {

/// 8-bit UCM, image size: each pixel carries the largest altitude of the lowest common ancestor
/// of its leaf and its right / lower neighbour's leaf, scaled linearly from the leaf floor (0) to
/// the root's altitude (255). Inside a leaf: 0.
cv::Mat1b renderUcm(const PartitionTree& tree);

}  // namespace pats::vision
