#include "pats/vision/region_graph.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace pats::vision {
namespace {

/// Open-addressing map from a label pair (a < b) to its boundary index.
class PairIndex {
 public:
  explicit PairIndex(std::size_t expected) {
    const std::size_t cap = std::bit_ceil(std::max<std::size_t>(16, expected * 2));
    keys_.assign(cap, kEmpty);
    values_.resize(cap);
    mask_ = cap - 1;
  }
  /// Index of the pair, inserting `fresh` when absent.
  int findOrInsert(std::uint64_t key, int fresh, bool& inserted) {
    std::size_t i = hash(key) & mask_;
    while (true) {
      if (keys_[i] == key) {
        inserted = false;
        return values_[i];
      }
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        values_[i] = fresh;
        inserted = true;
        if (++size_ * 2 > keys_.size()) grow();
        return fresh;
      }
      i = (i + 1) & mask_;
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = std::numeric_limits<std::uint64_t>::max();
  static std::size_t hash(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  void grow() {
    std::vector<std::uint64_t> keys = std::move(keys_);
    std::vector<int> values = std::move(values_);
    keys_.assign(keys.size() * 2, kEmpty);
    values_.resize(keys_.size());
    mask_ = keys_.size() - 1;
    size_ = 0;
    for (std::size_t j = 0; j < keys.size(); ++j) {
      if (keys[j] == kEmpty) continue;
      bool ins = false;
      findOrInsert(keys[j], values[j], ins);
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<int> values_;
  std::size_t mask_ = 0, size_ = 0;
};

inline std::uint64_t pairKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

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
  PairIndex index(static_cast<std::size_t>(count) * 3);
  g.boundaries.reserve(static_cast<std::size_t>(count) * 3);

  auto addEdge = [&](int a, int b, double len) {
    bool inserted = false;
    const int id = index.findOrInsert(pairKey(a, b), static_cast<int>(g.boundaries.size()),
                                      inserted);
    if (inserted) g.boundaries.push_back({std::min(a, b), std::max(a, b), 0.0});
    g.boundaries[id].length += len;
  };

  for (int y = 0; y < h; ++y) {
    const int* row = labels.ptr<int>(y);
    const int* up = y > 0 ? labels.ptr<int>(y - 1) : nullptr;
    const int* down = y + 1 < h ? labels.ptr<int>(y + 1) : nullptr;
    const float* c = lab.ptr<float>(y);
    const double yBorder = (y == 0) + (y == h - 1);
    for (int x = 0; x < w; ++x) {
      const int l = row[x];
      if (l < 0 || l >= count) throw std::invalid_argument("buildRegionGraph: label out of range");
      LeafInfo& s = g.leaves[l];
      s.area += 1;
      for (int k = 0; k < 3; ++k) {
        const double v = c[3 * x + k];
        s.sum[k] += v;
        s.sumSq[k] += v * v;
      }
      s.border += yBorder + (x == 0) + (x == w - 1);
      x0[l] = std::min(x0[l], x);
      x1[l] = std::max(x1[l], x);
      y0[l] = std::min(y0[l], y);
      y1[l] = std::max(y1[l], y);

      if (x + 1 < w && row[x + 1] != l) {  // vertical edge to the right neighbour
        const int r = row[x + 1];
        const bool diag = up && down && diagonalBlock(l, r, up[x], up[x + 1]) &&
                          diagonalBlock(l, r, down[x], down[x + 1]);
        addEdge(l, r, diag ? kDiagonalEdgeLength : 1.0);
      }
      if (down && down[x] != l) {  // horizontal edge to the lower neighbour
        const int d = down[x];
        const bool diag = x > 0 && x + 1 < w && diagonalBlock(l, d, row[x - 1], down[x - 1]) &&
                          diagonalBlock(l, d, row[x + 1], down[x + 1]);
        addEdge(l, d, diag ? kDiagonalEdgeLength : 1.0);
      }
    }
  }
  for (int l = 0; l < count; ++l) {
    LeafInfo& s = g.leaves[l];
    if (s.area == 0) throw std::invalid_argument("buildRegionGraph: a label has no pixel");
    s.box = cv::Rect(x0[l], y0[l], x1[l] - x0[l] + 1, y1[l] - y0[l] + 1);
    for (int k = 0; k < 3; ++k) {
      const double mean = s.sum[k] / s.area;
      s.stats.mean[k] = static_cast<float>(mean);
      s.stats.sigma[k] = static_cast<float>(std::sqrt(std::max(0.0, s.sumSq[k] / s.area - mean * mean)));
    }
  }
  return g;
}

}  // namespace pats::vision
