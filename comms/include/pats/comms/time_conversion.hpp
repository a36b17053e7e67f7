#pragma once
/// \file
/// \brief builtin_interfaces Time/Duration ↔ std::chrono, and header filling.
///
/// ROS time stamps are wall-clock (system_clock) nanoseconds since the Unix epoch, split into
/// whole seconds and nanoseconds (0 ≤ nanosec < 1e9). pats uses the same clock for stamps and
/// expiry times, so the two ends of a link must have synchronised clocks (NTP/PTP); on one
/// machine they trivially do.

#include <chrono>
#include <string_view>

#include "pats/comms/messages.hpp"

namespace pats::comms {

using Clock = std::chrono::system_clock;

/// \brief Time message for a wall-clock instant (nanosecond resolution; seconds as int32).
msg::Time toTimeMsg(Clock::time_point t);
/// \brief Wall-clock instant of a Time message.
Clock::time_point toTimePoint(const msg::Time& t);
/// \brief Duration message (sec may be negative, nanosec in [0, 1e9)). A duration beyond the
/// int32 seconds saturates to the largest or smallest one (it keeps its sign).
msg::Duration toDurationMsg(std::chrono::nanoseconds d);
std::chrono::nanoseconds toDuration(const msg::Duration& d);
/// \brief True when the Time is the all-zero "unset" value.
inline bool isZero(const msg::Time& t) { return t.sec_ == 0 && t.nanosec_ == 0; }

/// \brief Sets stamp and frame id of a header (frame_id is copied, freed by the message).
void setHeader(msg::Header& header, Clock::time_point stamp, std::string_view frame_id);

}  // namespace pats::comms
