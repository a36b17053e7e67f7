#pragma once
/// \file
/// \brief Result of an operation that can refuse its input: a value, or a rejection with a
/// machine-readable code and one sentence for the operator ("object 11 cm wide, hand opens
/// 8 cm"). std::expected is C++23; this is the C++20 stand-in shared by the layers.

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace pats {

/// \brief A refusal: a layer's code enum and the reason a person can read.
template <class Code>
struct BasicRejection {
  Code code{};
  std::string reason;
};

/// \brief Either a T or a Rejection.
template <class T, class Rejection>
class BasicOutcome {
 public:
  BasicOutcome(T value) : state_(std::move(value)) {}  // NOLINT: implicit by design
  BasicOutcome(Rejection rejection) : state_(std::move(rejection)) {}  // NOLINT: implicit by design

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

}  // namespace pats
