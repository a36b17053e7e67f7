#pragma once
/// \file
/// \brief The binary partition tree of an image: leaves are atomic segments (watershed basins),
/// every inner node is the merge of its two children. Immutable after construction; all const
/// queries are thread-safe.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

namespace pats::vision {

/// Index of a tree node. Leaves are 0 … leafCount()−1, inner nodes follow in merge order, so a
/// parent always has a larger id than its children and the root is nodeCount()−1.
using NodeId = std::int32_t;
inline constexpr NodeId kNoNode = -1;

/// Diagonal-Gaussian colour statistics of a segment in CIE-Lab (L in [0,100], a, b ≈ [−127,127]).
struct LabStats {
  std::array<float, 3> mean{};   ///< µ per channel (L, a, b)
  std::array<float, 3> sigma{};  ///< maximum-likelihood standard deviation per channel
};

/// What the tree needs to know about each leaf; computed by the tree foundation scan.
struct LeafInfo {
  double area = 0;    ///< pixels
  double border = 0;  ///< pixel edges on the image border (B of the PaTS paper)
  cv::Rect box;       ///< bounding box in pixels
  LabStats stats;
  /// Raw sums (Σx, Σx² per channel) so inner nodes pool exactly; zero when not known.
  std::array<double, 3> sum{};
  std::array<double, 3> sumSq{};
};

/// One agglomeration step: nodes `a` and `b` merged at distance `distance`; the new node gets the
/// next free id.
struct Merge {
  NodeId a = kNoNode;
  NodeId b = kNoNode;
  double distance = 0;  ///< RaDiG D = log ω + log δ + log η (can be negative)
};

class PartitionTree {
 public:
  PartitionTree() = default;

  /// Builds the tree from the leaf label image (CV_32S, values 0 … leaves.size()−1), per-leaf
  /// information and exactly leaves.size()−1 merges (a single root). Throws std::invalid_argument
  /// when the merges do not form one binary tree over the leaves.
  PartitionTree(cv::Mat1i leafLabels, std::vector<LeafInfo> leaves, std::span<const Merge> merges);

  /// Leaf information computed directly from a label image (and an optional CV_32FC3 Lab image
  /// of the same size for the statistics). For hand-built trees and for tests.
  static std::vector<LeafInfo> leafInfoFromLabels(const cv::Mat1i& labels, int leafCount,
                                                  const cv::Mat& lab = cv::Mat());

  int width() const { return labels_.cols; }
  int height() const { return labels_.rows; }
  int leafCount() const { return leafCount_; }
  int nodeCount() const { return static_cast<int>(parent_.size()); }
  NodeId root() const { return nodeCount() - 1; }
  bool isLeaf(NodeId n) const { return n < leafCount_; }
  bool valid(NodeId n) const { return n >= 0 && n < nodeCount(); }

  /// Leaf label image (CV_32S, the image's size).
  const cv::Mat1i& leafLabels() const { return labels_; }
  /// Leaf containing pixel column u, row v; kNoNode outside the image.
  NodeId leafAt(int u, int v) const;

  NodeId parent(NodeId n) const { return parent_[n]; }                     ///< kNoNode for the root
  std::array<NodeId, 2> children(NodeId n) const { return children_[n]; }  ///< kNoNode for leaves
  NodeId sibling(NodeId n) const;                                          ///< kNoNode for the root
  double area(NodeId n) const { return area_[n]; }                         ///< pixels
  double borderLength(NodeId n) const { return border_[n]; }  ///< pixel edges on the image border
  /// D at which the node's children merged; 0 for leaves (use isLeaf()).
  double mergeDistance(NodeId n) const { return distance_[n]; }
  /// Max-corrected altitude: max(D, children's altitudes); monotone towards the root. Leaves get
  /// the lowest merge distance of the tree (the floor of the hierarchy).
  double altitude(NodeId n) const { return altitude_[n]; }
  const LabStats& stats(NodeId n) const { return stats_[n]; }
  const cv::Rect& boundingBox(NodeId n) const { return box_[n]; }
  /// Depth (root = 0).
  int depth(NodeId n) const;

  /// n, parent(n), …, root.
  std::vector<NodeId> pathToRoot(NodeId n) const;
  /// True when `node` lies in the subtree of `ancestor` (a node contains itself). O(1).
  bool contains(NodeId ancestor, NodeId node) const {
    return leafBegin_[ancestor] <= leafBegin_[node] && leafEnd_[node] <= leafEnd_[ancestor];
  }
  /// Leaves of the subtree, as a range of leafOrder().
  std::pair<int, int> leafRange(NodeId n) const { return {leafBegin_[n], leafEnd_[n]}; }
  /// Leaves in depth-first order: every subtree is a contiguous run.
  const std::vector<NodeId>& leafOrder() const { return leafOrder_; }
  /// Position of a leaf in leafOrder().
  int leafRank(NodeId leaf) const { return leafRank_[leaf]; }

  /// Binary mask (CV_8U, 255 inside) of the node; the image's size.
  cv::Mat1b mask(NodeId n) const;
  /// Sets `value` in `mask` (CV_8U, image size) on every pixel of the node, scanning only the
  /// node's bounding box.
  void paint(NodeId n, cv::Mat1b& mask, uchar value) const;
  /// Outer contours of the node (OpenCV polygons, pixel coordinates).
  std::vector<std::vector<cv::Point>> contour(NodeId n) const;

 private:
  void computeLeafOrder();

  cv::Mat1i labels_;
  int leafCount_ = 0;
  std::vector<NodeId> parent_;
  std::vector<std::array<NodeId, 2>> children_;
  std::vector<double> area_, border_, distance_, altitude_;
  std::vector<LabStats> stats_;
  std::vector<cv::Rect> box_;
  std::vector<int> leafBegin_, leafEnd_, leafRank_;
  std::vector<NodeId> leafOrder_;
};

}  // namespace pats::vision
