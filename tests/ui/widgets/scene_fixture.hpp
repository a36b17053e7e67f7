#pragma once
/// \file
/// \brief A real scene for the widget tests: an mOSD table scene from the shared data (colour
/// image, organized cloud, object labels), segmented once by pats::vision, plus the decimated
/// preview cloud the executor would publish and a grasp proposal built from the cloud itself
/// (the 3D point under a pixel, approach straight down onto the table). Test code only.

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "pats/session/labelled_scene.hpp"
#include "pats/session/preview_cloud.hpp"
#include "pats/session/robot_link.hpp"
#include "pats/session/snapshot.hpp"

namespace pats::ui::testing {

struct RealScene {
  std::string path;                                     ///< the PCD file
  session::LabelledScene labelled;                      ///< image + labels + objects
  cv::Mat3f xyz;                                        ///< camera-frame points, NaN = none
  std::shared_ptr<const session::Snapshot> snapshot;    ///< segmented image
  std::shared_ptr<const session::PreviewCloud> preview; ///< every 4th pixel, camera frame
  double segmentMs = 0;                                 ///< time vision::segment took

  /// Centroid pixel of mOSD object k (the mask's moments), snapped onto the mask.
  cv::Point objectCentre(int k) const;
  /// The 3D point under `px` (nearest valid point within a few pixels); nullopt when none.
  std::optional<cv::Vec3f> pointAt(cv::Point px) const;
  /// A feasible top-grasp proposal at the 3D point under `px`: TCP there, approach along the
  /// table's downward normal (fitted from the table labels), opening `width` metres.
  session::Proposal topGraspAt(session::RequestId id, cv::Point px, double width) const;
};

/// Loads and segments `PATS_SHARED_DATA_DIR/rgbd/pcl_mosd/<file>` once per process (cached).
/// nullptr when the shared data is absent (the caller skips with a message).
const RealScene* realScene(const std::string& file = "test0.pcd");

}  // namespace pats::ui::testing
