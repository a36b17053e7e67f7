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

/// How a pixel's S_hier becomes its map value in [0,1] (docs/vision.md, "Calibration").
enum class Calibration {
  /// Per image, a logistic around the area-weighted two-class (Otsu) split of the pixels'
  /// values, plus a small linear share: the same threshold means the same in every image.
  kTwoClass,
  kNone,  ///< S_hier / max S_hier: comparable within one image only
};

std::string_view toString(Calibration c);

struct SaliencyOptions {
  Contrast contrast = Contrast::kExpGamma;
  double gamma = 1.0 / 3.0;  ///< exponent of kExpGamma
  Calibration calibration = Calibration::kTwoClass;
  /// k: logistic slope per class-mean gap; the two class means map to ≈ 0.007 and 0.993.
  double calibrationSlope = 10.0;
  /// λ: share of the linear map S_hier / max kept beside the logistic, so that values the
  /// logistic saturates (two segments in the upper class) still get distinct 8-bit levels.
  double calibrationLeak = 0.05;
};

/// A non-decreasing map from S_hier to [0,1], fixed per image:
///   x = S_hier·scale,  f(x) = (1 − λ)/(1 + exp(−slope·(x − centre))) + λ·x,
///   value = (f(x) − f(0)) / (f(1) − f(0)), so x = 0 → 0 and the maximum → 1.
/// With leak = 1 it is the uncalibrated x.
struct MapCalibration {
  double scale = 0;   ///< 1 / max S_hier; 0 when no node is salient (the map is 0)
  double centre = 0;  ///< midpoint of the two class means of x
  double slope = 0;   ///< k / (upper class mean − lower class mean)
  double leak = 1;    ///< λ
  double bottom = 0;  ///< f(0)
  double top = 1;     ///< f(1)

  /// The two-class calibration with these parameters (bottom and top computed).
  static MapCalibration twoClass(double scale, double centre, double slope, double leak);
  double operator()(double hier) const;
};

/// Per-node PaTS values and the max projection onto the pixels.
struct Saliency {
  std::vector<double> contrast;  ///< C(P,Q) used for S_fg, per node (0 for the root)
  std::vector<double> hier;      ///< S_hier per node (0 for the root)
  /// Per node: the node on its path to the root (itself included) with the largest S_hier;
  /// for a leaf this is the most salient segment of its pixels.
  std::vector<NodeId> mostSalient;
  double maxValue = 0;  ///< largest S_hier in the tree
  /// The image's map calibration (SaliencyOptions::calibration); monotone, so the per-pixel
  /// most salient segment and the order of the pixels' values are those of S_hier.
  MapCalibration calibration;

  /// Saliency of node n's most salient ancestor (the value its pixels get).
  double valueOf(NodeId n) const { return hier[mostSalient[n]]; }
  /// The calibrated map value in [0,1] of node n's pixels.
  double mapValue(NodeId n) const { return calibration(valueOf(n)); }
};

/// Computes S_fg, S_peri, S_hier and the running maximum in one pass down the tree, then the
/// map calibration from the pixels' values.
Saliency computeSaliency(const PartitionTree& tree, const SaliencyOptions& options = {});

/// The calibration of `saliency` (its hier, mostSalient and maxValue) on the tree's pixels.
/// kTwoClass: the pixels' values x = S_hier/max, weighted by area, split where Otsu's
/// between-class variance is largest; centre = the midpoint of the class means µ0 < µ1,
/// slope = options.calibrationSlope / (µ1 − µ0). Fewer than two distinct values give the
/// uncalibrated map (leak 1).
MapCalibration calibrate(const PartitionTree& tree, const Saliency& saliency,
                         const SaliencyOptions& options);

/// The planar saliency map, 8-bit, image size, 255 = most salient: mapValue() of each pixel.
cv::Mat1b renderSaliency(const PartitionTree& tree, const Saliency& saliency);

/// Most salient segment at pixel (u = column, v = row); kNoNode outside the image.
NodeId mostSalientAt(const PartitionTree& tree, const Saliency& saliency, int u, int v);

}  // namespace pats::vision
