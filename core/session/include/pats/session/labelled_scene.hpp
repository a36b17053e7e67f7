#pragma once
/// \file
/// \brief An organized RGB-D cloud with per-point labels seen as an image and its objects (the
/// mOSD scenes: label 0 invalid, 1–9 table, object k has labels 10k … 10k+9 for k ≥ 2).

#include <vector>

#include <opencv2/core.hpp>

#include "pats/common/organized_cloud.hpp"
#include "pats/common/pcd_reader.hpp"

namespace pats::session {

/// mOSD labels: object k is every point with label / kMosdLabelsPerObject == k, k >= this.
inline constexpr int kMosdLabelsPerObject = 10;
inline constexpr int kMosdFirstObject = 2;

struct LabelledScene {
  cv::Mat3b image;   ///< colour of every point (BGR), cloud width × height
  cv::Mat1i labels;  ///< the cloud's per-point label
  std::vector<int> objects;  ///< object numbers k present, ascending

  /// 255 where label / kMosdLabelsPerObject == k.
  cv::Mat1b objectMask(int k) const;
};

/// Needs an organized cloud (height > 1) with labels and colours (as common::readPcd gives them
/// from a `label` and an `rgba` or `rgb` field). Throws common::PcdError otherwise.
LabelledScene labelledSceneFromCloud(const common::OrganizedCloud& cloud,
                                     const std::string& name = "cloud");

}  // namespace pats::session
