#include "pats/vision/partition_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace pats::vision {
namespace {

LabStats pooledStats(double area, const std::array<double, 3>& sum,
                     const std::array<double, 3>& sumSq) {
  LabStats s;
  for (int k = 0; k < 3; ++k) {
    const double mean = sum[k] / area;
    s.mean[k] = static_cast<float>(mean);
    s.sigma[k] = static_cast<float>(std::sqrt(std::max(0.0, sumSq[k] / area - mean * mean)));
  }
  return s;
}

}  // namespace

PartitionTree::PartitionTree(cv::Mat1i leafLabels, std::vector<LeafInfo> leaves,
                             std::span<const Merge> merges)
    : labels_(std::move(leafLabels)), leafCount_(static_cast<int>(leaves.size())) {
  if (leafCount_ == 0) throw std::invalid_argument("PartitionTree: no leaves");
  if (merges.size() + 1 != leaves.size()) {
    throw std::invalid_argument("PartitionTree: " + std::to_string(leaves.size()) +
                                " leaves need " + std::to_string(leaves.size() - 1) +
                                " merges, got " + std::to_string(merges.size()));
  }
  if (!labels_.isContinuous()) labels_ = labels_.clone();
  const int nodes = 2 * leafCount_ - 1;
  parent_.assign(nodes, kNoNode);
  children_.assign(nodes, {kNoNode, kNoNode});
  area_.resize(nodes);
  border_.resize(nodes);
  distance_.assign(nodes, 0.0);
  altitude_.resize(nodes);
  stats_.resize(nodes);
  box_.resize(nodes);
  std::vector<std::array<double, 3>> sum(nodes), sumSq(nodes);
  for (int i = 0; i < leafCount_; ++i) {
    area_[i] = leaves[i].area;
    border_[i] = leaves[i].border;
    box_[i] = leaves[i].box;
    stats_[i] = leaves[i].stats;
    sum[i] = leaves[i].sum;
    sumSq[i] = leaves[i].sumSq;
  }
  double floor = std::numeric_limits<double>::infinity();
  for (const Merge& m : merges) floor = std::min(floor, m.distance);
  if (merges.empty()) floor = 0;
  for (int i = 0; i < leafCount_; ++i) altitude_[i] = floor;

  NodeId next = leafCount_;
  for (const Merge& m : merges) {
    if (!valid(m.a) || !valid(m.b) || m.a >= next || m.b >= next || m.a == m.b ||
        parent_[m.a] != kNoNode || parent_[m.b] != kNoNode) {
      throw std::invalid_argument("PartitionTree: merge " + std::to_string(next - leafCount_) +
                                  " does not join two current roots");
    }
    const NodeId n = next++;
    parent_[m.a] = parent_[m.b] = n;
    children_[n] = {m.a, m.b};
    area_[n] = area_[m.a] + area_[m.b];
    border_[n] = border_[m.a] + border_[m.b];
    distance_[n] = m.distance;
    altitude_[n] = std::max({m.distance, altitude_[m.a], altitude_[m.b]});
    box_[n] = box_[m.a] | box_[m.b];
    for (int k = 0; k < 3; ++k) {
      sum[n][k] = sum[m.a][k] + sum[m.b][k];
      sumSq[n][k] = sumSq[m.a][k] + sumSq[m.b][k];
    }
    stats_[n] = pooledStats(area_[n], sum[n], sumSq[n]);
  }
  computeLeafOrder();
}

void PartitionTree::computeLeafOrder() {
  const int nodes = nodeCount();
  leafBegin_.assign(nodes, 0);
  leafEnd_.assign(nodes, 0);
  leafRank_.assign(leafCount_, 0);
  leafOrder_.clear();
  leafOrder_.reserve(leafCount_);
  // Leaf counts bottom-up (children have smaller ids), then ranges top-down.
  std::vector<int> count(nodes, 1);
  for (NodeId n = leafCount_; n < nodes; ++n)
    count[n] = count[children_[n][0]] + count[children_[n][1]];
  leafBegin_[root()] = 0;
  for (NodeId n = nodes - 1; n >= leafCount_; --n) {
    const auto [a, b] = children_[n];
    leafBegin_[a] = leafBegin_[n];
    leafBegin_[b] = leafBegin_[n] + count[a];
  }
  leafOrder_.resize(leafCount_);
  for (NodeId n = 0; n < nodes; ++n) leafEnd_[n] = leafBegin_[n] + count[n];
  for (NodeId l = 0; l < leafCount_; ++l) {
    leafRank_[l] = leafBegin_[l];
    leafOrder_[leafBegin_[l]] = l;
  }
}

