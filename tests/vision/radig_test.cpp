#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pats/vision/radig.hpp"
#include "pats/vision/segmenter.hpp"

namespace pats::vision {
namespace {

LabStats stats(std::array<float, 3> mean, std::array<float, 3> sigma) { return {mean, sigma}; }

TEST(Radig, W1Forms) {
  const LabStats p = stats({10, 0, 5}, {1, 2, 3});
  const LabStats q = stats({12, -1, 5}, {3, 1, 1});
  // ‖µP − µQ‖₁ = 2 + 1 + 0 = 3; |Σσ| difference = |6 − 5| = 1; per channel 2 + 1 + 2 = 5.
  EXPECT_DOUBLE_EQ(w1Distance(p, q, SigmaTerm::kSumDifference), 4.0);
  EXPECT_DOUBLE_EQ(w1Distance(p, q, SigmaTerm::kPerChannel), 8.0);
  EXPECT_EQ(sigmaTermFromString("per-channel"), SigmaTerm::kPerChannel);
  EXPECT_THROW(sigmaTermFromString("max"), std::invalid_argument);
}

/// Four flat quadrants: the two similar ones on the left merge first.
TEST(Radig, MergesMostSimilarRegionsFirst) {
  cv::Mat1i labels(8, 8);
  cv::Mat3f lab(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const int q = (y >= 4) * 2 + (x >= 4);
      labels(y, x) = q;
      static const cv::Vec3f kColour[4] = {{50, 0, 0}, {50, 60, 0}, {52, 0, 0}, {20, 0, 60}};
      lab(y, x) = kColour[q];
    }
  RegionGraph g = buildRegionGraph(labels, 4, lab);
  const PartitionTree t = cluster(labels, std::move(g));
  ASSERT_EQ(t.nodeCount(), 7);
  // First merge: quadrants 0 and 2 (ΔL = 2).
  const auto first = t.children(4);
  EXPECT_EQ(std::min(first[0], first[1]), 0);
  EXPECT_EQ(std::max(first[0], first[1]), 2);
  EXPECT_EQ(t.area(t.root()), 64);
  // D = log ω + log δ + log η of that merge, by hand: W1 = 2, A = 16 each, l = 4.
  const double omega = 4.0 * 16 * 16 / 32, delta = 2.0, eta = std::sqrt(std::sqrt(256.0)) / 4;
  const double eps = RadigOptions{}.epsilon;
  EXPECT_NEAR(t.mergeDistance(4),
              std::log(omega + eps) + std::log(delta + eps) + std::log(eta + eps), 1e-9);
}

/// Boundary concatenation: δ is the length-weighted harmonic mean of the atomic contrasts.
TEST(Radig, ConcatenatedBoundaryUsesHarmonicMeanOfAtomicContrasts) {
  // Three stripes: A | B over the top half, A | C over the bottom half; B and C merge first
  // (nearly equal), then the boundary of A to {B, C} concatenates two boundaries of length 4.
  cv::Mat1i labels(8, 8);
  cv::Mat3f lab(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const int l = x < 4 ? 0 : (y < 4 ? 1 : 2);
      labels(y, x) = l;
      lab(y, x) =
          l == 0 ? cv::Vec3f(10, 0, 0) : (l == 1 ? cv::Vec3f(40, 0, 0) : cv::Vec3f(41, 0, 0));
    }
  const PartitionTree t = cluster(labels, buildRegionGraph(labels, 3, lab));
  ASSERT_EQ(t.nodeCount(), 5);
  EXPECT_EQ(t.sibling(1), 2);
  // Root merge: W1 of A (µ 10) to BC (µ 40.5, σ 0.5): 30.5 + 0.5 = 31; atomic contrasts 30 and
  // 31 over lengths 4 and 4 → δ = 8 / (4/30 + 4/31); ω = 31² · 32·32/64; η = 32^½ / 8.
  const double w1 = 31.0, delta = 8.0 / (4.0 / 30 + 4.0 / 31);
  const double omega = w1 * w1 * 32 * 32 / 64, eta = std::sqrt(32.0) / 8;
  const double eps = RadigOptions{}.epsilon;
  EXPECT_NEAR(t.mergeDistance(4),
              std::log(omega + eps) + std::log(delta + eps) + std::log(eta + eps), 1e-6);
}

TEST(Radig, IdenticalAtomsStayFinite) {
  cv::Mat1i labels(2, 4);
  for (int x = 0; x < 4; ++x) labels(0, x) = labels(1, x) = x;
  const PartitionTree t =
      cluster(labels, buildRegionGraph(labels, 4, cv::Mat3f(2, 4, cv::Vec3f(5, 5, 5))));
  for (NodeId n = t.leafCount(); n < t.nodeCount(); ++n)
    EXPECT_TRUE(std::isfinite(t.mergeDistance(n)));
}

TEST(Radig, VariantsAreNamedAndDefaultFirst) {
  ASSERT_FALSE(variants().empty());
  EXPECT_EQ(variants().front().name, "exp-gamma");
  EXPECT_EQ(variantByName("shifted").options.saliency.contrast, Contrast::kShifted);
  EXPECT_EQ(variantByName("exp-gamma").options.radig.sigmaTerm, SigmaTerm::kPerChannel);
  EXPECT_EQ(variantByName("exp:sum").options.radig.sigmaTerm, SigmaTerm::kSumDifference);
  EXPECT_EQ(variants().front().options.saliency.calibration, Calibration::kTwoClass);
  EXPECT_EQ(variantByName("exp-gamma:uncalibrated").options.saliency.calibration,
            Calibration::kNone);
  EXPECT_EQ(variantByName("exp:sum:uncalibrated").options.radig.sigmaTerm,
            SigmaTerm::kSumDifference);
  EXPECT_EQ(variants().size(), 16u);
  EXPECT_THROW(variantByName("nope"), std::invalid_argument);
}

TEST(Segmenter, RejectsBadImages) {
  EXPECT_THROW(segment(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(segment(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(segment(cv::Mat(4, 4, CV_8UC2, cv::Scalar(0))), std::invalid_argument);
}

TEST(Segmenter, AcceptsGreyAndSinglePixelImages) {
  cv::Mat grey(10, 12, CV_8UC1, cv::Scalar(0));
  cv::circle(grey, {6, 5}, 3, cv::Scalar(255), -1);
  const Segmentation s = segment(grey);
  EXPECT_EQ(s.tree.area(s.tree.root()), 120);
  const Segmentation one = segment(cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_EQ(one.tree.nodeCount(), 1);
  EXPECT_EQ(renderSaliency(one.tree, one.saliency)(0, 0), 0);
}

}  // namespace
}  // namespace pats::vision
