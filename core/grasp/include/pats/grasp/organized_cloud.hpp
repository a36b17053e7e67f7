#pragma once
// Plain data types shared by the grasp geometry: an organized cloud, a mask view, a pixel.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace pats::grasp {

/// \brief Image coordinates: u = column (0 … width−1), v = row (0 … height−1).
struct Pixel {
  int u = 0;
  int v = 0;
};

/// \brief An organized point cloud (one point per image pixel, row-major).
///
/// Points are in metres in the camera's `camera_optical` frame (x right, y down, z forward);
/// an invalid pixel holds NaN coordinates. `rgb` (0x00RRGGBB) and `labels` are optional: empty or
/// of size width × height. The struct owns its data; it is a plain value type (copyable, no
/// internal synchronisation: share it read-only between threads).
struct OrganizedCloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint32_t> rgb;
  std::vector<std::uint32_t> labels;

  /// \brief Index of pixel (u, v); no bounds check.
  [[nodiscard]] std::size_t index(int u, int v) const {
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(u);
  }
  /// \brief True when (u, v) is inside the image.
  [[nodiscard]] bool contains(int u, int v) const {
    return u >= 0 && v >= 0 && u < width && v < height;
  }
  /// \brief True when the point of (u, v) has finite coordinates (and (u, v) is inside).
  [[nodiscard]] bool isValid(int u, int v) const;
  /// \brief True when points.size() == width × height and the optional channels fit too.
  [[nodiscard]] bool isConsistent() const;
  /// \brief Number of points with finite coordinates.
  [[nodiscard]] std::size_t validCount() const;
};

/// \brief A non-owning view of an 8-bit mask (nonzero = object), e.g. a cv::Mat CV_8UC1:
/// `MaskView{mat.cols, mat.rows, mat.data, mat.step}`. The caller keeps the buffer alive.
struct MaskView {
  int width = 0;
  int height = 0;
  const std::uint8_t* data = nullptr;
  std::size_t stride = 0;  ///< bytes per row

  [[nodiscard]] bool at(int u, int v) const {
    return data[static_cast<std::size_t>(v) * stride + static_cast<std::size_t>(u)] != 0;
  }
};

/// \brief An owning mask (row-major, one byte per pixel).
struct Mask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;

  [[nodiscard]] MaskView view() const {
    return MaskView{width, height, data.data(), static_cast<std::size_t>(width)};
  }
  /// \brief Number of nonzero pixels.
  [[nodiscard]] std::size_t count() const;
};

/// \brief The mask of object `k` of an mOSD cloud: pixels whose label / 10 == k (labels 20–29 are
/// object 2, …; README.mOSD.md). An empty mask when the cloud has no labels.
[[nodiscard]] Mask maskFromLabel(const OrganizedCloud& cloud, std::uint32_t objectId);

/// \brief Object ids (label / 10 ≥ 2) present in an mOSD cloud, ascending.
[[nodiscard]] std::vector<std::uint32_t> objectIdsFromLabels(const OrganizedCloud& cloud);

/// \brief The mask pixel farthest from the mask's border (largest city-block distance to a
/// background pixel or the image edge); used as a default tap. {-1, -1} for an empty mask.
[[nodiscard]] Pixel maskInteriorPixel(const Mask& mask);

}  // namespace pats::grasp
