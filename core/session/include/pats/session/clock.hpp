#pragma once
/// \file
/// \brief The time source of the workflow, injectable so that expiry is testable.

#include "pats/session/snapshot.hpp"

namespace pats::session {

/// Current time in nanoseconds on the robot's clock (see TimeNs). Implementations must be
/// callable from the thread that owns the workflow.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual TimeNs now() const = 0;
};

/// Wall-clock time since the Unix epoch (std::chrono::system_clock), the scale of ROS stamps.
class SystemClock final : public Clock {
 public:
  TimeNs now() const override;
};

}  // namespace pats::session
