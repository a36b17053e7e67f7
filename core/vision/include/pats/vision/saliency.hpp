#pragma once
/// \file
/// \brief PaTS: hierarchical saliency over a PartitionTree (ALGORITHMS.md §2).
/// Pure functions of the tree; thread-safe.

#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/vision/partition_tree.hpp"

namespace pats::vision {

/// How a (possibly negative) merge distance D becomes the non-negative contrast of S_fg.
/// The paper leaves this open; every reading is measured on ECSSD (see docs/vision.md).
enum class Contrast {
  kExpGamma,  ///< exp(γ·D) = (ω·δ·η)^γ; γ = 1/3 is the geometric mean of the three terms
  kExp,       ///< exp(D) = ω·δ·η (paper-literal product)
  kShifted,   ///< D − min D of the tree (paper-literal log domain)
  kAltitude,  ///< max-corrected altitude − its minimum
};

std::string_view toString(Contrast c);
/// Parses "exp-gamma", "exp", "shifted", "altitude"; throws std::invalid_argument otherwise.
Contrast contrastFromString(std::string_view s);

struct SaliencyOptions {
  Contrast contrast = Contrast::kExpGamma;
  double gamma = 1.0 / 3.0;  ///< exponent of kExpGamma
};

/// Per-node PaTS values and the max projection onto the pixels.
struct Saliency {
  std::vector<double> contrast;  ///< C(P,Q) used for S_fg, per node (0 for the root)
  std::vector<double> hier;      ///< S_hier per node (0 for the root)
  /// Per node: the node on its path to the root (itself included) with the largest S_hier;
  /// for a leaf this is the most salient segment of its pixels.
  std::vector<NodeId> mostSalient;
  double maxValue = 0;  ///< largest S_hier in the tree

  /// Saliency of node n's most salient ancestor (the value its pixels get).
  double valueOf(NodeId n) const { return hier[mostSalient[n]]; }
};

/// Computes S_fg, S_peri, S_hier and the running maximum in one pass down the tree.
Saliency computeSaliency(const PartitionTree& tree, const SaliencyOptions& options = {});

/// The planar saliency map, 8-bit, image size, 255 = most salient (values scaled by maxValue).
cv::Mat1b renderSaliency(const PartitionTree& tree, const Saliency& saliency);

/// Most salient segment at pixel (u = column, v = row); kNoNode outside the image.
NodeId mostSalientAt(const PartitionTree& tree, const Saliency& saliency, int u, int v);

}  // namespace pats::vision
