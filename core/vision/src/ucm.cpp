#include "pats/vision/ucm.hpp"

#include <algorithm>

namespace pats::vision {
namespace {

/// Lowest common ancestor by climbing from `a` until the node contains `b` (O(depth)).
NodeId lowestCommonAncestor(const PartitionTree& t, NodeId a, NodeId b) {
  NodeId n = a;
  while (!t.contains(n, b)) n = t.parent(n);
  return n;
}

}  // namespace

cv::Mat1b renderUcm(const PartitionTree& tree) {
  const double floor = tree.altitude(0);
  const double span = tree.altitude(tree.root()) - floor;
  const double scale = span > 0 ? 255.0 / span : 0.0;
  const cv::Mat1i& labels = tree.leafLabels();
  cv::Mat1b out = cv::Mat1b::zeros(labels.size());
  NodeId lastA = kNoNode, lastB = kNoNode;
  uchar lastValue = 0;
  auto strength = [&](NodeId a, NodeId b) {
    if (a != lastA || b != lastB) {
      lastA = a;
      lastB = b;
      const double alt = tree.altitude(lowestCommonAncestor(tree, a, b));
      lastValue = cv::saturate_cast<uchar>((alt - floor) * scale);
    }
    return lastValue;
  };
  for (int y = 0; y < labels.rows; ++y) {
    const int* row = labels.ptr<int>(y);
    const int* down = y + 1 < labels.rows ? labels.ptr<int>(y + 1) : nullptr;
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x) {
      uchar v = 0;
      if (x + 1 < labels.cols && row[x + 1] != row[x])
        v = std::max(v, strength(row[x], row[x + 1]));
      if (down && down[x] != row[x]) v = std::max(v, strength(row[x], down[x]));
      o[x] = v;
    }
  }
  return out;
}

}  // namespace pats::vision
