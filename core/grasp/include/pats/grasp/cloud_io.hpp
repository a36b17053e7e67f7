#pragma once
// Loading stored organized clouds (PCD) into the grasp layer's OrganizedCloud, through the one
// PCD reader (pats/common/pcd_reader.hpp).

#include <string>

#include "pats/common/pcd_reader.hpp"
#include "pats/grasp/organized_cloud.hpp"

namespace pats::grasp {

/// \brief Thrown when a cloud file cannot be read or is not an organized XYZ cloud: the PCD
/// reader's error, its message starting with the path.
using CloudIoError = common::PcdError;

/// \brief The grasp layer's copy of a shared cloud (points as Eigen vectors; rgb and labels
/// as they are). Throws CloudIoError (`name` in the message) when the cloud is not organized
/// (height 1) or its channels do not match width × height.
[[nodiscard]] OrganizedCloud fromCommonCloud(const common::OrganizedCloud& cloud,
                                             const std::string& name);

/// \brief Loads an organized PCD file (fields x, y, z; rgba / rgb and label optional; see
/// readPcd). Coordinates are taken as metres in `camera_optical`; points without a return are
/// NaN. Throws CloudIoError with the path and the cause.
[[nodiscard]] OrganizedCloud loadOrganizedPcd(const std::string& path);

}  // namespace pats::grasp
