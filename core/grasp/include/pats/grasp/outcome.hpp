#pragma once
// Result type of the grasp geometry: a value or a rejection a person can read.

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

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

/// \brief A refusal: a code and one sentence for the operator ("object 11 cm wide, hand opens 8 cm").
struct Rejection {
  RejectionCode code = RejectionCode::InvalidInput;
  std::string reason;
};

/// \brief Either a T or a Rejection (std::expected is C++23; this is the C++20 stand-in).
template <class T>
class Outcome {
 public:
  Outcome(T value) : state_(std::move(value)) {}             // NOLINT: implicit by design
  Outcome(Rejection rejection) : state_(std::move(rejection)) {}  // NOLINT: implicit by design

  /// \brief True when a value is held.
  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  /// \brief The value; throws std::logic_error when this is a rejection.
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

/// \brief Shorthand for building a rejection.
inline Rejection reject(RejectionCode code, std::string reason) {
  return Rejection{code, std::move(reason)};
}

}  // namespace pats::grasp
