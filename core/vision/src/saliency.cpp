#include "pats/vision/saliency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pats::vision {

std::string_view toString(Contrast c) {
  switch (c) {
    case Contrast::kExpGamma:
      return "exp-gamma";
    case Contrast::kExp:
      return "exp";
    case Contrast::kShifted:
      return "shifted";
    case Contrast::kAltitude:
      return "altitude";
  }
  return "?";
}

std::string_view toString(Calibration c) {
  switch (c) {
    case Calibration::kTwoClass:
      return "two-class";
    case Calibration::kNone:
      return "uncalibrated";
  }
  return "?";
}

namespace {
double leakyLogistic(const MapCalibration& c, double x) {
  return (1 - c.leak) / (1 + std::exp(-c.slope * (x - c.centre))) + c.leak * x;
}
}  // namespace

MapCalibration MapCalibration::twoClass(double scale, double centre, double slope, double leak) {
  MapCalibration c;
  c.scale = scale;
  c.centre = centre;
  c.slope = slope;
  c.leak = leak;
  c.bottom = leakyLogistic(c, 0.0);
  c.top = leakyLogistic(c, 1.0);
  return c;
}

double MapCalibration::operator()(double hier) const {
  const double x = std::clamp(hier * scale, 0.0, 1.0);
  if (leak >= 1) return x;
  return std::clamp((leakyLogistic(*this, x) - bottom) / (top - bottom), 0.0, 1.0);
}

MapCalibration calibrate(const PartitionTree& tree, const Saliency& saliency,
                         const SaliencyOptions& options) {
  MapCalibration cal;
  if (saliency.maxValue <= 0) return cal;
  cal.scale = 1.0 / saliency.maxValue;
  if (options.calibration == Calibration::kNone) return cal;

  // Pixels take their most salient segment's value: pool the leaves' areas per segment.
  std::vector<double> area(tree.nodeCount(), 0.0);
  for (NodeId l = 0; l < tree.leafCount(); ++l) area[saliency.mostSalient[l]] += tree.area(l);
  std::vector<std::pair<double, double>> values;  // (x, area)
  double total = 0, sum = 0;
  for (NodeId n = 0; n < tree.nodeCount(); ++n) {
    if (area[n] <= 0) continue;
    const double x = std::clamp(saliency.hier[n] * cal.scale, 0.0, 1.0);
    values.emplace_back(x, area[n]);
    total += area[n];
    sum += area[n] * x;
  }
  std::sort(values.begin(), values.end());

  // Otsu: the split between two distinct values with the largest w0·w1·(µ0 − µ1)².
  double w0 = 0, s0 = 0, best = 0, mu0 = 0, mu1 = 0;
  for (std::size_t i = 0; i + 1 < values.size(); ++i) {
    w0 += values[i].second;
    s0 += values[i].second * values[i].first;
    if (values[i + 1].first <= values[i].first) continue;
    const double w1 = total - w0;
    const double m0 = s0 / w0, m1 = (sum - s0) / w1;
    const double between = w0 * w1 * (m1 - m0) * (m1 - m0);
    if (between > best) {
      best = between;
      mu0 = m0;
      mu1 = m1;
    }
  }
  if (best <= 0) return cal;
  return MapCalibration::twoClass(cal.scale, (mu0 + mu1) / 2,
                                  options.calibrationSlope / (mu1 - mu0), options.calibrationLeak);
}

Contrast contrastFromString(std::string_view s) {
  for (Contrast c :
       {Contrast::kExpGamma, Contrast::kExp, Contrast::kShifted, Contrast::kAltitude}) {
    if (toString(c) == s) return c;
  }
  throw std::invalid_argument("unknown contrast '" + std::string(s) +
                              "' (expected exp-gamma, exp, shifted or altitude)");
}

Saliency computeSaliency(const PartitionTree& tree, const SaliencyOptions& options) {
  const int nodes = tree.nodeCount();
  const NodeId root = tree.root();
  Saliency s;
  s.contrast.assign(nodes, 0.0);
  s.hier.assign(nodes, 0.0);
  s.mostSalient.assign(nodes, root);

  // The contrast of node P is the one of the merge that made its parent.
  double minD = std::numeric_limits<double>::infinity(), minAlt = minD;
  for (NodeId n = tree.leafCount(); n < nodes; ++n) {
    minD = std::min(minD, tree.mergeDistance(n));
    minAlt = std::min(minAlt, tree.altitude(n));
  }
  auto contrastOf = [&](NodeId parent) {
    switch (options.contrast) {
      case Contrast::kExpGamma:
        return std::exp(options.gamma * tree.mergeDistance(parent));
      case Contrast::kExp:
        return std::exp(tree.mergeDistance(parent));
      case Contrast::kShifted:
        return tree.mergeDistance(parent) - minD;
      case Contrast::kAltitude:
        return tree.altitude(parent) - minAlt;
    }
    return 0.0;
  };

  // Parents have larger ids than their children: one pass from the root downwards.
  for (NodeId p = root - 1; p >= 0; --p) {
    const NodeId parent = tree.parent(p);
    const NodeId q = tree.sibling(p);
    const double ap = tree.area(p), aq = tree.area(q);
    const double c = contrastOf(parent);
    const double fg = c * aq / (ap + aq);
    const double b = tree.borderLength(p);
    const double peri = fg * ap / (ap + (b * b + std::sqrt(ap) * b) / 2.0);
    s.contrast[p] = c;
    s.hier[p] = s.hier[parent] * ap / (ap + aq) + peri;
    const NodeId best = s.mostSalient[parent];
    s.mostSalient[p] = s.hier[p] > s.hier[best] ? p : best;
    s.maxValue = std::max(s.maxValue, s.hier[p]);
  }
  s.calibration = calibrate(tree, s, options);
  return s;
}

cv::Mat1b renderSaliency(const PartitionTree& tree, const Saliency& saliency) {
  constexpr double kFullScale = 255.0;
  std::vector<uchar> lut(tree.leafCount(), 0);
  for (NodeId l = 0; l < tree.leafCount(); ++l) {
    lut[l] = cv::saturate_cast<uchar>(saliency.mapValue(l) * kFullScale);
  }
  cv::Mat1b out(tree.height(), tree.width());
  const cv::Mat1i& labels = tree.leafLabels();
  for (int y = 0; y < out.rows; ++y) {
    const int* in = labels.ptr<int>(y);
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < out.cols; ++x) o[x] = lut[in[x]];
  }
  return out;
}

NodeId mostSalientAt(const PartitionTree& tree, const Saliency& saliency, int u, int v) {
  const NodeId leaf = tree.leafAt(u, v);
  return leaf == kNoNode ? kNoNode : saliency.mostSalient[leaf];
}

}  // namespace pats::vision
