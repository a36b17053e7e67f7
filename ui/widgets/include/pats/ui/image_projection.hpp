#pragma once
/// \file
/// \brief The camera's projection of base-frame points onto image pixels, estimated from the
/// organized preview cloud (each point was seen at a known pixel), so overlays such as the ghost
/// gripper can be drawn on the image without the camera calibration crossing the link.

#include <array>
#include <optional>

#include <opencv2/core.hpp>

#include "pats/session/preview_cloud.hpp"

namespace pats::ui {

class ImageProjection {
 public:
  /// Fits a 3×4 pinhole projection (normalised DLT) to the cloud's valid points, as seen on an
  /// image of `imageSize` pixels. nullopt when there are too few points, the points are planar
  /// (the fit is ambiguous) or the fit is poor (RMS reprojection error above `maxRmsPx`).
  static std::optional<ImageProjection> fit(const session::PreviewCloud& cloud, cv::Size imageSize,
                                            double maxRmsPx = 2.0);
  explicit ImageProjection(const cv::Matx34d& matrix) : matrix_(matrix) {}

  /// Pixel (u = column, v = row, continuous; pixel centres at integer + 0.5) of a point in the
  /// cloud's frame (metres); nullopt behind the camera.
  std::optional<cv::Point2d> project(const std::array<double, 3>& point) const;
  const cv::Matx34d& matrix() const { return matrix_; }
  /// RMS reprojection error of the fit, pixels.
  double rmsErrorPx() const { return rms_; }

 private:
  cv::Matx34d matrix_;
  double rms_ = 0;
};

}  // namespace pats::ui
