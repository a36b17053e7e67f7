#pragma once
/// \file
/// \brief A real preview cloud for the cloud-view tests and benchmark: an mOSD Kinect scene
/// (/work/shared/data/rgbd/pcl_mosd, read with the one PCD reader, pats/common, no PCL) put into a robot
/// `base` frame and decimated the way the executor's preview is (every `step`-th row and column).
///
/// Base frame (no robot in a stored scene; the same offline placement `pats grasp` uses): z along
/// the table's normal (least-squares plane of the table labels 1–9), x along the camera's viewing
/// direction projected onto the table, origin on the table 0.20 m ahead of and 0.35 m left of the
/// point below the camera.

#include <array>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "pats/session/labelled_scene.hpp"
#include "pats/session/preview_cloud.hpp"
#include "pats/session/robot_link.hpp"

namespace pats::ui::test {

struct MosdPreview {
  std::shared_ptr<const session::PreviewCloud> cloud;  ///< decimated, base frame
  session::LabelledScene scene;  ///< full-resolution image and labels (640×480)
  common::OrganizedCloud pcd;    ///< the file as read (camera optical frame)
  cv::Matx33d rotation;          ///< camera optical → base: p_base = rotation · p_cam + origin
  cv::Vec3d cameraOrigin;        ///< the camera's origin in base, m

  std::array<double, 3> cameraInBase() const {
    return {cameraOrigin[0], cameraOrigin[1], cameraOrigin[2]};
  }
  /// Full-resolution point (u, v) in base; NaN components when the scene has no depth there.
  cv::Vec3d pointInBase(int u, int v) const;
};

/// Loads `file` (e.g. "test31.pcd") from the mOSD folder; `step` ≥ 1 decimation. Throws
/// common::PcdError on unreadable data, std::runtime_error when the scene has no table.
MosdPreview loadMosdPreview(const std::string& file, int step);

/// A top-down grasp proposal on object `k` of the scene, made from its points: fingertips 3 cm
/// below the object's top (at most half its height) over its centroid, opening along the major
/// horizontal axis of its visible points (across the line of sight: a round object's diameter),
/// width that extent + 2 cm (at most 8 cm), approach straight down over 10 cm. A fixture, not
/// the grasp planner.
session::Proposal topGraspProposal(const MosdPreview& preview, int k);

/// A table point (label 1–9) about `offset` metres (base x, y) from object k's centroid: the
/// one nearest that spot.
std::array<double, 3> tablePointNear(const MosdPreview& preview, int k, std::array<double, 2> offset);

}  // namespace pats::ui::test
