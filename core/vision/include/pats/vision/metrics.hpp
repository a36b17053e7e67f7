#pragma once
/// \file
/// \brief Saliency evaluation as in the PaTS paper (ALGORITHMS.md §3).

#include <array>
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

}  // namespace pats::vision
