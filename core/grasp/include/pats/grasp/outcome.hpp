#pragma once
// Result type of the grasp geometry: a value or a rejection a person can read.

#include <stdexcept>
#include <string>
#include <utility>

#include "pats/common/outcome.hpp"

namespace pats::grasp {

/// \brief Why a request was refused (machine-readable part of a Rejection).
enum class RejectionCode {
  InvalidInput,    ///< sizes do not match, pixel outside the image, gravity not finite, ...
  EmptyCloud,      ///< the cloud has no valid (finite) point at all
  EmptyMask,       ///< the mask selects no pixel
  NoDepth,         ///< no valid depth under the tap / on the object
  TooFewPoints,    ///< not enough points to fit a plane
  PlaneFitFailed,  ///< RANSAC found no plane
  TooWide,         ///< object wider than the hand opens
  TooThin,         ///< object thinner than the smallest graspable width
  FacesDownward,   ///< the grasp surface faces away from the robot's reach (downwards)
  NotHorizontal,   ///< place target on a tilted surface
};

/// \brief A refusal of the grasp layer.
using Rejection = BasicRejection<RejectionCode>;

/// \brief Either a T or a Rejection.
template <class T>
using Outcome = BasicOutcome<T, Rejection>;

inline Rejection reject(RejectionCode code, std::string reason) {
  return Rejection{code, std::move(reason)};
}

}  // namespace pats::grasp
