#pragma once

#include <cstdint>
#include <vector>

#include "pats/sim/camera_info.hpp"

namespace pats::sim {

/// \brief 8-bit RGB image, row-major, top row first, 3 bytes per pixel (sensor_msgs "rgb8").
struct ColorImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

/// \brief One point of an organized cloud, in camera_optical (m). Invalid points (no surface
/// within the far plane) have x = y = z = NaN and keep the pixel's colour.
struct PointXYZRGB {
  float x = 0.0F;
  float y = 0.0F;
  float z = 0.0F;
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

/// \brief One RGB-D capture: colour, metric depth and the organized cloud of the same instant.
struct RgbdFrame {
  double stamp = 0.0;               ///< simulation time (s) of the rendered state
  CameraInfo info;                  ///< intrinsics and pose at `stamp`
  ColorImage color;
  std::vector<float> depth_m;       ///< width × height, row-major, optical-axis depth; NaN invalid
  std::vector<PointXYZRGB> cloud;   ///< width × height, row-major (organized)
};

}  // namespace pats::sim
