#pragma once
// Test helper: organized clouds ray-cast from a pinhole camera against axis-aligned boxes.

#include <cmath>

#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "pats/grasp/organized_cloud.hpp"

namespace pats::grasp::test {

struct Box {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
  std::uint32_t label = 1;
};

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kFocal = 525.0;  // px, Kinect-like

// Cloud as seen from the origin of camera_optical (z forward); labels = box label, 0 = nothing.
inline OrganizedCloud renderBoxes(const std::vector<Box>& boxes, int width = kWidth,
                                  int height = kHeight, double focal = kFocal) {
  OrganizedCloud cloud;
  cloud.width = width;
  cloud.height = height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points.assign(static_cast<std::size_t>(width * height), Eigen::Vector3f(nan, nan, nan));
  cloud.labels.assign(cloud.points.size(), 0);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d dir((u - width / 2.0) / focal, (v - height / 2.0) / focal, 1.0);
      double bestT = std::numeric_limits<double>::infinity();
      std::uint32_t bestLabel = 0;
      for (const auto& b : boxes) {
        double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
        bool hit = true;
        for (int a = 0; a < 3 && hit; ++a) {
          const double inv = 1.0 / dir[a];
          double ta = b.min[a] * inv, tb = b.max[a] * inv;
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
          hit = t0 <= t1;
        }
        if (hit && t0 < bestT) {
          bestT = t0;
          bestLabel = b.label;
        }
      }
      if (bestLabel != 0) {
        const std::size_t i = cloud.index(u, v);
        cloud.points[i] = (bestT * dir).cast<float>();
        cloud.labels[i] = bestLabel;
      }
    }
  }
  return cloud;
}

inline Mask maskOfLabel(const OrganizedCloud& cloud, std::uint32_t label) {
  Mask mask{cloud.width, cloud.height, std::vector<std::uint8_t>(cloud.labels.size(), 0)};
  for (std::size_t i = 0; i < cloud.labels.size(); ++i) mask.data[i] = cloud.labels[i] == label;
  return mask;
}

// Pixel where the ray through a 3-D point (camera frame) lands.
inline Pixel project(const Eigen::Vector3d& p, int width = kWidth, int height = kHeight,
                     double focal = kFocal) {
  return {static_cast<int>(std::lround(p.x() / p.z() * focal + width / 2.0)),
          static_cast<int>(std::lround(p.y() / p.z() * focal + height / 2.0))};
}

// Adds zero-mean Gaussian-like noise (sum of uniforms) along z, deterministic.
inline void addDepthNoise(OrganizedCloud& cloud, double sigma, unsigned seed) {
  unsigned state = seed;
  auto uniform = [&state]() {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / static_cast<double>(1u << 24) - 0.5;
  };
  for (auto& p : cloud.points) {
    if (!p.allFinite()) continue;
    const double n = (uniform() + uniform() + uniform()) * 2.0 * sigma;
    p *= static_cast<float>(1.0 + n / p.z());
  }
}

}  // namespace pats::grasp::test
