#pragma once
/// \file
/// \brief The organized-cloud type the layers share: what a PCD file or a depth camera holds,
/// one point per image pixel. Plain data, no dependencies.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pats::common {

/// \brief One point, in metres, in the cloud's own frame (a camera's `camera_optical`: x right,
/// y down, z forward). A pixel without a return holds NaN in all three coordinates.
struct CloudPoint {
  float x = 0, y = 0, z = 0;
};

/// \brief An organized cloud: width × height points, row-major (pixel (u, v) is index
/// v · width + u). `rgb` (0x00RRGGBB) and `labels` are optional: empty, or one per point.
/// The struct owns its data; a plain value type (copyable, no internal synchronisation: share
/// it read-only between threads).
struct OrganizedCloud {
  int width = 0, height = 0;
  std::vector<CloudPoint> points;
  std::vector<std::uint32_t> rgb;
  std::vector<std::uint32_t> labels;

  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  /// \brief Index of pixel (u, v); no bounds check.
  [[nodiscard]] std::size_t index(int u, int v) const {
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(u);
  }
};

}  // namespace pats::common
