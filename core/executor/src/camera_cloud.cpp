#include "pats/executor/camera_cloud.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "pats/comms/dds_error.hpp"
#include "pats/comms/pose_conversion.hpp"
#include "pats/comms/executor_protocol.hpp"

namespace pats::executor {

namespace {
constexpr std::int64_t kNanosPerSecond = 1'000'000'000;
}

std::int64_t stampNanoseconds(const comms::msg::Time& stamp) {
  return static_cast<std::int64_t>(stamp.sec_) * kNanosPerSecond +
         static_cast<std::int64_t>(stamp.nanosec_);
}

std::shared_ptr<const CameraCloud> toCameraCloud(const comms::msg::PointCloud2& message) {
  comms::OrganizedCloud points = comms::fromPointCloud2(message);
  if (points.width == 0 || points.height == 0) {
    throw comms::MessageError("point cloud of " + std::to_string(points.width) + "x" +
                              std::to_string(points.height) + " points is not an organized image");
  }
  auto out = std::make_shared<CameraCloud>();
  out->stampNs = stampNanoseconds(message.header_.stamp_);
  out->frameId = std::string(comms::viewString(message.header_.frame_id_));
  grasp::OrganizedCloud& cloud = out->cloud;
  cloud.width = static_cast<int>(points.width);
  cloud.height = static_cast<int>(points.height);
  const std::size_t n = static_cast<std::size_t>(points.width) * points.height;
  cloud.points.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points[i] = Eigen::Vector3f(points.xyz[3 * i], points.xyz[3 * i + 1], points.xyz[3 * i + 2]);
  }
  cloud.rgb = std::move(points.rgb);
  return out;
}

std::optional<Eigen::Isometry3d> cameraPoseFromTf(const comms::msg::TFMessage& message,
                                                  std::string_view camera_frame,
                                                  std::string_view base_alias) {
  for (const auto& t : comms::viewSequence(message.transforms_)) {
    const std::string_view child = comms::viewString(t.child_frame_id_);
    const std::string_view parent = comms::viewString(t.header_.frame_id_);
    if (child != camera_frame) continue;
    if (parent != comms::protocol::kBaseFrame && parent != base_alias) continue;
    return comms::toIsometry(t.transform_);
  }
  return std::nullopt;
}

comms::OrganizedCloud makePreview(const grasp::OrganizedCloud& cloud,
                                  const Eigen::Isometry3d& base_from_camera, int stride) {
  if (stride < 1) throw std::invalid_argument("preview stride must be at least 1");
  if (stride > cloud.width || stride > cloud.height) {
    throw std::invalid_argument("preview stride larger than the cloud");
  }
  comms::OrganizedCloud out;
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
