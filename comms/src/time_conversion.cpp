#include "pats/comms/time_conversion.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

#include "pats/comms/message.hpp"

namespace pats::comms {

namespace {
constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

std::pair<std::int32_t, std::uint32_t> split(std::int64_t ns) {
  std::int64_t sec = ns / kNanosPerSecond;
  std::int64_t rem = ns % kNanosPerSecond;
  if (rem < 0) {
    rem += kNanosPerSecond;
    sec -= 1;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}
}  // namespace

msg::Time toTimeMsg(Clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch());
  const auto [sec, nsec] = split(ns.count());
  return msg::Time{sec, nsec};
}

Clock::time_point toTimePoint(const msg::Time& t) {
  const std::chrono::nanoseconds ns{static_cast<std::int64_t>(t.sec_) * kNanosPerSecond +
                                    t.nanosec_};
  return Clock::time_point{std::chrono::duration_cast<Clock::duration>(ns)};
}

msg::Duration toDurationMsg(std::chrono::nanoseconds d) {
  // Saturated, never wrapped: a time-to-live past the int32 seconds must keep its sign.
  constexpr std::int64_t kMaxSec = std::numeric_limits<std::int32_t>::max();
  constexpr std::int64_t kMinSec = std::numeric_limits<std::int32_t>::min();
  constexpr std::int64_t kMax = (kMaxSec + 1) * kNanosPerSecond - 1;
  constexpr std::int64_t kMin = kMinSec * kNanosPerSecond;
  const auto [sec, nsec] = split(std::clamp(d.count(), kMin, kMax));
  return msg::Duration{sec, nsec};
}

std::chrono::nanoseconds toDuration(const msg::Duration& d) {
  return std::chrono::nanoseconds{static_cast<std::int64_t>(d.sec_) * kNanosPerSecond +
                                  d.nanosec_};
}

void setHeader(msg::Header& header, Clock::time_point stamp, std::string_view frame_id) {
  header.stamp_ = toTimeMsg(stamp);
  assignString(header.frame_id_, frame_id);
}

}  // namespace pats::comms
