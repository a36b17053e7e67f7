#pragma once
/// \file
/// \brief Saliency evaluation as in the PaTS paper (ALGORITHMS.md §3).

#include <array>
#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

namespace pats::vision {

inline constexpr double kBetaSquared = 0.3;
inline constexpr int kThresholds = 256;  ///< binarisation levels: predicted = map >= t, t = 0…255

/// Counts of one binarisation.
struct Confusion {
  std::int64_t tp = 0, fp = 0, tn = 0, fn = 0;
};
double fBeta(const Confusion& c, double betaSquared = kBetaSquared);  ///< 0 when tp = 0
double mcc(const Confusion& c);  ///< 0 when a marginal is empty

/// Scores of one map against its ground truth (gt >= 128 is foreground).
struct ImageScores {
  double bestFBeta = 0;                         ///< maximum over the 256 thresholds
  double bestMcc = 0;                           ///< maximum over the 256 thresholds (separately)
  double mae = 0;                               ///< mean |map/255 − gt/255|
  std::array<double, kThresholds> precision{};  ///< per threshold (1 when nothing is predicted)
  std::array<double, kThresholds> recall{};
};

/// Throws std::invalid_argument when sizes differ, types are not CV_8U or the ground truth has
/// no foreground pixel.
ImageScores evaluateMap(const cv::Mat1b& map, const cv::Mat1b& gt);

/// Fβ of a precision and a recall; 0 when both are 0.
double fBeta(double precision, double recall, double betaSquared = kBetaSquared);

/// The figures of a set of images. Per-image protocol (the PaTS paper): each image's best
/// threshold, averaged. Benchmark protocol (published tables): one threshold for every image —
/// precision and recall averaged over the images at each threshold, Fβ of those means, the
/// maximum over thresholds.
class BenchmarkScores {
 public:
  void add(const ImageScores& s);
  std::size_t count() const { return n_; }
  double meanFBeta() const;  ///< mean of ImageScores::bestFBeta; 0 without images
  double meanMcc() const;
  double meanMae() const;
  /// Per threshold, the mean over images of the precision, where an image with no true positive
  /// at t counts 0 (tp / (tp + fp + ε) of the common evaluation code), and of the recall.
  std::array<double, kThresholds> meanPrecision() const;
  std::array<double, kThresholds> meanRecall() const;
  /// max over t of fBeta(meanPrecision()[t], meanRecall()[t]); 0 without images.
  double maxFBeta() const;

 private:
  std::size_t n_ = 0;
  double fBeta_ = 0, mcc_ = 0, mae_ = 0;
  std::array<double, kThresholds> precision_{}, recall_{};
};

}  // namespace pats::vision
