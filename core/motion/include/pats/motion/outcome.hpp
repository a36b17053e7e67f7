#pragma once
// Result type of the motion layer: a value or a rejection a person can read.

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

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

/// \brief A refusal with one sentence for the operator.
struct Rejection {
  RejectionCode code = RejectionCode::InvalidInput;
  std::string reason;
};

/// \brief Either a T or a Rejection (std::expected is C++23).
template <class T>
class Outcome {
 public:
  Outcome(T value) : state_(std::move(value)) {}                  // NOLINT: implicit by design
  Outcome(Rejection rejection) : state_(std::move(rejection)) {}  // NOLINT: implicit by design

  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }
  /// \brief The value; throws std::logic_error on a rejection.
  [[nodiscard]] const T& value() const {
    if (!ok()) throw std::logic_error("Outcome::value() on a rejection: " + rejection().reason);
    return std::get<T>(state_);
  }
  [[nodiscard]] T& value() {
    if (!ok()) throw std::logic_error("Outcome::value() on a rejection: " + rejection().reason);
    return std::get<T>(state_);
  }
  /// \brief The rejection; throws std::logic_error when a value is held.
  [[nodiscard]] const Rejection& rejection() const {
    if (ok()) throw std::logic_error("Outcome::rejection() on a value");
    return std::get<Rejection>(state_);
  }
  const T* operator->() const { return &value(); }
  const T& operator*() const { return value(); }

 private:
  std::variant<T, Rejection> state_;
};

inline Rejection reject(RejectionCode code, std::string reason) {
  return Rejection{code, std::move(reason)};
}

}  // namespace pats::motion
