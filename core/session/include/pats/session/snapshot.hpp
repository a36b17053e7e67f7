#pragma once
/// \file
/// \brief One frozen camera frame with its partition tree and saliency: everything a selection
/// is made on. Immutable once built; share it as `std::shared_ptr<const Snapshot>` between the
/// selection, the workflow and the views (const access is thread-safe).

#include <cstdint>
#include <memory>
#include <utility>

#include <opencv2/core.hpp>

#include "pats/vision/partition_tree.hpp"
#include "pats/vision/saliency.hpp"

namespace pats::session {

/// Nanoseconds on the robot's clock (ROS time: since the Unix epoch unless the system runs on
/// simulated time). Camera stamps, expiry times and the workflow clock all use this one scale.
using TimeNs = std::int64_t;

struct Snapshot {
  /// Header stamp of the colour image the tree was computed on; requests made on this snapshot
  /// carry it so the robot side pairs the mask with the cloud of the same instant.
  TimeNs stamp = 0;
  /// The colour image (CV_8UC3, BGR), the tree's size; may be empty when only the tree matters.
  cv::Mat image;
  vision::PartitionTree tree;
  vision::Saliency saliency;
};

/// Convenience for building a shared snapshot from parts (moves them in).
inline std::shared_ptr<const Snapshot> makeSnapshot(TimeNs stamp, cv::Mat image,
                                                    vision::PartitionTree tree,
                                                    vision::Saliency saliency) {
  auto s = std::make_shared<Snapshot>();
  s->stamp = stamp;
  s->image = std::move(image);
  s->tree = std::move(tree);
  s->saliency = std::move(saliency);
  return s;
}

}  // namespace pats::session
