#pragma once
/// \file
/// \brief Organized XYZ(+rgb) buffers ↔ sensor_msgs/PointCloud2, without PCL.
///
/// Layout written (PCL's PointXYZRGB as pcl::toROSMsg emits it): fields x@0, y@4, z@8
/// (FLOAT32), rgb@16 (FLOAT32 holding the packed 0x00RRGGBB bits), point_step 32,
/// row_step 32·width, height = rows, is_dense = false. Without colour, the same layout minus
/// the rgb field (point_step stays 32, so readers indexing by offset keep working).
/// Coordinates are metres in the cloud's frame (camera optical frame for a depth camera);
/// a point without a measurement is NaN.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "pats/comms/message.hpp"
#include "pats/comms/time_conversion.hpp"

namespace pats::comms {

/// \brief Point stride of the clouds pats writes (bytes).
inline constexpr std::uint32_t kCloudPointStep = 32;

/// \brief Non-owning organized cloud: row-major `height` × `width` points.
struct CloudView {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::span<const float> xyz;        ///< 3 · width · height floats (x, y, z per point)
  std::span<const std::uint32_t> rgb;  ///< empty, or width · height packed 0x00RRGGBB
};

/// \brief Owning organized cloud, as read from a message.
struct OrganizedCloud {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<float> xyz;            ///< 3 · width · height floats
  std::vector<std::uint32_t> rgb;    ///< empty when the message has no rgb/rgba field
  CloudView view() const { return {width, height, xyz, rgb}; }
};

/// \brief A PointCloud2 message holding a copy of `cloud`.
/// \throws MessageError if the buffer sizes disagree with width · height.
Message<msg::PointCloud2> toPointCloud2(const CloudView& cloud, Clock::time_point stamp,
                                        std::string_view frame_id);

/// \brief Checks a PointCloud2: little-endian, point_step > 0, row_step ≥ width · point_step,
/// data length = row_step · height, fields x, y, z FLOAT32 (count 1) inside the point, and an
/// optional rgb/rgba field (FLOAT32 or UINT32). \throws MessageError with the reason.
void validatePointCloud2(const msg::PointCloud2& cloud);

/// \brief Reads x, y, z (and rgb if present) of every point, whatever the field offsets.
/// \throws MessageError if validatePointCloud2 fails.
OrganizedCloud fromPointCloud2(const msg::PointCloud2& cloud);

}  // namespace pats::comms
