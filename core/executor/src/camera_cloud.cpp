#include "pats/executor/camera_cloud.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pats::executor {

PreviewCloud makePreview(const grasp::OrganizedCloud& cloud, const Eigen::Isometry3d& base_from_camera,
                         int stride) {
  if (stride < 1) throw std::invalid_argument("preview stride must be at least 1");
  if (stride > cloud.width || stride > cloud.height) {
    throw std::invalid_argument("preview stride larger than the cloud");
  }
  PreviewCloud out;
  out.width = static_cast<std::uint32_t>(cloud.width / stride);
  out.height = static_cast<std::uint32_t>(cloud.height / stride);
  const bool colour = cloud.rgb.size() == cloud.points.size();
  out.xyz.resize(3 * static_cast<std::size_t>(out.width) * out.height);
  if (colour) out.rgb.resize(static_cast<std::size_t>(out.width) * out.height);
  const Eigen::Isometry3f transform = base_from_camera.cast<float>();
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (std::uint32_t row = 0; row < out.height; ++row) {
    const int v = static_cast<int>(row * static_cast<std::uint32_t>(cloud.height) / out.height);
    for (std::uint32_t col = 0; col < out.width; ++col) {
      const int u = static_cast<int>(col * static_cast<std::uint32_t>(cloud.width) / out.width);
      const std::size_t src = cloud.index(u, v);
      const std::size_t dst = static_cast<std::size_t>(row) * out.width + col;
      const Eigen::Vector3f& p = cloud.points[src];
      if (p.allFinite()) {
        const Eigen::Vector3f q = transform * p;
        out.xyz[3 * dst] = q.x();
        out.xyz[3 * dst + 1] = q.y();
        out.xyz[3 * dst + 2] = q.z();
      } else {
        out.xyz[3 * dst] = out.xyz[3 * dst + 1] = out.xyz[3 * dst + 2] = kNaN;
      }
      if (colour) out.rgb[dst] = cloud.rgb[src];
    }
  }
  return out;
}

bool nearlyIdentical(const grasp::OrganizedCloud& a, const grasp::OrganizedCloud& b,
                     double tolerance, double fraction) {
  if (a.width != b.width || a.height != b.height || a.points.size() != b.points.size()) {
    return false;
  }
  const std::size_t n = a.points.size();
  const auto budget = static_cast<std::size_t>(std::floor((1.0 - fraction) * static_cast<double>(n)));
  const auto tol = static_cast<float>(tolerance);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = a.points[i];
    const Eigen::Vector3f& q = b.points[i];
    const bool fp = p.allFinite();
    const bool fq = q.allFinite();
    bool same = fp == fq;
    if (same && fp) same = (p - q).cwiseAbs().maxCoeff() <= tol;
    if (!same && ++differing > budget) return false;
  }
  return true;
}

}  // namespace pats::executor
