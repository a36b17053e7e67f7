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
  return s;
}

cv::Mat1b renderSaliency(const PartitionTree& tree, const Saliency& saliency) {
  std::vector<uchar> lut(tree.leafCount(), 0);
  if (saliency.maxValue > 0) {
    const double scale = 255.0 / saliency.maxValue;
    for (NodeId l = 0; l < tree.leafCount(); ++l) {
      lut[l] = cv::saturate_cast<uchar>(saliency.valueOf(l) * scale);
    }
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
