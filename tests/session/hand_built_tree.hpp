#pragma once
// Small trees built by hand for exact expectations, and a random one for invariants.

#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/session/snapshot.hpp"
#include "pats/vision/partition_tree.hpp"
#include "pats/vision/saliency.hpp"

namespace pats::session::testing {

/// Most salient node per node from hand-set S_hier values (top-down running maximum), the way
/// the saliency map defines it; written here independently of the vision core's code.
inline vision::Saliency saliencyFromValues(const vision::PartitionTree& tree,
                                           std::vector<double> hier) {
  vision::Saliency s;
  s.hier = std::move(hier);
  s.contrast.assign(s.hier.size(), 0.0);
  s.mostSalient.assign(s.hier.size(), vision::kNoNode);
  const vision::NodeId root = tree.root();
  s.mostSalient[root] = root;
  for (vision::NodeId n = root - 1; n >= 0; --n) {
    const vision::NodeId inherited = s.mostSalient[tree.parent(n)];
    s.mostSalient[n] = s.hier[n] > s.hier[inherited] ? n : inherited;
  }
  s.maxValue = *std::max_element(s.hier.begin(), s.hier.end());
  return s;
}

/// The 8×4 tree of the selection tests:
///
///   leaves (pixel columns 0–7, rows 0–3)      merges
///   0 0 1 1 2 2 2 2                           6 = 0+1, 7 = 3+4, 8 = 6+7, 9 = 2+5, 10 = 8+9
///   0 0 1 1 2 2 2 2
///   3 3 4 4 5 5 5 5                           most salient at a pixel of leaf:
///   3 3 4 4 5 5 5 5                           0→6  1→1  2→9  3→8  4→8  5→5
inline std::shared_ptr<const Snapshot> smallSnapshot(TimeNs stamp = 1234) {
  cv::Mat1i labels(4, 8);
  const int rows[4][8] = {{0, 0, 1, 1, 2, 2, 2, 2},
                          {0, 0, 1, 1, 2, 2, 2, 2},
                          {3, 3, 4, 4, 5, 5, 5, 5},
                          {3, 3, 4, 4, 5, 5, 5, 5}};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) labels(y, x) = rows[y][x];
  const std::vector<vision::Merge> merges = {{0, 1, 1.0}, {3, 4, 1.5}, {6, 7, 2.0},
                                             {2, 5, 2.5}, {8, 9, 3.0}};
  vision::PartitionTree tree(labels, vision::PartitionTree::leafInfoFromLabels(labels, 6),
                             merges);
  //                               0    1  2  3    4    5  6  7    8  9  10
  std::vector<double> hier = {0.1, 5, 1, 0.2, 0.2, 3, 3, 0.5, 1, 2, 0};
  vision::Saliency saliency = saliencyFromValues(tree, std::move(hier));
  return makeSnapshot(stamp, cv::Mat(), std::move(tree), std::move(saliency));
}

/// A random tree over `cols`×`rows` blocks of `block`×`block` pixels, merging random pairs of
/// current roots, with random saliency.
inline std::shared_ptr<const Snapshot> randomSnapshot(unsigned seed, int cols = 8, int rows = 6,
                                                      int block = 4) {
  std::mt19937 rng(seed);
  const int leaves = cols * rows;
  cv::Mat1i labels(rows * block, cols * block);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) labels(y, x) = (y / block) * cols + x / block;
  std::vector<vision::NodeId> roots(static_cast<std::size_t>(leaves));
  for (int i = 0; i < leaves; ++i) roots[static_cast<std::size_t>(i)] = i;
  std::vector<vision::Merge> merges;
  vision::NodeId next = leaves;
  while (roots.size() > 1) {
    std::uniform_int_distribution<std::size_t> pick(0, roots.size() - 1);
    const std::size_t i = pick(rng);
    std::size_t j = pick(rng);
    while (j == i) j = pick(rng);
    merges.push_back({roots[i], roots[j], 1.0});
    roots[std::min(i, j)] = next++;
    roots.erase(roots.begin() + static_cast<std::ptrdiff_t>(std::max(i, j)));
  }
  vision::PartitionTree tree(labels, vision::PartitionTree::leafInfoFromLabels(labels, leaves),
                             merges);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  std::vector<double> hier(static_cast<std::size_t>(tree.nodeCount()));
  for (double& h : hier) h = value(rng);
  hier.back() = 0;
  vision::Saliency saliency = saliencyFromValues(tree, std::move(hier));
  return makeSnapshot(seed, cv::Mat(), std::move(tree), std::move(saliency));
}

/// 255 inside the union of `rects`, size `size`.
inline cv::Mat1b rectMask(cv::Size size, std::initializer_list<cv::Rect> rects) {
  cv::Mat1b m(size, uchar{0});
  for (const cv::Rect& r : rects) m(r).setTo(255);
  return m;
}

inline bool sameMask(const cv::Mat1b& a, const cv::Mat1b& b) {
  return a.size() == b.size() && cv::countNonZero(a != b) == 0;
}

}  // namespace pats::session::testing
