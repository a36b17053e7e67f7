#include "pats/grasp/organized_cloud.hpp"

#include <algorithm>
#include <limits>
#include <set>

namespace pats::grasp {

namespace {
// mOSD label scheme: label / kLabelsPerObject is the object id; ids below kFirstObjectId are
// "invalid" (0) and the table (1).
constexpr std::uint32_t kLabelsPerObject = 10;
constexpr std::uint32_t kFirstObjectId = 2;
}  // namespace

bool OrganizedCloud::isValid(int u, int v) const {
  if (!contains(u, v)) return false;
  return points[index(u, v)].allFinite();
}

bool OrganizedCloud::isConsistent() const {
  if (width <= 0 || height <= 0) return false;
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return points.size() == n && (rgb.empty() || rgb.size() == n) &&
         (labels.empty() || labels.size() == n);
}

std::size_t OrganizedCloud::validCount() const {
  return static_cast<std::size_t>(std::count_if(
      points.begin(), points.end(), [](const Eigen::Vector3f& p) { return p.allFinite(); }));
}

std::size_t Mask::count() const {
  return static_cast<std::size_t>(
      std::count_if(data.begin(), data.end(), [](std::uint8_t b) { return b != 0; }));
}

Mask maskFromLabel(const OrganizedCloud& cloud, std::uint32_t objectId) {
  Mask mask;
  mask.width = cloud.width;
  mask.height = cloud.height;
  mask.data.assign(static_cast<std::size_t>(std::max(0, cloud.width)) *
                       static_cast<std::size_t>(std::max(0, cloud.height)),
                   0);
  if (cloud.labels.size() != mask.data.size()) return mask;
  for (std::size_t i = 0; i < mask.data.size(); ++i) {
    if (cloud.labels[i] / kLabelsPerObject == objectId) mask.data[i] = 1;
  }
  return mask;
}

std::vector<std::uint32_t> objectIdsFromLabels(const OrganizedCloud& cloud) {
  std::set<std::uint32_t> ids;
  for (std::uint32_t label : cloud.labels) {
    if (label / kLabelsPerObject >= kFirstObjectId) ids.insert(label / kLabelsPerObject);
  }
  return {ids.begin(), ids.end()};
}

Pixel maskInteriorPixel(const Mask& mask) {
  const int w = mask.width;
  const int h = mask.height;
  if (w <= 0 || h <= 0 || mask.data.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
    return {-1, -1};
  // Two-pass city-block distance transform; outside the image counts as background.
  const int far = std::numeric_limits<int>::max() / 4;
  std::vector<int> dist(mask.data.size());
  auto at = [&](int u, int v) -> int& { return dist[static_cast<std::size_t>(v * w + u)]; };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (mask.data[static_cast<std::size_t>(v * w + u)] == 0) {
        at(u, v) = 0;
        continue;
      }
      const int up = v > 0 ? at(u, v - 1) : 0;
      const int left = u > 0 ? at(u - 1, v) : 0;
      at(u, v) = std::min({far, up + 1, left + 1});
    }
  }
  Pixel best{-1, -1};
  int bestDist = 0;
  for (int v = h - 1; v >= 0; --v) {
    for (int u = w - 1; u >= 0; --u) {
      if (at(u, v) == 0) continue;
      const int down = v + 1 < h ? at(u, v + 1) : 0;
      const int right = u + 1 < w ? at(u + 1, v) : 0;
      at(u, v) = std::min({at(u, v), down + 1, right + 1});
      if (at(u, v) >= bestDist) {
        bestDist = at(u, v);
        best = {u, v};
      }
    }
  }
  return best;
}

}  // namespace pats::grasp
