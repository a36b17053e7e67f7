#pragma once
/// \file
/// \brief Tree foundation: one raster scan over the atomic partition gives per-segment area,
/// Lab statistics and image-border length, and the boundary elements between adjacent
/// segments with their L2-approximated length (ALGORITHMS.md §1.4).

#include <vector>

#include <opencv2/core.hpp>

#include "pats/vision/partition_tree.hpp"

namespace pats::vision {

/// Length a unit pixel edge counts when it belongs to a diagonal staircase: in both 2×2 blocks
/// the edge borders, one of its two pixels carries the label of its diagonal neighbour. This is
/// the reading that reproduces the RaDiG paper's Fig. 4 (two shapes of L1 length 12 measure
/// 8.49 and 10.82).
inline constexpr double kDiagonalEdgeLength = 0.70710678118654752;

/// A boundary element between atomic segments a < b.
struct Boundary {
  NodeId a = kNoNode;
  NodeId b = kNoNode;
  double length = 0;  ///< L2-approximated length in pixels
};

/// The region adjacency graph of an atomic partition. Planar; mean degree < 6.
struct RegionGraph {
  std::vector<LeafInfo> leaves;      ///< per atomic segment
  std::vector<Boundary> boundaries;  ///< each adjacent pair once, a < b, in scan order
};

/// One raster scan over `labels` (CV_32S, 0 … count−1) and `lab` (CV_32FC3, same size).
/// Throws std::invalid_argument on size or type mismatch or a label out of range.
RegionGraph buildRegionGraph(const cv::Mat1i& labels, int count, const cv::Mat3f& lab);

}  // namespace pats::vision
