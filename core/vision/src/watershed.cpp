#include "pats/vision/watershed.hpp"

#include <stdexcept>
#include <vector>

namespace pats::vision {
namespace {

constexpr int kUnassigned = -1;

}  // namespace

AtomicPartition watershed(const cv::Mat1f& gradient) {
  if (gradient.empty()) throw std::invalid_argument("watershed: empty gradient image");
  const int w = gradient.cols, h = gradient.rows, n = w * h;
  cv::Mat1f g = gradient.isContinuous() ? gradient : gradient.clone();
  const float* gv = g.ptr<float>(0);

  // 1. Steepest descent: each pixel points to its lowest strictly lower 4-neighbour.
  std::vector<int> next(n, kUnassigned);
  std::vector<int> flat;    // pixels with an equal-valued neighbour, raster order
  std::vector<int> minima;  // pixels with no lower neighbour, raster order
  for (int y = 0; y < h; ++y) {
    const int row = y * w;
    for (int x = 0; x < w; ++x) {
      const int p = row + x;
      float best = gv[p];
      int arg = kUnassigned;
      bool equal = false;
      auto consider = [&](int q) {
        const float v = gv[q];
        if (v < best) {
          best = v;
          arg = q;
        } else if (v == gv[p]) {
          equal = true;
        }
      };
      if (y > 0) consider(p - w);
      if (x > 0) consider(p - 1);
      if (x + 1 < w) consider(p + 1);
      if (y + 1 < h) consider(p + w);
      next[p] = arg;
      if (equal) flat.push_back(p);
      if (arg == kUnassigned) minima.push_back(p);
    }
  }

  // 2. Plateaus: pixels without a lower neighbour flow to the nearest plateau exit (BFS).
  {
    std::vector<int> queue;
    for (int p : flat) {
      if (next[p] == kUnassigned) continue;
      const int x = p % w, y = p / w;
      const float v = gv[p];
      if ((y > 0 && next[p - w] == kUnassigned && gv[p - w] == v) ||
          (x > 0 && next[p - 1] == kUnassigned && gv[p - 1] == v) ||
          (x + 1 < w && next[p + 1] == kUnassigned && gv[p + 1] == v) ||
          (y + 1 < h && next[p + w] == kUnassigned && gv[p + w] == v)) {
        queue.push_back(p);
      }
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int p = queue[head];
      const int x = p % w, y = p / w;
      const float v = gv[p];
      auto visit = [&](int q) {
        if (next[q] == kUnassigned && gv[q] == v) {
          next[q] = p;
          queue.push_back(q);
        }
      };
      if (y > 0) visit(p - w);
      if (x > 0) visit(p - 1);
      if (x + 1 < w) visit(p + 1);
      if (y + 1 < h) visit(p + w);
    }
    // Remaining unassigned pixels form regional-minimum plateaus: one basin each, rooted at
    // the plateau's first pixel in raster order.
    std::vector<int> stack;
    for (int p : minima) {
      if (next[p] != kUnassigned) continue;
      next[p] = p;
      stack.push_back(p);
      while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        const int x = c % w, y = c / w;
        const float v = gv[c];
        auto visit = [&](int q) {
          if (next[q] == kUnassigned && gv[q] == v) {
            next[q] = p;
            stack.push_back(q);
          }
        };
        if (y > 0) visit(c - w);
        if (x > 0) visit(c - 1);
        if (x + 1 < w) visit(c + 1);
        if (y + 1 < h) visit(c + w);
      }
    }
  }

  // 3. Resolve every pixel to its minimum; labels in raster order of the basin's first pixel.
  AtomicPartition out;
  out.labels.create(h, w);
  int* label = out.labels.ptr<int>(0);
  std::fill(label, label + n, kUnassigned);
  std::vector<int> path;
  int count = 0;
  for (int p = 0; p < n; ++p) {
    if (label[p] != kUnassigned) continue;
    int c = p;
    while (label[c] == kUnassigned && next[c] != kUnassigned && next[c] != c) {
      path.push_back(c);
      c = next[c];
    }
    int l = label[c];
    if (l == kUnassigned) {
      // c is a minimum (or a plateau root) not labelled yet.
      l = count++;
      label[c] = l;
    }
    for (int q : path) label[q] = l;
    path.clear();
  }
  out.count = count;
  return out;
}

}  // namespace pats::vision
