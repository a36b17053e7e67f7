#pragma once
// Result type of the motion layer: a value or a rejection a person can read.

#include <stdexcept>
#include <string>
#include <utility>

#include "pats/common/outcome.hpp"

namespace pats::motion {

/// \brief Thrown at load time (URDF, SRDF, meshes, limit files) with the file and the cause.
class MotionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief Why a motion request was refused.
enum class RejectionCode {
  InvalidInput,     ///< wrong joint count, non-finite pose, ...
  OutOfLimits,      ///< a configuration outside the joint limits
  StartInCollision, ///< the arm's current configuration is in collision
  Unreachable,      ///< no inverse-kinematics solution within the joint limits
  GoalInCollision,  ///< every IK solution of the goal collides
  CartesianBlocked, ///< the straight approach / lift is blocked or not followable
  PlanningFailed,   ///< no joint-space path found in time
  PathInvalid,      ///< fine-resolution re-check failed
};

/// \brief A refusal of the motion layer.
using Rejection = BasicRejection<RejectionCode>;

/// \brief Either a T or a Rejection.
template <class T>
using Outcome = BasicOutcome<T, Rejection>;

inline Rejection reject(RejectionCode code, std::string reason) {
  return Rejection{code, std::move(reason)};
}

}  // namespace pats::motion
