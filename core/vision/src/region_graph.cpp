#include "pats/vision/region_graph.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace pats::vision {
namespace {

/// Boundary lookup during the scan: the boundaries of each atom a (as the smaller label) form
/// a singly linked list in discovery order. An atom has about three such boundaries and they are
/// found close together in memory, so a linear walk beats hashing (measured: the hash probes
/// were 40 % of the scan, mostly cache misses).
class BoundaryIndex {
 public:
  BoundaryIndex(int atoms, std::vector<Boundary>& boundaries)
      : first_(atoms, -1), boundaries_(boundaries) {
    next_.reserve(boundaries.capacity());
  }
  /// Adds `len` to the boundary between a and b, creating it on first sight.
  void add(int a, int b, double len) {
    if (a > b) std::swap(a, b);
    if (a == lastA_ && b == lastB_) {
      boundaries_[lastId_].length += len;
      return;
    }
    int id = first_[a];
    while (id >= 0 && boundaries_[id].b != b) id = next_[id];
    if (id < 0) {
      id = static_cast<int>(boundaries_.size());
      boundaries_.push_back({a, b, 0.0});
      next_.push_back(first_[a]);
      first_[a] = id;
    }
    boundaries_[id].length += len;
    lastA_ = a;
    lastB_ = b;
    lastId_ = id;
  }

 private:
  std::vector<int> first_, next_;
  std::vector<Boundary>& boundaries_;
  int lastA_ = -1, lastB_ = -1, lastId_ = -1;
};

/// Staircase test of one 2×2 block: p and q are the edge's pixels, pp and qq their neighbours
/// in the block (pp beside p, qq beside q).
inline bool diagonalBlock(int p, int q, int pp, int qq) { return p == qq || q == pp; }

}  // namespace

RegionGraph buildRegionGraph(const cv::Mat1i& labels, int count, const cv::Mat3f& lab) {
  if (labels.empty() || count <= 0) throw std::invalid_argument("buildRegionGraph: empty input");
  if (lab.size() != labels.size()) {
    throw std::invalid_argument("buildRegionGraph: label and Lab images differ in size");
  }
  const int w = labels.cols, h = labels.rows;
  RegionGraph g;
  g.leaves.resize(count);
  std::vector<int> x0(count, w), y0(count, h), x1(count, -1), y1(count, -1);
  // Expected boundaries: about three per atom in a planar graph.
  g.boundaries.reserve(static_cast<std::size_t>(count) * 3);
  BoundaryIndex index(count, g.boundaries);

  // The scan walks each row in runs of one label: the statistics accumulate in registers and
  // are added to the segment once per run, and the right neighbour differs only at a run's end.
  for (int y = 0; y < h; ++y) {
    const int* row = labels.ptr<int>(y);
    const int* up = y > 0 ? labels.ptr<int>(y - 1) : nullptr;
    const int* down = y + 1 < h ? labels.ptr<int>(y + 1) : nullptr;
    const float* c = lab.ptr<float>(y);
    const bool rowOnBorder = y == 0 || y == h - 1;
    for (int start = 0; start < w;) {
      const int l = row[start];
      if (l < 0 || l >= count) throw std::invalid_argument("buildRegionGraph: label out of range");
      int end = start + 1;
      while (end < w && row[end] == l) ++end;

      std::array<double, 3> sum{}, sumSq{};
      for (int x = start; x < end; ++x) {
        for (int k = 0; k < 3; ++k) {
          const double v = c[3 * x + k];
          sum[k] += v;
          sumSq[k] += v * v;
        }
        if (down && down[x] != l) {  // horizontal edge to the lower neighbour
          const int d = down[x];
          const bool diag = x > 0 && x + 1 < w && diagonalBlock(l, d, row[x - 1], down[x - 1]) &&
                            diagonalBlock(l, d, row[x + 1], down[x + 1]);
          index.add(l, d, diag ? kDiagonalEdgeLength : 1.0);
        }
      }
      const int len = end - start;
      LeafInfo& s = g.leaves[l];
      s.area += len;
      for (int k = 0; k < 3; ++k) {
        s.sum[k] += sum[k];
        s.sumSq[k] += sumSq[k];
      }
      s.border += (rowOnBorder ? len * ((y == 0) + (y == h - 1)) : 0) + (start == 0) + (end == w);
      x0[l] = std::min(x0[l], start);
      x1[l] = std::max(x1[l], end - 1);
      y0[l] = std::min(y0[l], y);
      y1[l] = std::max(y1[l], y);

      if (end < w) {  // vertical edge between the run's last pixel and the next run
        const int x = end - 1, r = row[end];
        const bool diag = up && down && diagonalBlock(l, r, up[x], up[x + 1]) &&
                          diagonalBlock(l, r, down[x], down[x + 1]);
        index.add(l, r, diag ? kDiagonalEdgeLength : 1.0);
      }
      start = end;
    }
  }
  for (int l = 0; l < count; ++l) {
    LeafInfo& s = g.leaves[l];
    if (s.area == 0) throw std::invalid_argument("buildRegionGraph: a label has no pixel");
    s.box = cv::Rect(x0[l], y0[l], x1[l] - x0[l] + 1, y1[l] - y0[l] + 1);
    for (int k = 0; k < 3; ++k) {
      const double mean = s.sum[k] / s.area;
      s.stats.mean[k] = static_cast<float>(mean);
      s.stats.sigma[k] =
          static_cast<float>(std::sqrt(std::max(0.0, s.sumSq[k] / s.area - mean * mean)));
    }
  }
  return g;
}

}  // namespace pats::vision
