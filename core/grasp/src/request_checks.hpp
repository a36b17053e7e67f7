#pragma once
// Private to pats::grasp: the input checks every grasp or place request starts with.

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "pats/grasp/organized_cloud.hpp"
#include "pats/grasp/outcome.hpp"

namespace pats::grasp::detail {

/// A direction shorter than this is no direction.
inline constexpr double kParallelEpsilon = 1e-6;

/// The rejection for a cloud whose size is off, a gravity that is not a finite non-zero vector,
/// or a pixel outside the image; nullopt when the request may proceed. `what` names the pixel
/// in the reason ("grasp", "place").
inline std::optional<Rejection> checkRequest(const OrganizedCloud& cloud, Pixel pixel,
                                             const Eigen::Vector3d& gravity,
                                             std::string_view what) {
  if (!cloud.isConsistent()) {
    return reject(RejectionCode::InvalidInput,
                  "the cloud is empty or its size does not match width × height");
  }
  if (!gravity.allFinite() || gravity.norm() < kParallelEpsilon) {
    return reject(RejectionCode::InvalidInput,
                  "the gravity direction is not a finite non-zero vector");
  }
  if (!cloud.contains(pixel.u, pixel.v)) {
    std::string reason(what);
    reason += " pixel (" + std::to_string(pixel.u) + ", " + std::to_string(pixel.v) +
              ") is outside the " + std::to_string(cloud.width) + "×" +
              std::to_string(cloud.height) + " image";
    return reject(RejectionCode::InvalidInput, std::move(reason));
  }
  return std::nullopt;
}

}  // namespace pats::grasp::detail