std::vector<LeafInfo> PartitionTree::leafInfoFromLabels(const cv::Mat1i& labels, int leafCount,
                                                        const cv::Mat& lab) {
  if (!lab.empty() && (lab.size() != labels.size() || lab.type() != CV_32FC3)) {
    throw std::invalid_argument(
        "leafInfoFromLabels: Lab image must be CV_32FC3 of the labels' size");
  }
  std::vector<LeafInfo> out(leafCount);
  std::vector<cv::Point> lo(leafCount, {labels.cols, labels.rows}), hi(leafCount, {-1, -1});
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) {
      const int l = labels(y, x);
      if (l < 0 || l >= leafCount)
        throw std::invalid_argument("leafInfoFromLabels: label out of range");
      LeafInfo& s = out[l];
      s.area += 1;
      s.border += (x == 0) + (x == labels.cols - 1) + (y == 0) + (y == labels.rows - 1);
      lo[l] = {std::min(lo[l].x, x), std::min(lo[l].y, y)};
      hi[l] = {std::max(hi[l].x, x), std::max(hi[l].y, y)};
      if (!lab.empty()) {
        const cv::Vec3f v = lab.at<cv::Vec3f>(y, x);
        for (int k = 0; k < 3; ++k) {
          s.sum[k] += v[k];
          s.sumSq[k] += static_cast<double>(v[k]) * v[k];
        }
      }
    }
  }
  for (int l = 0; l < leafCount; ++l) {
    if (out[l].area == 0) throw std::invalid_argument("leafInfoFromLabels: a label has no pixel");
    out[l].box = cv::Rect(lo[l], hi[l] + cv::Point(1, 1));
    out[l].stats = pooledStats(out[l].area, out[l].sum, out[l].sumSq);
  }
  return out;
}

NodeId PartitionTree::leafAt(int u, int v) const {
  if (u < 0 || v < 0 || u >= width() || v >= height()) return kNoNode;
  return labels_(v, u);
}

NodeId PartitionTree::sibling(NodeId n) const {
  const NodeId p = parent_[n];
  if (p == kNoNode) return kNoNode;
  return children_[p][0] == n ? children_[p][1] : children_[p][0];
}

int PartitionTree::depth(NodeId n) const {
  int d = 0;
  for (NodeId p = parent_[n]; p != kNoNode; p = parent_[p]) ++d;
  return d;
}

std::vector<NodeId> PartitionTree::pathToRoot(NodeId n) const {
  std::vector<NodeId> path;
  for (NodeId c = n; c != kNoNode; c = parent_[c]) path.push_back(c);
  return path;
}

void PartitionTree::paint(NodeId n, cv::Mat1b& mask, uchar value) const {
  if (mask.size() != labels_.size()) {
    throw std::invalid_argument("PartitionTree::paint: mask size differs from the image");
  }
  const cv::Rect& r = box_[n];
  const int lo = leafBegin_[n], hi = leafEnd_[n];
  const int* rank = leafRank_.data();
  for (int y = r.y; y < r.y + r.height; ++y) {
    const int* row = labels_.ptr<int>(y);
    uchar* out = mask.ptr<uchar>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int k = rank[row[x]];
      if (k >= lo && k < hi) out[x] = value;
    }
  }
}

cv::Mat1b PartitionTree::mask(NodeId n) const {
  cv::Mat1b m = cv::Mat1b::zeros(labels_.size());
  paint(n, m, 255);
  return m;
}

std::vector<std::vector<cv::Point>> PartitionTree::contour(NodeId n) const {
  cv::Mat1b m = mask(n);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  return contours;
}

}  // namespace pats::vision
