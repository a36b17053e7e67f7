#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pats::sim {

/// \brief Ground-truth labels of a render: which movable object each pixel shows.
struct SegmentationImage {
  /// \brief Label of pixels that show no movable object (furniture, robot, floor, background).
  static constexpr std::int16_t kNoObject = -1;

  double stamp = 0.0;  ///< simulation time (s) of the rendered state
  int width = 0;
  int height = 0;
  std::vector<std::int16_t> labels;       ///< width × height, row-major: index into object_names
  std::vector<std::string> object_names;  ///< the scene's objects, as in Simulator::objects()

  /// \brief Number of pixels showing object `name` (0 for an unknown name).
  std::size_t pixelCount(std::string_view name) const;
  /// \brief Binary mask (255 object, 0 elsewhere), width × height, like a mono8 image.
  std::vector<std::uint8_t> mask(std::string_view name) const;
};

}  // namespace pats::sim
