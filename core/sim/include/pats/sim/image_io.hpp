#pragma once

#include <filesystem>

#include "pats/sim/rgbd_frame.hpp"
#include "pats/sim/segmentation_image.hpp"

namespace pats::sim {

/// \brief Writes an RGB image as PNG. \throws SimError if the file cannot be written.
void writePng(const std::filesystem::path& path, const ColorImage& image);

/// \brief Colours a segmentation (one distinct colour per object, black elsewhere), for looking.
ColorImage colorize(const SegmentationImage& segmentation);

}  // namespace pats::sim
