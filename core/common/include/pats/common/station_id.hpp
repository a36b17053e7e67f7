#pragma once
/// \file
/// \brief The identity of an operator station process on the wire (docs/interfaces.md §1): a
/// random 64-bit number drawn once at start-up, never 0, so a restarted station and two stations
/// on one robot never take each other's answers. Printed as 16 lower-case hex digits.
///
/// Threading: free functions, thread-safe.

#include <sys/random.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace pats::common {

using StationId = std::uint64_t;
/// No station: the id of nobody (a status field that names none).
inline constexpr StationId kNoStation = 0;

/// \brief A fresh station id from the kernel's random source (getrandom), never kNoStation.
/// \throws std::runtime_error when the kernel has no random bytes to give.
inline StationId newStationId() {
  for (;;) {
    StationId id = 0;
    const ssize_t n = ::getrandom(&id, sizeof id, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n != static_cast<ssize_t>(sizeof id)) throw std::runtime_error("getrandom gave no station id");
    if (id != kNoStation) return id;
  }
}

/// \brief 16 hex digits ("3f2a09c1d4e5b677").
inline std::string formatStationId(StationId id) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(id));
  return text;
}

}  // namespace pats::common
