#include <gtest/gtest.h>

#include <cmath>

#include "pats/vision/saliency.hpp"
#include "pats/vision/ucm.hpp"

namespace pats::vision {
namespace {

/// A 4×4 image with four leaves: 0 = inner 2×2 block, 1 = left column, 2 = right column,
/// 3 = the four remaining pixels of the top and bottom rows. Merges: (0,3) at log 8 → node 4,
/// (1,2) at log 2 → node 5, (4,5) at log 27 → node 6 (root).
PartitionTree fourLeafTree() {
  cv::Mat1i l(4, 4, 3);
  l(cv::Rect(1, 1, 2, 2)) = 0;
  l.col(0) = 1;
  l.col(3) = 2;
  const Merge merges[] = {{0, 3, std::log(8.0)}, {1, 2, std::log(2.0)}, {4, 5, std::log(27.0)}};
  return PartitionTree(l, PartitionTree::leafInfoFromLabels(l, 4), merges);
}

TEST(PartitionTree, HandBuiltStructure) {
  const PartitionTree t = fourLeafTree();
  EXPECT_EQ(t.nodeCount(), 7);
  EXPECT_EQ(t.root(), 6);
  EXPECT_EQ(t.parent(0), 4);
  EXPECT_EQ(t.sibling(3), 0);
  EXPECT_EQ(t.sibling(6), kNoNode);
  EXPECT_EQ(t.area(4), 8);
  EXPECT_EQ(t.borderLength(0), 0);
  EXPECT_EQ(t.borderLength(1), 6);
  EXPECT_EQ(t.borderLength(3), 4);
  EXPECT_EQ(t.borderLength(6), 16);
  EXPECT_EQ(t.leafAt(0, 2), 1);
  EXPECT_EQ(t.leafAt(4, 0), kNoNode);
  EXPECT_EQ(t.pathToRoot(1), (std::vector<NodeId>{1, 5, 6}));
  EXPECT_TRUE(t.contains(5, 2));
  EXPECT_FALSE(t.contains(4, 2));
  EXPECT_TRUE(t.contains(6, 6));
  EXPECT_EQ(t.boundingBox(5), cv::Rect(0, 0, 4, 4));
  EXPECT_EQ(t.boundingBox(0), cv::Rect(1, 1, 2, 2));
  EXPECT_EQ(cv::countNonZero(t.mask(4)), 8);
  EXPECT_EQ(t.mask(5)(2, 0), 255);
  EXPECT_EQ(t.mask(5)(2, 1), 0);
  // Max-corrected altitudes: node 5 merged at log 2 but sits under log 27.
  EXPECT_DOUBLE_EQ(t.altitude(6), std::log(27.0));
  EXPECT_DOUBLE_EQ(t.altitude(0), std::log(2.0));  // leaf floor = lowest merge
  EXPECT_EQ(t.contour(0).size(), 1u);
  EXPECT_EQ(t.depth(0), 2);
}

TEST(PartitionTree, RejectsInconsistentMerges) {
  cv::Mat1i l(1, 3);
  l << 0, 1, 2;
  const auto leaves = PartitionTree::leafInfoFromLabels(l, 3);
  const Merge twice[] = {{0, 1, 0}, {0, 2, 0}};
  EXPECT_THROW(PartitionTree(l, leaves, twice), std::invalid_argument);
  const Merge one[] = {{0, 1, 0}};
  EXPECT_THROW(PartitionTree(l, leaves, one), std::invalid_argument);
  const Merge future[] = {{0, 4, 0}, {1, 2, 0}};
  EXPECT_THROW(PartitionTree(l, leaves, future), std::invalid_argument);
}

// The PaTS equations evaluated by hand for the four-leaf tree with C = exp(D):
//   node 4 (sibling 5, parent D = log 27): S_fg = 27·8/16 = 13.5, B = 4,
//     S_peri = 13.5 · 8 / (8 + (16 + √8·4)/2);  S_hier(4) = S_peri(4)
//   node 5: B = 12 → S_hier(5) = 13.5 · 8 / (8 + (144 + √8·12)/2)
//   node 0 (sibling 3, D = log 8): S_fg = 8·4/8 = 4, B = 0 → S_peri = 4; S_hier = S_hier(4)/2 + 4
//   node 3: B = 4 → S_peri = 4 · 4 / (4 + (16 + 2·4)/2) = 1; S_hier = S_hier(4)/2 + 1
//   node 1 (sibling 2, D = log 2): S_fg = 1, B = 6 → S_peri = 4 / (4 + (36 + 12)/2) = 1/7
TEST(Saliency, PatsEquationsOnFourLeafTree) {
  const PartitionTree t = fourLeafTree();
  const Saliency s = computeSaliency(t, {Contrast::kExp, 1.0, Calibration::kNone});
  const double h4 = 13.5 * 8 / (8 + (16 + std::sqrt(8.0) * 4) / 2);
  const double h5 = 13.5 * 8 / (8 + (144 + std::sqrt(8.0) * 12) / 2);
  EXPECT_NEAR(s.hier[4], h4, 1e-9);
  EXPECT_NEAR(s.hier[5], h5, 1e-9);
  EXPECT_NEAR(s.hier[0], h4 / 2 + 4, 1e-9);
  EXPECT_NEAR(s.hier[3], h4 / 2 + 1, 1e-9);
  EXPECT_NEAR(s.hier[1], h5 / 2 + 1.0 / 7, 1e-9);
  EXPECT_NEAR(s.hier[2], s.hier[1], 1e-12);
  EXPECT_EQ(s.hier[6], 0);
  EXPECT_EQ(s.mostSalient[0], 0);  // h4/2 + 4 > h4
  EXPECT_EQ(s.mostSalient[3], 4);  // h4 > h4/2 + 1
  EXPECT_EQ(s.mostSalient[1], 5);
  EXPECT_EQ(mostSalientAt(t, s, 1, 1), 0);
  EXPECT_EQ(mostSalientAt(t, s, 9, 9), kNoNode);
  EXPECT_NEAR(s.maxValue, h4 / 2 + 4, 1e-9);

  const cv::Mat1b map = renderSaliency(t, s);
  EXPECT_EQ(map(1, 1), 255);
  EXPECT_EQ(map(0, 1), cv::saturate_cast<uchar>(h4 / s.maxValue * 255));
  EXPECT_EQ(map(0, 0), cv::saturate_cast<uchar>(h5 / s.maxValue * 255));
}

// The same tree with the two-class calibration. Pixel values x = S_hier / max per most salient
// segment: node 0 (4 px) x = 1, node 4's other pixels (leaf 3, 4 px) x4 = h4 / max, node 5
// (8 px) x5 = h5 / max. Otsu's best split of {x5: 8, x4: 4, 1: 4} is found by hand below.
TEST(Saliency, TwoClassCalibrationOnFourLeafTree) {
  const PartitionTree t = fourLeafTree();
  SaliencyOptions o{Contrast::kExp, 1.0};
  const Saliency s = computeSaliency(t, o);
  const double h4 = 13.5 * 8 / (8 + (16 + std::sqrt(8.0) * 4) / 2);
  const double h5 = 13.5 * 8 / (8 + (144 + std::sqrt(8.0) * 12) / 2);
  const double mx = h4 / 2 + 4, x4 = h4 / mx, x5 = h5 / mx;
  auto between = [](double w0, double m0, double w1, double m1) {
    return w0 * w1 * (m1 - m0) * (m1 - m0);
  };
  const double lowSplit = between(8, x5, 8, (4 * x4 + 4) / 8);
  const double highSplit = between(12, (8 * x5 + 4 * x4) / 12, 4, 1.0);
  const double mu0 = lowSplit > highSplit ? x5 : (8 * x5 + 4 * x4) / 12;
  const double mu1 = lowSplit > highSplit ? (4 * x4 + 4) / 8 : 1.0;
  EXPECT_NEAR(s.calibration.scale, 1 / mx, 1e-12);
  EXPECT_NEAR(s.calibration.centre, (mu0 + mu1) / 2, 1e-12);
  EXPECT_NEAR(s.calibration.slope, o.calibrationSlope / (mu1 - mu0), 1e-9);
  EXPECT_EQ(s.calibration.leak, o.calibrationLeak);
  auto f = [&](double x) {
    return (1 - o.calibrationLeak) / (1 + std::exp(-s.calibration.slope * (x - (mu0 + mu1) / 2))) +
           o.calibrationLeak * x;
  };
  auto expected = [&](double x) { return (f(x) - f(0)) / (f(1) - f(0)); };
  EXPECT_NEAR(s.mapValue(0), 1.0, 1e-12);  // the most salient segment
  EXPECT_NEAR(s.calibration(0.0), 0.0, 1e-12);
  EXPECT_NEAR(s.mapValue(3), expected(x4), 1e-12);
  const cv::Mat1b map = renderSaliency(t, s);
  EXPECT_EQ(map(1, 1), cv::saturate_cast<uchar>(expected(1.0) * 255));
  EXPECT_EQ(map(0, 0), cv::saturate_cast<uchar>(expected(x5) * 255));
  // The calibration changes values, not segments: the most salient nodes are those of S_hier.
  const Saliency raw = computeSaliency(t, {Contrast::kExp, 1.0, Calibration::kNone});
  EXPECT_EQ(s.mostSalient, raw.mostSalient);
}

TEST(Saliency, CalibrationIsMonotoneAndInUnitRange) {
  const MapCalibration c = MapCalibration::twoClass(0.5, 0.3, 40, 0.05);
  EXPECT_DOUBLE_EQ(c(0.0), 0.0);
  EXPECT_DOUBLE_EQ(c(2.0), 1.0);
  double previous = -1;
  for (double h = -1; h <= 3; h += 0.001) {
    const double v = c(h);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
    EXPECT_GE(v, previous) << "h = " << h;
    // Strictly increasing over the image's range [0, max]: the pixels' order is kept.
    if (h > 0 && h <= 2) EXPECT_GT(v, previous) << "h = " << h;
    previous = v;
  }
  MapCalibration identity;
  identity.scale = 0.25;
  EXPECT_DOUBLE_EQ(identity(1.0), 0.25);
}

TEST(Saliency, UniformValuesFallBackToTheUncalibratedMap) {
  // Two leaves of equal size: both siblings get the same S_hier, so there is one value.
  cv::Mat1i l(2, 2, 0);
  l.col(1) = 1;
  const Merge merges[] = {{0, 1, std::log(4.0)}};
  const PartitionTree t(l, PartitionTree::leafInfoFromLabels(l, 2), merges);
  const Saliency s = computeSaliency(t);
  EXPECT_EQ(s.calibration.leak, 1.0);
  const cv::Mat1b map = renderSaliency(t, s);
  EXPECT_EQ(map(0, 0), 255);
  EXPECT_EQ(map(1, 1), 255);
}

TEST(Saliency, ContrastReadings) {
  const PartitionTree t = fourLeafTree();
  // exp(γD) with γ = 1/3: the root contrast is 27^(1/3) = 3.
  const Saliency g = computeSaliency(t, {Contrast::kExpGamma, 1.0 / 3});
  EXPECT_NEAR(g.contrast[4], 3.0, 1e-12);
  EXPECT_NEAR(g.contrast[0], 2.0, 1e-12);
  const Saliency sh = computeSaliency(t, {Contrast::kShifted, 1.0});
  EXPECT_NEAR(sh.contrast[1], 0.0, 1e-12);  // the lowest merge shifts to 0
  EXPECT_NEAR(sh.contrast[4], std::log(27.0) - std::log(2.0), 1e-12);
  const Saliency al = computeSaliency(t, {Contrast::kAltitude, 1.0});
  EXPECT_NEAR(al.contrast[0], std::log(8.0) - std::log(2.0), 1e-12);
  EXPECT_EQ(contrastFromString("altitude"), Contrast::kAltitude);
  EXPECT_THROW(contrastFromString("log"), std::invalid_argument);
}

TEST(Ucm, BoundariesCarryTheLcaAltitude) {
  const PartitionTree t = fourLeafTree();
  const cv::Mat1b u = renderUcm(t);
  // Leaf 0 | leaf 3 (LCA 4, altitude log 8) between (1,1) and (1,0) vertically: pixel (1,0)
  // holds the max of its right (leaf 3|3) and lower (3|0) neighbours.
  const double span = std::log(27.0) - std::log(2.0);
  EXPECT_EQ(u(0, 1), cv::saturate_cast<uchar>((std::log(8.0) - std::log(2.0)) / span * 255));
  // Left column | inner block: LCA is the root → 255.
  EXPECT_EQ(u(1, 0), 255);
  EXPECT_EQ(u(1, 1), 0);  // right: leaf 0, below: leaf 0
}

}  // namespace
}  // namespace pats::vision
