#pragma once
// Loading stored organized clouds (PCD) into the plain OrganizedCloud type.

#include <stdexcept>
#include <string>

#include "pats/grasp/organized_cloud.hpp"

namespace pats::grasp {

/// \brief Thrown when a cloud file cannot be read or is not an organized XYZ cloud.
class CloudIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief Loads an organized PCD file (fields x, y, z as float32; rgb / rgba and label as
/// optional 32-bit fields). Coordinates are taken as metres in `camera_optical`; invalid points
/// keep their NaN coordinates. Throws CloudIoError with the path and the cause.
[[nodiscard]] OrganizedCloud loadOrganizedPcd(const std::string& path);

}  // namespace pats::grasp
