#include "pats/grasp/cloud_filter.hpp"

#include <algorithm>
#include <deque>
#include <limits>

namespace pats::grasp {

namespace {
constexpr int kNone = -1;
}  // namespace

Outcome<ObjectPoints> extractObjectPoints(const OrganizedCloud& cloud, const MaskView& mask,
                                          Pixel anchor, const CloudFilterParams& params) {
  if (!cloud.isConsistent())
    return reject(RejectionCode::InvalidInput, "the cloud's size does not match width × height");
  if (mask.data == nullptr || mask.width != cloud.width || mask.height != cloud.height) {
    return reject(RejectionCode::InvalidInput,
                  "the mask is " + std::to_string(mask.width) + "×" + std::to_string(mask.height) +
                      " but the cloud is " + std::to_string(cloud.width) + "×" +
                      std::to_string(cloud.height));
  }
  const int w = cloud.width;
  const int h = cloud.height;
  ObjectPoints result;
  // Candidate pixels: in the mask, finite, not too far.
  std::vector<std::uint8_t> candidate(cloud.points.size(), 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (!mask.at(u, v)) continue;
      ++result.maskPixels;
      const Eigen::Vector3f& p = cloud.points[cloud.index(u, v)];
      if (!p.allFinite() || p.norm() > params.maxDepth) continue;
      ++result.validPixels;
      candidate[cloud.index(u, v)] = 1;
    }
  }
  if (result.maskPixels == 0) return reject(RejectionCode::EmptyMask, "the object mask is empty");
  if (result.validPixels == 0)
    return reject(RejectionCode::NoDepth, "no valid depth on the selected object");

  // Radius outlier test on the image grid.
  const auto r2 = static_cast<float>(params.outlierRadius * params.outlierRadius);
  std::vector<std::uint8_t> kept(cloud.points.size(), 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = cloud.index(u, v);
      if (!candidate[i]) continue;
      int neighbours = 0;
      for (int dv = -params.outlierWindow; dv <= params.outlierWindow; ++dv) {
        for (int du = -params.outlierWindow; du <= params.outlierWindow; ++du) {
          if ((du == 0 && dv == 0) || !cloud.contains(u + du, v + dv)) continue;
          const std::size_t j = cloud.index(u + du, v + dv);
          if (candidate[j] && (cloud.points[j] - cloud.points[i]).squaredNorm() <= r2) ++neighbours;
        }
      }
      kept[i] = neighbours >= params.outlierMinNeighbours;
    }
  }

  // Connected components over 8-neighbours closer than the tolerance.
  const auto t2 = static_cast<float>(params.clusterTolerance * params.clusterTolerance);
  std::vector<int> component(cloud.points.size(), kNone);
  std::vector<std::size_t> sizes;
  std::deque<std::size_t> queue;
  for (std::size_t seed = 0; seed < cloud.points.size(); ++seed) {
    if (!kept[seed] || component[seed] != kNone) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    component[seed] = id;
    queue.push_back(seed);
    while (!queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      ++sizes.back();
      const int u = static_cast<int>(i % static_cast<std::size_t>(w));
      const int v = static_cast<int>(i / static_cast<std::size_t>(w));
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          if (!cloud.contains(u + du, v + dv)) continue;
          const std::size_t j = cloud.index(u + du, v + dv);
          if (!kept[j] || component[j] != kNone) continue;
          if ((cloud.points[j] - cloud.points[i]).squaredNorm() > t2) continue;
          component[j] = id;
          queue.push_back(j);
        }
      }
    }
  }
  if (sizes.empty() || *std::max_element(sizes.begin(), sizes.end()) < params.minClusterPoints) {
    return reject(RejectionCode::TooFewPoints,
                  "the selected object's points are scattered: no connected patch of " +
                      std::to_string(params.minClusterPoints) + " points");
  }
  // The anchor's component: that of the kept pixel nearest to the anchor, unless it is residue.
  long bestDist = std::numeric_limits<long>::max();
  int chosen = kNone;
  for (std::size_t i = 0; i < component.size(); ++i) {
    if (component[i] == kNone) continue;
    const long du = static_cast<long>(i % static_cast<std::size_t>(w)) - anchor.u;
    const long dv = static_cast<long>(i / static_cast<std::size_t>(w)) - anchor.v;
    if (du * du + dv * dv < bestDist) {
      bestDist = du * du + dv * dv;
      chosen = component[i];
    }
  }
  if (sizes[static_cast<std::size_t>(chosen)] < params.minClusterPoints)
    chosen = static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  for (std::size_t i = 0; i < component.size(); ++i) {
    if (component[i] != chosen) continue;
    result.points.push_back(cloud.points[i].cast<double>());
    result.cloudIndices.push_back(i);
  }
  return result;
}

}  // namespace pats::grasp
